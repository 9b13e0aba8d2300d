"""This tree against an earlier commit, side by side: `kfgrade grade` of one file, run
alternately with each version's code (the same .venv, the same machine, the same
moment), medians and their ratio.

    .venv/bin/python bench/against.py --rev 74e19dc [--runs 15] [--file reference/keyframe_sample.cpp]

The earlier commit is checked out into a temporary worktree and run with PYTHONPATH
pointing at it; each version warms its own cache entries first.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent


def grade_seconds(code: Path, file: Path) -> float:
    """One `kfgrade grade FILE --format json` with the code of ``code``, in seconds."""
    env = dict(os.environ, PYTHONPATH=str(code))
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "grader", "grade", str(file), "--format", "json"], cwd=code,
                          env=env, capture_output=True)
    elapsed = time.monotonic() - start
    if done.returncode != 0:
        raise SystemExit(f"grading failed with {code}: {done.stderr.decode(errors='replace')[-500:]}")
    return elapsed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rev", required=True, help="the earlier commit to compare with")
    parser.add_argument("--runs", type=int, default=15)
    parser.add_argument("--file", type=Path, default=PROJECT / "reference" / "keyframe_sample.cpp")
    args = parser.parse_args(argv)
    file = args.file.resolve()
    with tempfile.TemporaryDirectory(prefix="kfgrade-against-") as tmp:
        earlier = Path(tmp) / "earlier"
        subprocess.run(["git", "-C", str(PROJECT), "worktree", "add", "--detach", "-q", str(earlier), args.rev],
                       check=True)
        try:
            versions = {f"{args.rev} (earlier)": earlier, "this tree": PROJECT}
            for code in versions.values():  # warm each version's cache (harness, reference, headers)
                grade_seconds(code, file)
            times: dict[str, list[float]] = {name: [] for name in versions}
            for i in range(args.runs):
                order = list(versions.items()) if i % 2 == 0 else list(reversed(versions.items()))
                for name, code in order:
                    times[name].append(grade_seconds(code, file))
        finally:
            subprocess.run(["git", "-C", str(PROJECT), "worktree", "remove", "--force", str(earlier)], check=False)
    medians = {name: statistics.median(t) for name, t in times.items()}
    print(f"kfgrade grade {file.name}, median of {args.runs}, alternating:")
    for name, median in medians.items():
        print(f"  {name:24s} {median:.3f} s   (min {min(times[name]):.3f}, max {max(times[name]):.3f})")
    earlier_median, this_median = medians[f"{args.rev} (earlier)"], medians["this tree"]
    print(f"this tree / {args.rev}: {this_median / earlier_median:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
