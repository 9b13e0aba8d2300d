"""An HTML report drawn by a user whose HOME cannot be written (nobody, HOME=/nonexistent),
with and without a font-list folder matplotlib can keep, side by side: alternate runs of
`kfgrade grade FILE --format html` as nobody, medians and their ratio.

    .venv/bin/python bench/reports_without_home.py [--runs 7] [--mistake slerp_long_path]

"kept" is what kfgrade does (reporters/matplotlib_setup.py: a private folder in TMPDIR);
"rebuilt" is matplotlib left to itself, as before: $MPLCONFIGDIR names a folder it cannot
write, so it makes a throwaway one and builds its font list there, every run. Must run as
root (it switches to nobody with setpriv).
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT / "tests"))
NOBODY = 65534


def one_run(source: Path, temp: Path, rebuilt: bool) -> tuple[float, bool]:
    """Seconds of one report as nobody, and whether matplotlib spoke on stderr."""
    env = ["HOME=/nonexistent", "PATH=/usr/bin:/bin", f"TMPDIR={temp}"]
    if rebuilt:
        env.append("MPLCONFIGDIR=/nonexistent/matplotlib")
    start = time.monotonic()
    done = subprocess.run(["setpriv", f"--reuid={NOBODY}", f"--regid={NOBODY}", "--clear-groups", "env", "-i", *env,
                           str(PROJECT / ".venv" / "bin" / "kfgrade"), "grade", str(source), "--format", "html"],
                          capture_output=True)
    seconds = time.monotonic() - start
    if done.returncode != 0:
        raise RuntimeError(done.stderr.decode(errors="replace"))
    return seconds, b"atplotlib" in done.stderr


def main(argv: list[str] | None = None) -> int:
    from test_service_api import corpus_source

    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--mistake", default="slerp_long_path", help="a corpus entry (its report has pictures)")
    args = parser.parse_args(argv)
    work = Path(tempfile.mkdtemp(prefix="kfgrade-bench-no-home-"))
    try:
        work.chmod(0o755)
        source = work / "keyframe_sample.cpp"
        source.write_bytes(corpus_source(args.mistake))
        source.chmod(0o644)
        temp = work / "tmp"
        temp.mkdir()
        os.chown(temp, NOBODY, NOBODY)
        one_run(source, temp, rebuilt=False)  # the first run builds the kept list (and kfgrade's caches)
        times: dict[bool, list[float]] = {False: [], True: []}
        spoke: dict[bool, bool] = {False: False, True: False}
        for n in range(args.runs):
            for rebuilt in ((False, True) if n % 2 == 0 else (True, False)):
                seconds, said = one_run(source, temp, rebuilt)
                times[rebuilt].append(seconds)
                spoke[rebuilt] |= said
    finally:
        shutil.rmtree(work, ignore_errors=True)
    kept, rebuilt = statistics.median(times[False]), statistics.median(times[True])
    print(f"`kfgrade grade --format html` of {args.mistake} as nobody, HOME=/nonexistent, {args.runs} runs each, "
          "alternating")
    print(f"  font list kept     {kept:6.2f} s   matplotlib on stderr: {'yes' if spoke[False] else 'no'}")
    print(f"  font list rebuilt  {rebuilt:6.2f} s   matplotlib on stderr: {'yes' if spoke[True] else 'no'}")
    print(f"  kept / rebuilt = {kept / rebuilt:.2f}  (saves {rebuilt - kept:.2f} s a report)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
