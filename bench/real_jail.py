"""The real vpl-jail-system's evaluation against `kfgrade grade` of the same file, side by
side (alternating, medians), and the peak memory of `kfgrade vpl-evaluate` as the jail
runs it (pictures off): what the activity's memory limit must allow where the jail applies
it (a cgroup v2 memory controller).

    sudo .venv/bin/python bench/real_jail.py [--runs 5]

Needs root and the jail ci/setup.sh builds (tests/real_vpl_jail.py starts it from /, with
kfgrade installed by ci/install-jail-server.sh into a prefix of its own).
Prints each median, the jail's extra seconds and the ratio, and the evaluation's peak:
the sum of its processes' resident sizes, sampled every 5 ms (the most a cgroup counts of
anonymous memory; files it reads are shared page cache).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT / "tests"))

from real_vpl_jail import evaluate, kfgrade_installed_for_the_jail, running_jail  # noqa: E402


class TreeMemory:
    """The largest sum of resident sizes of the processes of prisoner uids (the jail's
    range, MIN_PRISONER_UGID..MAX_PRISONER_UGID shipped), sampled while it runs."""

    def __init__(self, uids: range = range(10000, 12001)):
        self.uids, self.peak, self._stop = uids, 0, threading.Event()
        self._thread = threading.Thread(target=self._watch, daemon=True)

    def _sample(self) -> int:
        total = 0
        for entry in os.scandir("/proc"):
            if not entry.name.isdigit():
                continue
            try:
                if entry.stat().st_uid not in self.uids:
                    continue
                with open(f"/proc/{entry.name}/statm") as f:
                    total += int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
            except (OSError, ValueError, IndexError):
                pass
        return total

    def _watch(self) -> None:
        while not self._stop.wait(0.005):
            self.peak = max(self.peak, self._sample())

    def __enter__(self) -> "TreeMemory":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args(argv)
    kfgrade = PROJECT / ".venv" / "bin" / "kfgrade"
    source = PROJECT / "reference" / "keyframe_sample.cpp"
    with tempfile.TemporaryDirectory(prefix="kfgrade-bench-jail-", dir="/var/lib") as tmp:
        work = Path(tmp)
        work.chmod(0o755)
        subprocess.run([str(kfgrade), "vpl-bundle", "--out", str(work / "bundle")], check=True, capture_output=True)
        kfgrade_installed_for_the_jail()  # (once, before the clock: the jail's start is what is timed)
        started = time.monotonic()
        jail_s, grade_s, peaks = [], [], []
        with running_jail(work / "jail.log") as server:
            print(f"the jail answered `available` {time.monotonic() - started:.0f} s after its start")
            evaluate(server, work / "bundle", {"keyframe_sample.cpp": source.read_bytes()})  # warm
            for _ in range(args.runs):
                t = time.monotonic()
                with TreeMemory() as memory:
                    result = evaluate(server, work / "bundle", {"keyframe_sample.cpp": source.read_bytes()})
                jail_s.append(time.monotonic() - t)
                peaks.append(memory.peak)
                assert "Grade :=>>100" in result.execution, result.execution[-500:]
                t = time.monotonic()
                subprocess.run([str(kfgrade), "grade", str(source), "--format", "json"], check=True,
                               capture_output=True)
                grade_s.append(time.monotonic() - t)
    jail, grade = statistics.median(jail_s), statistics.median(grade_s)
    print(f"real jail evaluation: {jail:.2f} s (median of {args.runs})")
    print(f"kfgrade grade:        {grade:.2f} s")
    print(f"the jail adds {jail - grade:.2f} s; ratio {jail / grade:.2f}")
    print(f"peak memory of the evaluation (sum of resident sizes): {max(peaks) / (1 << 20):.0f} MiB "
          f"(median {statistics.median(peaks) / (1 << 20):.0f} MiB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
