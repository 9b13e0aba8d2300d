"""The sandbox itself: what a confined process can and cannot do, and failing closed."""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import tempfile
from pathlib import Path

import pytest

from conftest import PROJECT, kfgrade
from grader.sandbox import (Limits, Mount, SandboxUnavailable, open_sandbox, prisoner_uid, probe_bubblewrap,
                            processes_of, sweep)

ENV = {"PATH": "/usr/bin:/bin"}


@pytest.fixture
def folder():
    """A folder a prisoner uid can reach (pytest's own tmp_path is private to root)."""
    path = Path(tempfile.mkdtemp(prefix="kfgrade-test-", dir="/tmp"))
    os.chmod(path, 0o755)
    yield path
    shutil.rmtree(path, ignore_errors=True)


def run_sh(sandbox, folder, script: str, **limits):
    return sandbox.run(["/bin/sh", "-c", script], folder, Limits(**{"wall_s": 10, **limits}), ENV,
                       [Mount(folder, writable=True)])


def test_only_the_given_folder_is_visible_and_writable(sandbox, folder):
    out = run_sh(sandbox, folder, f"ls {PROJECT} 2>&1; echo x > inside; (echo y > /usr/outside) 2>&1; id -u")
    text = out.stdout.decode()
    assert "No such file" in text and "README.md" not in text
    assert (folder / "inside").read_text() == "x\n"
    assert "Read-only" in text or "Permission denied" in text
    assert int(text.split()[-1]) != 0  # not root, not even in its namespace's eyes


def test_no_network_not_even_loopback(sandbox, folder):
    out = run_sh(sandbox, folder, "cat /proc/net/dev | tail -n +3 | cut -d: -f1 | tr -d ' '")
    assert out.stdout.decode().split() == ["lo"]


def test_processes_are_limited(sandbox, folder):
    out = run_sh(sandbox, folder, "for i in $(seq 100); do sleep 5 & done 2>&1 | tail -1; echo done", processes=16)
    assert b"fork" in out.stdout.lower() or b"resource" in out.stdout.lower()


def test_wall_clock_watchdog_kills_a_sleeper(sandbox, folder):
    out = run_sh(sandbox, folder, "sleep 100", wall_s=1)
    assert out.timed_out and out.wall_s < 5


def test_the_sweep_kills_what_a_prisoner_left():
    with prisoner_uid(True) as uid:
        stays = subprocess.Popen(["/bin/sleep", "60"], user=uid, start_new_session=True)
        sweep(uid)
        assert processes_of(uid) == []
        assert stays.wait(timeout=1) == -9


def test_memory_is_limited(sandbox, folder):
    out = sandbox.run(["/usr/bin/python3", "-c", "x = bytearray(600 << 20)"], folder,
                      Limits(wall_s=10, memory_bytes=256 << 20), ENV, [Mount(folder, writable=True)])
    assert out.returncode != 0 and b"MemoryError" in out.stderr


def fake_bwrap(folder) -> str:
    """A bwrap that fails as it does in an unprivileged container."""
    bin_dir = folder / "bin"
    bin_dir.mkdir()
    fake = bin_dir / "bwrap"
    fake.write_text("#!/bin/sh\necho 'bwrap: No permissions to creating new namespace' >&2\nexit 1\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC | stat.S_IXOTH | stat.S_IXGRP)
    return f"{bin_dir}:/usr/bin:/bin"


def test_without_namespaces_the_grader_refuses(folder, monkeypatch):
    monkeypatch.setenv("PATH", fake_bwrap(folder))
    assert "cannot create its namespaces" in probe_bubblewrap()
    with pytest.raises(SandboxUnavailable):
        open_sandbox(allow_rlimits_only=False)
    result = kfgrade("grade", PROJECT / "reference" / "keyframe_sample.cpp", "--format", "json")
    assert result.status == 1
    data = json.loads(result.stdout)
    assert data["status"] == "internal_error" and "refusing" in data["message"]
    assert "--unsafe-rlimits-only" in result.stderr


@pytest.mark.slow
def test_rlimits_only_must_be_asked_for_and_shows(folder, monkeypatch):
    monkeypatch.setenv("PATH", fake_bwrap(folder))
    reference = PROJECT / "reference" / "keyframe_sample.cpp"
    data = kfgrade("grade", reference, "--format", "json", "--unsafe-rlimits-only").json()
    assert data["status"] == "graded" and data["score"] == 100
    assert data["sandbox"] == "rlimits-only (unsafe)"
    assert "WARNING" in kfgrade("grade", reference, "--unsafe-rlimits-only").stdout.splitlines()[1]
    monkeypatch.setenv("KFGRADE_UNSAFE_RLIMITS_ONLY", "1")
    vpl = kfgrade("grade", reference, "--format", "vpl").stdout
    assert "-WARNING: the submission ran under rlimits only" in vpl


@pytest.mark.slow
def test_a_root_grader_with_a_private_tmpdir_still_grades(tmp_path):
    """A prisoner uid cannot pass through root's private TMPDIR (0700), so bubblewrap, which
    it starts, could not reach the build folder there: the grading is made in /tmp instead.
    Broken copy tried: the grading folder in TMPDIR gave compile_error ("bwrap: Can't find
    source path ...: Permission denied"), 0 points for the model answer."""
    private = Path(tempfile.mkdtemp(prefix="kfgrade-test-private-"))
    private.chmod(0o700)
    try:
        source = private / "keyframe_sample.cpp"
        shutil.copy(PROJECT / "reference" / "keyframe_sample.cpp", source)
        done = subprocess.run([str(PROJECT / ".venv" / "bin" / "kfgrade"), "grade", str(source), "--format", "json"],
                              env={**os.environ, "TMPDIR": str(private)}, capture_output=True, timeout=300)
        result = json.loads(done.stdout)
        assert (result["status"], result["score"]) == ("graded", 100.0), result.get("compiler_output")
    finally:
        shutil.rmtree(private)
