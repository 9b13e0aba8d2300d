"""What a grading's locked folder costs (grader/grading_folders.py: made under another name,
flock'd, renamed; emptied by open folders) against tempfile.TemporaryDirectory, side by side:
a folder like a grading's (a build and a run folder, 40 files of 20 kB) made, filled and
removed, alternately, medians of --rounds rounds of --count each, and their ratio; then a
sweep of --left such folders left by a dead maker.

    .venv/bin/python bench/grading_folders.py [--rounds 7] [--count 50] [--left 200]
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time

from grader.grading_folders import GRADING_PREFIX, LockedFolder, sweep_left_folders


def fill(folder: str) -> None:
    for sub in ("build", "runs", "runs/shared-start"):
        os.mkdir(os.path.join(folder, sub))
    for i in range(40):
        with open(os.path.join(folder, "runs/shared-start" if i % 2 else "build", f"f{i}"), "wb") as f:
            f.write(b"x" * 20000)


def locked(parent: str) -> None:
    folder = LockedFolder(GRADING_PREFIX, parent)
    fill(folder.name)
    folder.cleanup()


def temporary(parent: str) -> None:
    folder = tempfile.TemporaryDirectory(prefix="kfgrade-bench-", dir=parent)
    os.chmod(folder.name, 0o711)
    fill(folder.name)
    folder.cleanup()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--count", type=int, default=50)
    parser.add_argument("--left", type=int, default=200)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="kfgrade-bench-folders-") as parent:
        times: dict[str, list[float]] = {"locked": [], "temporary": []}
        for _ in range(args.rounds):
            for name, make in (("locked", locked), ("temporary", temporary)):
                start = time.perf_counter()
                for _ in range(args.count):
                    make(parent)
                times[name].append((time.perf_counter() - start) / args.count * 1000)
        median = {name: statistics.median(t) for name, t in times.items()}
        for name, ms in median.items():
            print(f"{name:10s} {ms:6.2f} ms a grading folder (made, filled, removed)")
        print(f"ratio      {median['locked'] / median['temporary']:6.2f}")
        for _ in range(args.left):  # left as a killed maker leaves them: unlocked, full
            folder = tempfile.mkdtemp(prefix=GRADING_PREFIX, dir=parent)
            fill(folder)
        start = time.perf_counter()
        swept = sweep_left_folders((parent,))
        print(f"sweep      {swept.folders} left folders ({swept.bytes / 2**20:.1f} MiB) in "
              f"{time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    main()
