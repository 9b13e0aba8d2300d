"""The report's pictures drawn by a user with no HOME to write (nobody's is /nonexistent, as
a service user's or a jail's may be): matplotlib gets a private folder of that user's own,
keeps its font list there from one run to the next, and says nothing on stderr; a folder
someone else made in its place is not used."""

from __future__ import annotations

import os
import stat
import subprocess

import pytest

from conftest import PROJECT
from corpus_entries import CORPUS_DIR, CorpusEntry
from own_processes import own_folder

NOBODY = 65534


def _grade_html_as_nobody(work, temp):
    source = work / "keyframe_sample.cpp"
    source.write_text(CorpusEntry("slerp_long_path", CORPUS_DIR / "slerp_long_path.cpp").source(), encoding="utf-8")
    source.chmod(0o644)
    return subprocess.run(["setpriv", f"--reuid={NOBODY}", f"--regid={NOBODY}", "--clear-groups",
                           "env", "-i", "HOME=/nonexistent", "PATH=/usr/bin:/bin", f"TMPDIR={temp}",
                           str(PROJECT / ".venv" / "bin" / "kfgrade"), "grade", str(source), "--format", "html",
                           "--lang", "ja"], capture_output=True, timeout=300)


@pytest.fixture
def work():
    """A folder of this test's own that nobody can read (pytest's own are root's only)."""
    with own_folder("kfgrade-test-matplotlib-") as folder:
        yield folder


@pytest.fixture
def temp(work):
    """nobody's TMPDIR."""
    folder = work / "tmp"
    folder.mkdir()
    os.chown(folder, NOBODY, NOBODY)
    return folder


def test_a_user_without_a_home_draws_with_a_private_folder_kept_between_runs(work, temp):
    done = _grade_html_as_nobody(work, temp)
    assert done.returncode == 0, done.stderr.decode(errors="replace")
    assert "data-part=\"slerp\"" in done.stdout.decode("utf-8"), "the chart is drawn"
    assert b"atplotlib" not in done.stderr, done.stderr.decode(errors="replace")
    folder = temp / f"kfgrade-matplotlib-{NOBODY}"
    found = folder.lstat()
    assert stat.S_ISDIR(found.st_mode) and found.st_uid == NOBODY and stat.S_IMODE(found.st_mode) == 0o700
    [font_list] = folder.glob("fontlist-*.json")
    built = font_list.stat().st_mtime_ns
    again = _grade_html_as_nobody(work, temp)
    assert again.returncode == 0 and b"atplotlib" not in again.stderr
    assert font_list.stat().st_mtime_ns == built, "the font list is read, not built again"


def test_a_folder_someone_else_made_in_its_place_is_not_used(work, temp):
    """Made first by another user (root here), writable by all: nobody's run keeps out of it
    (broken copy tried: without the owner check, the font list is written into it)."""
    planted = temp / f"kfgrade-matplotlib-{NOBODY}"
    planted.mkdir()
    planted.chmod(0o777)
    done = _grade_html_as_nobody(work, temp)
    assert done.returncode == 0, done.stderr.decode(errors="replace")
    assert "data-part=\"slerp\"" in done.stdout.decode("utf-8")
    assert list(planted.iterdir()) == []
