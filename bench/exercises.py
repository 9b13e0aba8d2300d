"""How long `kfgrade exercises` takes beyond start-up (the target: under 1 s for 50 questions).

    .venv/bin/python bench/exercises.py [--count 50] [--runs 5]

Side by side, each the median of --runs: the command's wall time, Python's start with the
command line imported (what every kfgrade command pays), and the bank made in-process
(the reference run on every question's keys, and the XML), with the difference printed
against the target. The reference binary is built (cached) before the first run.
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
KFGRADE = str(PROJECT / ".venv" / "bin" / "kfgrade")
PYTHON = str(PROJECT / ".venv" / "bin" / "python")


def wall(argv: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=50)
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    from grader.build import Toolchain
    from grader.exercises import generate, moodle_xml

    toolchain = Toolchain()
    toolchain.reference_binary()
    with tempfile.TemporaryDirectory() as tmp:
        command = [KFGRADE, "exercises", "--out", str(Path(tmp) / "quiz.xml"), "--count", str(args.count)]
        commands, startups, inside = [], [], []
        for _ in range(args.runs):
            commands.append(wall(command))
            startups.append(wall([PYTHON, "-c", "import grader.cli"]))
            start = time.perf_counter()
            moodle_xml(generate(args.count, 20261213, "ja", toolchain), "ja")
            inside.append(time.perf_counter() - start)
    whole, startup, made = (statistics.median(v) for v in (commands, startups, inside))
    print(f"kfgrade exercises --count {args.count}   {whole:6.3f} s")
    print(f"python start + command line import    {startup:6.3f} s")
    print(f"beyond start-up (the difference)      {whole - startup:6.3f} s  ({(whole - startup) / 1.0:.2f} of the 1 s target)")
    print(f"the bank made in-process              {made:6.3f} s")


if __name__ == "__main__":
    main()
