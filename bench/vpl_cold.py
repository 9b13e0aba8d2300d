"""A cold VPL evaluation against a bare compile, side by side: the bundle's evaluate and
vpl_execution steps as the jail runs them (a new uid that is not root, a fresh HOME, the
jail's hard limits, a terminal: tests/vpl_jail.py), with the cache built at install
(`kfgrade cache --build`), alternating with a bare `g++ -c` of the same file.

    .venv/bin/python bench/vpl_cold.py [--runs 9]

Prints the medians and their ratio (the target is 2.5 at most).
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
sys.path.insert(0, str(PROJECT / "tests"))

from vpl_jail import run_like_vpl  # noqa: E402

TARGET = 2.5


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=9)
    args = parser.parse_args(argv)
    source = PROJECT / "reference" / "keyframe_sample.cpp"
    subprocess.run([str(PROJECT / ".venv" / "bin" / "kfgrade"), "cache", "--build"], check=True,
                   capture_output=True)
    with tempfile.TemporaryDirectory(prefix="kfgrade-bench-vpl-") as tmp:
        bundle = Path(tmp) / "bundle"
        subprocess.run([str(PROJECT / ".venv" / "bin" / "kfgrade"), "vpl-bundle", "--out", str(bundle)], check=True,
                       capture_output=True)
        compile_argv = ["g++", "-std=c++17", "-O0", "-I", str(PROJECT / "student_template"), "-c", str(source),
                        "-o", str(Path(tmp) / "bare.o")]
        evaluations, compiles = [], []
        for _ in range(args.runs):
            start = time.monotonic()
            run = run_like_vpl(bundle, {"keyframe_sample.cpp": source.read_bytes()}, grade_max=100)
            evaluations.append(time.monotonic() - start)
            if run.grade != "100":
                raise SystemExit(f"the evaluation did not give 100: {run.execution}")
            start = time.monotonic()
            subprocess.run(compile_argv, check=True)
            compiles.append(time.monotonic() - start)
    evaluation, bare = statistics.median(evaluations), statistics.median(compiles)
    print(f"cold VPL evaluation (evaluate + vpl_execution, new uid, fresh HOME), median of {args.runs}: "
          f"{evaluation:.3f} s")
    print(f"bare g++ -c of the same file, median of {args.runs}:                                  {bare:.3f} s")
    print(f"evaluation / bare compile: {evaluation / bare:.2f} (target <= {TARGET})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
