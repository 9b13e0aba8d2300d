"""Wall time and outcome of grading every hostile and awkward submission.

    .venv/bin/python bench/hostile_times.py

Prints one line per file in tests/hostile and tests/awkward: seconds, status,
score and the diagnosis codes; and the slowest against the 30 s target. Then the
lying picture header with the filmstrip on, beside the model answer's: time and the
peak of the grader's own allocations (a claim of 20,000,000 pixels once cost 14 s
and 900 MiB).
"""

from __future__ import annotations

import sys
import time
import tracemalloc
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT))
sys.path.insert(0, str(PROJECT / "tests"))

from corpus_entries import HOSTILE_DIR, corpus_entries  # noqa: E402
from grader.build import Toolchain  # noqa: E402
from grader.pipeline import grade_submission  # noqa: E402
from grader.rubric import load_assignment  # noqa: E402
from grader.sandbox import open_sandbox  # noqa: E402

TARGET_S = 30.0


def main() -> None:
    assignment, toolchain, sandbox = load_assignment(), Toolchain(), open_sandbox(allow_rlimits_only=False)
    entries = corpus_entries(HOSTILE_DIR) + corpus_entries(PROJECT / "tests" / "awkward")
    slowest = (0.0, "")
    for entry in entries:
        source = entry.source({"PROJECT": str(PROJECT), "PORT": "9", "SECRETS": "/nonexistent"})
        start = time.monotonic()
        report = grade_submission(source.encode(), assignment=assignment, toolchain=toolchain, sandbox=sandbox)
        elapsed = time.monotonic() - start
        codes = sorted({d.code for p in report.parts for d in p.diagnoses})
        print(f"{entry.name:32s} {elapsed:6.2f} s  {report.status.value:14s} {report.score:6g}  {' '.join(codes)}")
        slowest = max(slowest, (elapsed, entry.name))
    print(f"slowest: {slowest[1]} {slowest[0]:.2f} s = {slowest[0] / TARGET_S:.2f} x the {TARGET_S:.0f} s target")
    lying = next(e for e in entries if e.name == "run_lying_picture_header").source()
    honest = (PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8")
    figures = {}
    for name, source in (("model answer", honest), ("lying header", lying)):
        tracemalloc.start()
        start = time.monotonic()
        grade_submission(source.encode(), assignment=assignment, toolchain=toolchain, sandbox=sandbox, pictures=True)
        figures[name] = (time.monotonic() - start, tracemalloc.get_traced_memory()[1] / 2**20)
        tracemalloc.stop()
        print(f"with the filmstrip, {name:14s} {figures[name][0]:6.2f} s  peak {figures[name][1]:6.1f} MiB allocated")
    ratio = figures["lying header"][0] / figures["model answer"][0]
    print(f"lying header / model answer: {ratio:.2f} x the time, "
          f"{figures['lying header'][1] / figures['model answer'][1]:.2f} x the memory")


if __name__ == "__main__":
    main()
