"""The report's pictures drawn by a user with no HOME to write (nobody's is /nonexistent, as
a service user's or a jail's may be): the report has its charts, its method strips and its
filmstrip, nothing is said on stderr, and nothing is written outside the grading's own
temporary folder (the pictures are SVG written from the numbers: no font list, no cache)."""

from __future__ import annotations

import os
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
    with own_folder("kfgrade-test-without-home-") as folder:
        yield folder


@pytest.fixture
def temp(work):
    """nobody's TMPDIR."""
    folder = work / "tmp"
    folder.mkdir()
    os.chown(folder, NOBODY, NOBODY)
    return folder


def test_a_user_without_a_home_gets_every_picture_and_no_noise(work, temp):
    """(Broken copy tried: the method strips drawn only where HOME can be written: the strip is missing.)"""
    done = _grade_html_as_nobody(work, temp)
    assert done.returncode == 0, done.stderr.decode(errors="replace")
    page = done.stdout.decode("utf-8")
    assert '<figure class="chart" data-part="slerp">' in page, "the chart is drawn"
    assert '<figure data-part="slerp" role="img"' in page, "the method strip is drawn"
    assert 'class="film"' in page and "data:image/png;base64," in page, "the filmstrip is drawn"
    assert done.stderr == b"", done.stderr.decode(errors="replace")
    assert list(temp.iterdir()) == [], "nothing left in TMPDIR"
