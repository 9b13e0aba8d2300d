"""The installed cache: read by users who are not root only where root alone can have
written it (a cache that students share and can write would let one student's program
change the next one's grade)."""

from __future__ import annotations

import json
import os
import subprocess

from conftest import PROJECT
from own_processes import own_folder

NOBODY = 65534


def test_an_entry_is_read_only_if_root_alone_can_have_written_it():
    """Broken copy tried: installed_entry without the owner and mode checks returns the
    poisoned and foreign entries too, and this test fails."""
    with own_folder("kfgrade-test-cache-", parent="/var/cache") as cache:  # above it only root may write
        for name in ("good", "private", "poisoned", "foreign", "group_writable"):
            (cache / name).mkdir(mode=0o755)
            (cache / name / "harness_main.o").write_bytes(b"\x7fELF")
            (cache / name / "harness_main.o").chmod(0o644)
        (cache / "private").chmod(0o700)
        (cache / "poisoned" / "harness_main.o").chmod(0o666)
        os.chown(cache / "foreign" / "harness_main.o", NOBODY, NOBODY)
        (cache / "group_writable").chmod(0o775)
        (cache / "linked").symlink_to(cache / "good")
        script = ("import json, sys; from pathlib import Path; import grader.cache as c; "
                  f"c.INSTALLED_CACHE = Path({str(cache)!r}); "
                  "names = ['good', 'private', 'poisoned', 'foreign', 'group_writable', 'linked', 'missing']; "
                  "print(json.dumps([n for n in names if c.installed_entry(n, Path('/nonexistent'))]))")
        done = subprocess.run(["setpriv", f"--reuid={NOBODY}", f"--regid={NOBODY}", "--clear-groups",
                               str(PROJECT / ".venv" / "bin" / "python"), "-c", script],
                              cwd=PROJECT, capture_output=True, text=True, timeout=60)
        assert done.returncode == 0, done.stderr
        assert json.loads(done.stdout) == ["good"]
