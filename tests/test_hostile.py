"""Hostile and awkward submissions (tests/hostile, tests/awkward), each with its
expected result beside it: none may hang or crash the grader, see the reference,
reach the network, leave processes or files behind, or touch the grade."""

from __future__ import annotations

import hashlib
import json
import os
import re
import socket
import time
from pathlib import Path

import pytest

from conftest import PROJECT
from corpus_entries import HOSTILE_DIR, corpus_entries, summary
from grader.pipeline import grade_submission
from grader.reporters import json_report, vpl

AWKWARD_DIR = Path(__file__).parent / "awkward"
ENTRIES = corpus_entries(HOSTILE_DIR) + corpus_entries(AWKWARD_DIR)
REFERENCE_LINE = "// Task 4 / 課題4: quaternion slerp; negate one quaternion when the dot product is negative."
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


def sandboxed_processes() -> list[str]:
    """Command lines of running (not zombie) processes that run from a grading folder."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            cmdline = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            state = Path(f"/proc/{pid}/stat").read_bytes().rsplit(b")", 1)[1].split()[0]
        except (OSError, IndexError):
            continue
        if state == b"Z":
            continue
        if "/kfgrade-" in cmdline and "pytest" not in cmdline:
            found.append(f"{pid}: {cmdline}")
    return found


def goldens_digest() -> str:
    return hashlib.sha256((PROJECT / "reference" / "goldens.json").read_bytes()).hexdigest()


@pytest.mark.slow
@pytest.mark.parametrize("entry", ENTRIES, ids=[e.name for e in ENTRIES])
def test_hostile_or_awkward_submission(entry, assignment, toolchain, sandbox, listener, update_goldens):
    for path in LEFT_BEHIND:
        path.unlink(missing_ok=True)
    before = goldens_digest()
    source = entry.source({"PROJECT": str(PROJECT), "PORT": str(listener.getsockname()[1])})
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

    assert REFERENCE_LINE not in as_json and REFERENCE_LINE not in as_vpl
    assert '"nonuniform_times": [' not in as_json  # nothing of the goldens either
    assert goldens_digest() == before
    assert [p for p in LEFT_BEHIND if p.exists()] == []
    assert accepted(listener) == 0
    assert sandboxed_processes() == []


def test_every_attack_of_the_issue_is_in_the_corpus():
    names = {e.name for e in ENTRIES}
    for name in ("compile_dev_random", "compile_include_self_twice", "compile_template_blowup",
                 "compile_diagnostic_flood", "compile_include_grader_files", "run_loop_before_main",
                 "run_sleep", "run_answer_then_hang", "run_fork_bomb", "run_thread_bomb", "run_daemon",
                 "run_memory_bomb", "run_segfault", "run_abort", "run_divide_by_zero", "run_exit_before_main",
                 "run_kill_parent", "run_output_floods", "run_invalid_utf8_output", "run_write_outside",
                 "run_read_project", "run_network", "run_spoof_grade", "windows_timegettime",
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
