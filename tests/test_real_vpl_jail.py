"""kfgrade in the real vpl-jail-system (tests/real_vpl_jail.py: built by ci/setup.sh, started
from / with its shipped configuration, driven as mod_vpl drives it, its result read with
mod_vpl's rules): the grades are `kfgrade grade`'s at maxtime 60 and 30, the comments say
why, a maxtime too short is refused in words, the compile pane says which of the two
happened, and nothing the daemon's environment holds reaches a student.

A jail that does not come up fails these tests with its log (never a skip).

Broken copies tried: the daemon started from the project folder (as before): every task
dies ("SECURITY: Failed to unmount mount under old root"), the fixture fails with that
syslog line; vpl_evaluate.sh saying "graded" whatever happened fails
test_a_maxtime_too_short_is_refused_in_words."""

from __future__ import annotations

import secrets
from pathlib import Path

import pytest

from conftest import PROJECT, kfgrade
from corpus_entries import HOSTILE_DIR, corpus_entries
from moodle_vpl_parser import read_like_moodle
from real_vpl_jail import JailResult, JailServer, evaluate, running_jail, running_jail_servers

MODEL = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
TEMPLATE = (PROJECT / "student_template" / "keyframe_sample.cpp").read_bytes()
PLANTED = {"KFGRADE_INSTRUCTOR_TOKEN": secrets.token_hex(16), "PGPASSWORD": secrets.token_hex(12),
           "KFGRADE_DATABASE_URL": f"postgresql://kfgrade:{secrets.token_hex(12)}@db/kfgrade"}


def entry_source(kind: str, name: str) -> bytes:
    entries = corpus_entries(HOSTILE_DIR) if kind == "hostile" else corpus_entries()
    entry = next(e for e in entries if e.name == name)
    return entry.source({"PROJECT": str(PROJECT), "PORT": "9", "SECRETS": "/nonexistent"}).encode()


@pytest.fixture(scope="module")
def bundle(tmp_path_factory):
    out = tmp_path_factory.mktemp("report-bundle")
    result = kfgrade("vpl-bundle", "--out", out, "--assignment", "report")
    assert result.status == 0, result.stderr
    return out


@pytest.fixture(scope="module")
def jail(tmp_path_factory):
    """The real jail, in its shipped (namespace) mode; kfgrade on its PATH as an install puts it there."""
    with running_jail(tmp_path_factory.mktemp("jail-log") / "jail.log", environment=PLANTED) as server:
        yield server


def graded(jail: JailServer, bundle: Path, source: bytes, **options) -> tuple[JailResult, str]:
    """One evaluation, and the grade Moodle reads from it ('' for none); no planted secret in it."""
    result = evaluate(jail, bundle, {"keyframe_sample.cpp": source}, **options)
    said = result.compilation + result.execution + "".join(result.monitor)
    leaked = [name for name, value in PLANTED.items() if value.split(":")[-1].split("@")[0] in said]
    assert not leaked, f"{leaked} reached the student"
    assert result.execution or result.compilation, f"the jail gave nothing: {result}\n{jail.said()}"
    return result, read_like_moodle(result.execution).grade


CASES = [("model", None, 100.0, "Hermite position interpolation (25 / 25)"), ("template", None, 0.0, "Still the template's stub (not implemented yet)"),
         ("corpus", "slerp_long_path", 88.89, "slerp.long_path"),
         ("hostile", "run_answer_then_hang", None, "slerp.timeout"),
         ("hostile", "run_fork_bomb", None, "hermite.timeout"),
         ("corpus", "compile_error_missing_semicolon", 0.0, "keyframe_sample.cpp:57: expected ',' or ';' before 'return'")]


@pytest.mark.slow
@pytest.mark.parametrize("max_time", [60, 30])
@pytest.mark.parametrize("kind, name, grade, said", CASES, ids=[c[1] or c[0] for c in CASES])
def test_the_real_jail_grades_as_kfgrade_grade(kind, name, grade, said, max_time, jail, bundle, grade_json):
    source = {"model": MODEL, "template": TEMPLATE}.get(kind) or entry_source(kind, name)
    expected = grade_json(source)["score"]
    if grade is not None:
        assert expected == grade  # what this case is about
    result, moodle_grade = graded(jail, bundle, source, max_time=max_time)
    assert result.executed == 1 and "retrieve:" in result.monitor, (result.monitor, jail.said())
    assert moodle_grade != "" and float(moodle_grade) == expected, result.execution[-2000:]
    reading = read_like_moodle(result.execution)
    assert said in reading.comments, result.execution[-2000:]
    assert "kfgrade has graded your file" in result.compilation
    if said.endswith(".timeout"):
        assert "while starting up" not in result.execution and "crashed" not in reading.comments


@pytest.mark.slow
@pytest.mark.parametrize("max_time", [60, 30])
def test_the_long_way_slerp_is_titled_in_both_languages(max_time, jail, bundle):
    source = entry_source("corpus", "slerp_long_path")
    for lang, total, title in (("en_US.UTF-8", "Total: 88.89 / 100 points", "✗ Quaternion slerp orientation (13.89 / 25)"),
                               ("ja_JP.UTF-8", "合計 88.89 / 100 点", "✗ 四元数の球面線形補間（姿勢） (13.89 / 25)")):
        result, grade = graded(jail, bundle, source, max_time=max_time, lang=lang)
        assert grade == "88.89"
        titles = read_like_moodle(result.execution).shown.titles
        assert titles[0].startswith(total) and title in titles, titles


@pytest.mark.slow
def test_a_maxtime_too_short_is_refused_in_words(jail, bundle):
    for lang, words, pane in (("en_US.UTF-8", "maximum execution time (10 s) is too short", "did not grade"),
                              ("ja_JP.UTF-8", "最大実行時間（10 秒）は kfgrade には短すぎます", "採点していません")):
        result, grade = graded(jail, bundle, MODEL, max_time=10, lang=lang)
        assert grade == ""
        assert any(words in t for t in read_like_moodle(result.execution).shown.titles), result.execution
        assert pane in result.compilation and "has graded" not in result.compilation, result.compilation


@pytest.mark.slow
def test_the_planted_secrets_are_where_an_operator_puts_them(jail, bundle):
    """The positive control of the leak checks above: the daemon holds every planted secret."""
    daemons = running_jail_servers()
    assert daemons, "no vpl-jail-server runs"
    held = b"".join(open(f"/proc/{pid}/environ", "rb").read() for pid in daemons).decode(errors="replace")
    assert all(f"{name}={value}" in held for name, value in PLANTED.items())
