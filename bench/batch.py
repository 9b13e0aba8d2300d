"""Batch grading: wall time and throughput of `kfgrade batch` on a made-up Moodle download.

    .venv/bin/python bench/batch.py [--count 200] [--jobs 1,2]

Builds a class of COUNT submissions from the corpus (tests/moodle_class.py), then
grades it from scratch once per --jobs value, side by side in one run, and prints
seconds, submissions per minute and the speed-up over the first.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT / "tests"))

from moodle_class import make_class  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--jobs", default="1,2")
    args = parser.parse_args()
    kfgrade = str(PROJECT / ".venv" / "bin" / "kfgrade")
    with tempfile.TemporaryDirectory() as tmp:
        download = Path(tmp) / "download.zip"
        make_class(download, args.count)
        subprocess.run([kfgrade, "grade", str(PROJECT / "reference" / "keyframe_sample.cpp")], check=True,
                       capture_output=True)  # the shared builds, cached, outside the timing
        first = None
        print(f"kfgrade batch, {args.count} submissions")
        for jobs in [int(j) for j in args.jobs.split(",")]:
            out = Path(tmp) / f"out-{jobs}"
            start = time.perf_counter()
            subprocess.run([kfgrade, "batch", str(download), "--out", str(out), "--jobs", str(jobs)], check=True,
                           capture_output=True)
            wall = time.perf_counter() - start
            first = first or wall
            print(f"  --jobs {jobs}: {wall:7.1f} s  {args.count / wall * 60:6.1f} submissions/min  "
                  f"{first / wall:4.2f} x the first")


if __name__ == "__main__":
    main()
