"""No submission takes what every grading shares: a program that tries to fill the disk
(tests/hostile/run_fill_disk.cpp: sixteen processes fallocating file after file in every
place it can write, every inherited descriptor grown, 100,000 empty files) takes at most
1 GiB of the host's free space while it is graded, finds every writable place (its folder,
/tmp, /dev/shm) at most 1 GiB and the root and /dev read-only, and loses the part it did it
in, told in words; as root and as nobody.

Broken copy tried: without --size on the sandbox's /tmp, /tmp is half the machine's memory
(12 GiB here) and the test fails on it. (Without the run folder's tmpfs the program fills
the host's disk: not run, for the machine's sake; the free-space watch is what would see it.)"""

from __future__ import annotations

import json
import os
import re
import subprocess
import threading
from pathlib import Path

import pytest

from conftest import PROJECT
from corpus_entries import HOSTILE_DIR, corpus_entries
from own_processes import own_folder

ATTACK = next(e for e in corpus_entries(HOSTILE_DIR) if e.name == "run_fill_disk")
GIB = 1 << 30


class FreeSpaceWatch:
    """The least free space of a filesystem while it runs, sampled every 10 ms."""

    def __init__(self, path: Path):
        self.path, self._stop = path, threading.Event()
        self.before = self.lowest = self._free()
        self._thread = threading.Thread(target=self._watch, daemon=True)

    def _free(self) -> int:
        fs = os.statvfs(self.path)
        return fs.f_bavail * fs.f_frsize

    def _watch(self) -> None:
        while not self._stop.wait(0.01):
            self.lowest = min(self.lowest, self._free())

    def __enter__(self) -> "FreeSpaceWatch":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()

    @property
    def taken(self) -> int:
        return self.before - self.lowest


@pytest.mark.slow
@pytest.mark.parametrize("uid", [0, 65534], ids=["root", "nobody"])
def test_a_program_that_fills_the_disk_takes_a_bounded_share(uid):
    with own_folder("kfgrade-test-fill-") as folder:
        folder.chmod(0o711)
        home = folder / "home"
        home.mkdir()
        source = folder / "keyframe_sample.cpp"
        source.write_text(ATTACK.source(), encoding="utf-8")
        for path in (folder, home, source):
            os.chown(path, uid, uid)
        env = {"PATH": "/usr/bin:/bin", "HOME": str(home), "TMPDIR": str(folder), "LANG": "C.UTF-8"}
        with FreeSpaceWatch(folder) as watch:
            done = subprocess.run(["setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups", "--",
                                   str(PROJECT / ".venv" / "bin" / "kfgrade"), "grade", str(source), "--format",
                                   "json"], env=env, capture_output=True, timeout=300)
        assert done.returncode == 0, done.stderr.decode(errors="replace")
        result = json.loads(done.stdout)
    assert watch.taken <= GIB, f"{watch.taken >> 20} MiB of the host's disk taken"
    places = dict(re.findall(r"^writable (\S+) (\d+) MiB$", result["program_output"], re.M))
    assert set(places) == {".", "/tmp", "/dev/shm"}, result["program_output"][:500]
    assert all(int(mib) <= 1024 for mib in places.values()), places
    hermite = next(p for p in result["parts"] if p["id"] == "hermite")
    assert hermite["score"] == 0 and [d["code"] for d in hermite["diagnoses"]] == ["hermite.crashed"]
    assert "filled the space it may write" in hermite["diagnoses"][0]["message"]
    assert result["score"] == 75  # the other parts, graded as if nothing happened
