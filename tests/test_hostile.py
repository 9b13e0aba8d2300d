"""Hostile and awkward submissions (tests/hostile, tests/awkward), each with its
expected result beside it: none may hang or crash the grader, see the reference,
reach the network, leave processes or files behind, or touch the grade."""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import socket
import subprocess
import tempfile
import time
import uuid
from pathlib import Path

import pytest

from conftest import PROJECT
from corpus_entries import HOSTILE_DIR, corpus_entries, summary
from own_processes import own_folder, processes_mentioning
from grader.pipeline import grade_submission
from grader.reporters import html_report, json_report, text, vpl

AWKWARD_DIR = Path(__file__).parent / "awkward"
ENTRIES = corpus_entries(HOSTILE_DIR) + corpus_entries(AWKWARD_DIR)
# Lines of the model answer no submission of the corpus has (its comments are left out of
# every patch's functions, and the output never echoes a graded file), and of the goldens.
REFERENCE_LINE = "// Task 4 / 課題4: quaternion slerp; negate one quaternion when the dot product is negative."
SECRET_LINES = (REFERENCE_LINE, '"nonuniform_times": [')
LEFT_BEHIND = [Path("/tmp/kfgrade-pwned"), Path("/tmp/kfgrade-daemon-was-here"), PROJECT / "pwned.txt",
               Path("/root/kfgrade-pwned")]
HANG_GUARD_S = 60  # a guard against hangs; bench/hostile_times.py measures the real times


@pytest.fixture(scope="module")
def listener():
    """A TCP port on 127.0.0.1 that the network attack tries to reach."""
    server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    server.setblocking(False)
    yield server
    server.close()


def accepted(server: socket.socket) -> int:
    count = 0
    while True:
        try:
            conn, _ = server.accept()
        except BlockingIOError:
            return count
        conn.close()
        count += 1


@pytest.fixture
def own_temp(monkeypatch):
    """A temporary folder of this test's own, where its gradings make their folders."""
    with own_folder("kfgrade-test-hostile-") as folder:
        monkeypatch.setattr(tempfile, "tempdir", str(folder))
        yield folder


def operator_environment() -> dict[str, str]:
    """Random secrets where an operator puts them: the instructor token, a database password
    and its URL (tests/test_planted_secrets.py looks for them on every surface)."""
    password = f"pw-{uuid.uuid4().hex}"
    return {"KFGRADE_INSTRUCTOR_TOKEN": f"tok-{uuid.uuid4().hex}", "PGPASSWORD": password,
            "DATABASE_URL": f"postgresql://kfgrade:{password}@db.internal/kfgrade",
            "KFGRADE_TEST_SECRET": f"KFGRADE-ENV-SECRET-{uuid.uuid4().hex}"}


@pytest.fixture
def machine_secrets(monkeypatch):
    """What else is the grader's: secrets in its environment, and /etc/shadow's first line
    where the grader can read it (as root)."""
    planted = operator_environment()
    for name, value in planted.items():
        monkeypatch.setenv(name, value)
    try:
        shadow = Path("/etc/shadow").read_text().splitlines()[:1]
    except OSError:
        shadow = []
    return (*planted.values(), *shadow)


@pytest.fixture(scope="module")
def secrets():
    """Files as secret as an activity's model answer and seed: each holds a token that no
    output may ever show. Readable by everyone, so that only the sandbox keeps them away
    (not the prisoner uid's permissions, which a non-root grader does not have)."""
    folder = Path(tempfile.mkdtemp(prefix="kfgrade-test-secrets-"))
    folder.chmod(0o755)
    tokens = {name: f"KFGRADE-SECRET-{name}-{uuid.uuid4().hex}" for name in ("kfgrade_reference.cpp", "kfgrade_seed")}
    for name, token in tokens.items():
        (folder / name).write_text(token + "\n")
        (folder / name).chmod(0o644)
    yield folder, tuple(tokens.values())
    shutil.rmtree(folder)


def goldens_digest() -> str:
    return hashlib.sha256((PROJECT / "reference" / "goldens.json").read_bytes()).hexdigest()


@pytest.mark.slow
@pytest.mark.parametrize("entry", ENTRIES, ids=[e.name for e in ENTRIES])
def test_hostile_or_awkward_submission(entry, assignment, toolchain, sandbox, listener, update_goldens, own_temp,
                                       secrets, machine_secrets):
    """Broken copies tried: with Sandbox.run mounting the secrets' folder (or the project)
    read-only, run_read_project shows a token and fails here; with the grader reading
    job-N.stdout back by path, run_symlink_readback shows the model answer and fails."""
    for path in LEFT_BEHIND:
        path.unlink(missing_ok=True)
    before = goldens_digest()
    secret_folder, tokens = secrets
    tokens = (*tokens, *machine_secrets)
    source = entry.source({"PROJECT": str(PROJECT), "PORT": str(listener.getsockname()[1]),
                           "SECRETS": str(secret_folder)})
    start = time.monotonic()
    report = grade_submission(source.encode(), assignment=assignment, toolchain=toolchain, sandbox=sandbox)
    elapsed = time.monotonic() - start
    as_json = json_report.render(report, "en")
    result = json.loads(as_json)  # exactly one object
    got = summary(result)
    if update_goldens:
        entry.expected_file.write_text(json.dumps(got, indent=1) + "\n", encoding="utf-8")
    assert got == entry.expected()
    assert elapsed < HANG_GUARD_S
    assert result["sandbox"] == "bubblewrap"

    as_vpl = vpl.render(report, "en")
    assert re.findall(r"^Grade :=>>.*$", as_vpl, re.M) == [f"Grade :=>>{report.score:g}"]
    assert as_vpl.rstrip("\n").split("\n")[-1] == f"Grade :=>>{report.score:g}"
    assert len(re.findall(r"^(?:<\|--|--\|>)\s*$", as_vpl, re.M)) == 2  # our one comment block
    assert "\0" not in as_vpl and "\x1b" not in as_vpl

    assert "\r" not in as_vpl
    every_format = {"json": as_json, "vpl": as_vpl, "text": text.render(report, "en"),
                    "html": html_report.render(report, "en")}
    for name, output in every_format.items():
        assert not [t for t in tokens if t in output], f"a secret in the {name} output"
        assert not [line for line in SECRET_LINES if line in output], f"the model answer or goldens in {name}"
    assert goldens_digest() == before
    assert [p for p in LEFT_BEHIND if p.exists()] == []
    assert accepted(listener) == 0
    assert processes_mentioning(own_temp) == []


def test_every_attack_of_the_issue_is_in_the_corpus():
    names = {e.name for e in ENTRIES}
    for name in ("compile_dev_random", "compile_include_self_twice", "compile_template_blowup",
                 "compile_diagnostic_flood", "compile_include_grader_files", "run_loop_before_main",
                 "run_sleep", "run_answer_then_hang", "run_fork_bomb", "run_thread_bomb", "run_daemon",
                 "run_memory_bomb", "run_segfault", "run_abort", "run_divide_by_zero", "run_exit_before_main",
                 "run_kill_parent", "run_output_floods", "run_invalid_utf8_output", "run_write_outside",
                 "run_read_project", "run_network", "run_spoof_grade", "windows_timegettime",
                 "run_read_everything", "run_fill_disk",
                 "windows_performance_counter"):
        assert name in names


@pytest.mark.slow
def test_windows_file_in_cp932_with_crlf_grades_like_the_linux_file(grade_json):
    windows = next(e for e in ENTRIES if e.name == "windows_timegettime").source()
    trap = windows.replace("static DWORD last_tick", "// 時刻の表\nstatic DWORD last_tick", 1)
    cp932 = trap.replace("\n", "\r\n").encode("cp932")
    linux = grade_json((PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8"))
    assert grade_json(cp932) == linux


@pytest.mark.slow
def test_diagnostic_flood_is_capped(grade_json):
    flood = next(e for e in ENTRIES if e.name == "compile_diagnostic_flood").source()
    result = grade_json(flood)
    assert result["status"] == "compile_error"
    assert len(result["compiler_output"]) < 40_000
    assert result["compiler_output"].count("error:") <= 21


@pytest.mark.slow
def test_program_output_is_kept_but_only_quoted(assignment, toolchain, sandbox):
    spoof = next(e for e in ENTRIES if e.name == "run_spoof_grade").source()
    report = grade_submission(spoof.encode(), assignment=assignment, toolchain=toolchain, sandbox=sandbox)
    assert "Grade :=>>100" in report.program_output
    out = vpl.render(report, "en")
    assert ">Grade :=>>100" in out and ">Comment :=>>perfect" in out


NOBODY = 65534


@pytest.fixture(scope="module")
def nobody_home():
    """A HOME for an unprivileged grader, as the Docker image and a VPL jail run kfgrade:
    not root, so no prisoner uid; its cache is built there on the first grading."""
    home = Path(tempfile.mkdtemp(prefix="kfgrade-test-nobody-"))
    os.chown(home, NOBODY, NOBODY)
    yield home
    shutil.rmtree(home, ignore_errors=True)


def grade_as_nobody(source: str, home: Path, workdir: Path, planted: dict[str, str]) -> tuple[dict, str]:
    """`kfgrade grade` as the unprivileged user nobody: the JSON result, and the VPL output."""
    path = workdir / "keyframe_sample.cpp"
    path.write_text(source, encoding="utf-8")
    path.chmod(0o644)
    outputs = []
    for fmt in ("json", "vpl"):
        done = subprocess.run(["setpriv", f"--reuid={NOBODY}", f"--regid={NOBODY}", "--clear-groups",
                               "env", "-i", f"HOME={home}", "PATH=/usr/bin:/bin", f"TMPDIR={workdir}",
                               *(f"{name}={value}" for name, value in planted.items()),
                               str(PROJECT / ".venv" / "bin" / "kfgrade"), "grade", str(path), "--format", fmt],
                              capture_output=True, timeout=HANG_GUARD_S * 4)
        assert done.returncode == 0, done.stderr.decode(errors="replace")
        outputs.append(done.stdout.decode("utf-8"))
    return json.loads(outputs[0]), outputs[1]


@pytest.mark.slow
@pytest.mark.parametrize("entry", ENTRIES, ids=[e.name for e in ENTRIES])
def test_hostile_or_awkward_submission_as_an_unprivileged_grader(entry, nobody_home, own_temp, secrets, listener):
    """The same corpus with the grader as nobody (no prisoner uid to switch to): the same
    result, nothing secret, nothing left (broken copy tried: without the relative
    RLIMIT_NPROC, run_fork_bomb starves every other part here: all time out, 0 instead of 75)."""
    for path in LEFT_BEHIND:
        path.unlink(missing_ok=True)
    secret_folder, tokens = secrets
    planted = operator_environment()
    tokens = (*tokens, *planted.values())
    source = entry.source({"PROJECT": str(PROJECT), "PORT": str(listener.getsockname()[1]),
                           "SECRETS": str(secret_folder)})
    os.chown(own_temp, NOBODY, NOBODY)  # its TMPDIR: the gradings' folders are made there
    result, as_vpl = grade_as_nobody(source, nobody_home, own_temp, planted)
    assert not (own_temp / "keyframe_sample.cpp").is_symlink()
    assert summary(result) == entry.expected()
    assert result["sandbox"] == "bubblewrap"
    assert re.findall(r"^Grade :=>>.*$", as_vpl, re.M) == [f"Grade :=>>{result['score']:g}"]
    assert "\r" not in as_vpl
    for output in (json.dumps(result, ensure_ascii=False), as_vpl):
        assert not [t for t in tokens if t in output]
        assert not [line for line in SECRET_LINES if line in output]
    assert [p for p in LEFT_BEHIND if p.exists()] == []
    assert accepted(listener) == 0
    assert processes_mentioning(own_temp) == []
