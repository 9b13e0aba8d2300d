"""Wall time of grading one submission, against a bare compile of the same file.

    .venv/bin/python bench/grade_one.py [--runs N]

Prints medians of N runs, measured side by side in one run: the whole
`kfgrade grade` (a new process, as a user runs it), the in-process core call, and
`g++ -c keyframe_sample.cpp` with the template's include path. The reference and
the harness are built once (the first, untimed, run) and cached.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT))

from grader.build import Toolchain  # noqa: E402
from grader.pipeline import grade_submission  # noqa: E402
from grader.rubric import load_assignment  # noqa: E402
from grader.sandbox import open_sandbox  # noqa: E402

SUBMISSION = PROJECT / "reference" / "keyframe_sample.cpp"


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=7)
    args = parser.parse_args()
    assignment, toolchain, sandbox = load_assignment(), Toolchain(), open_sandbox(allow_rlimits_only=False)
    data = SUBMISSION.read_bytes()
    grade_submission(data, assignment=assignment, toolchain=toolchain, sandbox=sandbox)  # warm the caches
    cli = [str(PROJECT / ".venv" / "bin" / "kfgrade"), "grade", str(SUBMISSION), "--format", "json"]
    with tempfile.TemporaryDirectory() as tmp:
        bare = ["g++", "-std=c++17", "-O0", "-I", str(PROJECT / "student_template"), "-c", str(SUBMISSION),
                "-o", str(Path(tmp) / "bare.o")]
        samples = {"kfgrade grade (CLI)": [], "grade_submission (in-process)": [], "bare g++ -c": []}
        for _ in range(args.runs):  # interleaved, so that load on the machine hits all alike
            samples["kfgrade grade (CLI)"].append(timed(lambda: subprocess.run(cli, capture_output=True, check=True)))
            samples["grade_submission (in-process)"].append(
                timed(lambda: grade_submission(data, assignment=assignment, toolchain=toolchain, sandbox=sandbox)))
            samples["bare g++ -c"].append(timed(lambda: subprocess.run(bare, check=True)))
    medians = {name: statistics.median(values) for name, values in samples.items()}
    bare_time = medians["bare g++ -c"]
    print(f"grading {SUBMISSION.relative_to(PROJECT)}, median of {args.runs} runs")
    for name, value in medians.items():
        print(f"  {name:32s} {value:6.3f} s   {value / bare_time:5.2f} x bare compile")


if __name__ == "__main__":
    main()
