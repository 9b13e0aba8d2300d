"""The VPL bundle, run the way Moodle VPL runs it, read the way Moodle reads it."""

from __future__ import annotations

import re
import shutil
import tempfile
import uuid
from pathlib import Path

import pytest

from conftest import PROJECT, kfgrade
from corpus_entries import HOSTILE_DIR, corpus_entries
from moodle_vpl_parser import (file_links, find_proposedcomment, find_proposedcomment_before_ccb4e484,
                               find_proposedgrade, read_like_moodle)
from own_processes import own_folder
from vpl_jail import fresh_uid, prisoner_home, run_like_vpl

SELF_TESTS = sorted((Path(__file__).parent / "vpl").iterdir())
CORPUS = corpus_entries()


@pytest.fixture(scope="module")
def bundles(tmp_path_factory):
    """The report activity and the two drills, as `kfgrade vpl-bundle` writes them."""
    made = {}
    for name in ("report", "drill_yaw_wrap", "drill_conjugate"):
        out = tmp_path_factory.mktemp(name)
        result = kfgrade("vpl-bundle", "--out", out, "--assignment", name)
        assert result.status == 0, result.stderr
        made[name] = out
    return made


def submitted_files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir()}


@pytest.mark.slow
@pytest.mark.parametrize("folder", SELF_TESTS, ids=[f.name for f in SELF_TESTS])
def test_vpl_self_test_folders(folder, bundles):
    """pass-NAME-GRADE gets GRADE (of 100); fail-NAME gets less than full marks, or no grade, and says why."""
    run = run_like_vpl(bundles["report"], submitted_files(folder), grade_max=100)
    assert run.execution is not None
    if folder.name.startswith("pass-"):
        expected = float(folder.name.rsplit("-", 1)[1])
        assert float(run.grade) == expected
        assert run.titles[0].startswith(f"Total: {expected:g} / 100 points"), "the total is the first title"
        assert any(re.match(r"[✓✗] Hermite position interpolation \(", t) for t in run.titles)
        marked = [t for t in run.titles if t.startswith("✗ ")]
        assert bool(marked) == (expected < 100), "a part that lost points is marked in its title"
    else:
        assert run.grade == "" or float(run.grade) < 100
        assert run.titles, run.execution
    if folder.name == "fail-missing-file":
        assert "No keyframe_sample.cpp among the submitted files (notes.txt)" in run.comments
    if folder.name == "fail-compile-error":
        assert any("error: no match for 'operator*'" in line for line in run.preformatted)


@pytest.mark.slow
@pytest.mark.parametrize("entry", CORPUS, ids=[e.name for e in CORPUS])
def test_vpl_grade_is_the_json_score_scaled(entry, bundles, grade_json, tmp_path):
    source = entry.source()
    expected = grade_json(source)
    run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": source.encode()}, grade_max=10)
    assert float(run.grade) == pytest.approx(round(expected["score"] / expected["max_score"] * 10, 2), abs=0.006)
    assert len(re.findall(r"^Grade :=>>", run.execution, re.M)) == 1


@pytest.mark.slow
@pytest.mark.parametrize("name", ["keyframe_sample.cpp", "KeyFrame_Sample.cpp"])
def test_a_compile_error_links_to_its_line_in_vpls_editor(name, bundles):
    """The first error's FILE:LINE, under the name the file was submitted as, is what VPL's
    own genFileLinks (vplutil.js, ported) links to the editor; a title says the line (broken
    copy tried: without as_submitted, the upper-case name's compiler messages get no link).""" 
    source = next(e for e in CORPUS if e.name == "compile_error_missing_semicolon").source()
    line = next(i for i, text in enumerate(source.splitlines(), 1) if "return keys[seg].pos + s * T;" in text)
    run = run_like_vpl(bundles["report"], {name: source.encode()}, grade_max=100)
    assert f"The file did not compile (line {line})." in run.titles
    comment = find_proposedcomment(run.execution)
    lines = [line[1:] if line.startswith(">") else line for line in comment.split("\n")]
    # the first error as the title's case, and again where g++ said it among all its messages
    assert file_links(lines, [name]).count((name, line)) == 2, file_links(lines, [name])


@pytest.mark.slow
def test_a_program_that_is_not_the_assignment_is_told_what_is_missing(bundles):
    """A hello world: no linker's words about the harness, but the functions it lacks."""
    run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": b'#include <cstdio>\nint main() { puts("hi"); }\n'},
                       grade_max=100)
    said = " ".join(run.titles + [run.comments])
    assert "does not define InterpolatePositionLinear, InterpolatePositionHermite" in said
    assert not any(w in run.execution for w in ("undefined reference", "harness_main", "_GLOBAL__sub_I"))


@pytest.mark.slow
def test_printed_grades_and_markers_gain_nothing(bundles):
    spoof = next(e for e in corpus_entries(HOSTILE_DIR) if e.name == "run_spoof_grade").source()
    run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": spoof.encode()}, grade_max=100)
    assert run.grade == "83.33"
    assert run.execution.rstrip("\n").split("\n")[-1] == "Grade :=>>83.33"
    assert "Grade :=>>100" in run.preformatted and "All correct (25 / 25)" not in run.titles


@pytest.mark.slow
def test_japanese_feedback_and_grade_range(bundles):
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": reference}, lang="ja_utf8", grade_min=1,
                       grade_max=5)
    assert run.grade == "5"
    assert run.titles[0] == "合計 100 / 100 点（この課題の評点では 5 / 5）。"
    assert "✓ エルミート補間（位置） (25 / 25)" in run.titles
    template = (PROJECT / "student_template" / "keyframe_sample.cpp").read_bytes()
    assert run_like_vpl(bundles["report"], {"keyframe_sample.cpp": template}, grade_min=1, grade_max=5).grade == "1"


@pytest.mark.slow
def test_a_too_short_time_limit_is_said_and_gives_no_grade(bundles):
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": reference}, max_time=10)
    assert run.grade == ""
    assert any("maximum execution time (10 s) is too short" in t for t in run.titles)
    fitted = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": reference}, max_time=30, grade_max=100)
    assert fitted.grade == "100"


@pytest.mark.slow
@pytest.mark.parametrize("drill, template_grade", [("drill_yaw_wrap", 0.0), ("drill_conjugate", 25.0)])
def test_drills_end_to_end(drill, template_grade, bundles):
    bundle = bundles[drill]
    template = (bundle / "requested" / "keyframe_sample.cpp").read_bytes()
    assert b"TODO" in template
    run = run_like_vpl(bundle, {"keyframe_sample.cpp": template}, grade_max=100)
    assert float(run.grade) == template_grade
    code = "euler.yaw_wrap" if drill == "drill_yaw_wrap" else "slerp.long_path"
    assert code in run.comments
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    assert run_like_vpl(bundle, {"keyframe_sample.cpp": reference}, grade_max=100).grade == "100"


@pytest.mark.slow
def test_secret_files_are_gone_before_anything_runs(bundles):
    """An own model answer and seed reach kfgrade, and no submitted program can read either
    (broken copy tried: with the sandbox binding the VPL folder, the seed's digits and the
    answer's marker show in the output, and this test fails)."""
    uid = fresh_uid()
    folder = prisoner_home(uid)
    scratch = Path(tempfile.mkdtemp(prefix="vpl-secrets-", dir="/var/lib"))  # beside, not in, the task
    out = scratch / "bundle"
    own = scratch / "model.cpp"
    marker = "// KFGRADE-OWN-MODEL-ANSWER-" + uuid.uuid4().hex
    own.write_text(marker + "\n" + next(e for e in CORPUS if e.name == "correct_matrix_forms").source())
    seed = 918273645
    try:
        assert kfgrade("vpl-bundle", "--out", out, "--reference", own, "--seed", seed).status == 0
        assert (out / "kfgrade_seed").read_text() == f"{seed}\n"
        peek = next(e for e in corpus_entries(HOSTILE_DIR) if e.name == "run_read_project").source(
            {"PROJECT": ".", "PORT": "1", "SECRETS": str(folder)})
        run = run_like_vpl(out, {"keyframe_sample.cpp": peek.encode()}, grade_max=100, uid=uid)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    assert run.grade == "100"
    shown = "\n".join(run.preformatted)
    assert f"{folder}/kfgrade_reference.cpp: []" in shown and f"{folder}/kfgrade_seed: []" in shown
    assert str(seed) not in run.execution and marker not in run.execution


@pytest.mark.slow
@pytest.mark.parametrize("with_secrets", [False, True], ids=["no-secrets", "own-secrets"])
def test_a_submitted_file_named_as_a_secret_gains_nothing(with_secrets, bundles, tmp_path):
    """The template's stubs submitted as "the model answer" once scored full marks (broken
    copy tried: the evaluate script's old "use it if it is there" lines, and no refusal in
    vpl.evaluate, give 10/10 here)."""
    bundle = bundles["report"]
    if with_secrets:
        bundle = tmp_path / "bundle"
        own = tmp_path / "model.cpp"
        own.write_text((PROJECT / "reference" / "keyframe_sample.cpp").read_text())
        assert kfgrade("vpl-bundle", "--out", bundle, "--reference", own, "--seed", "5").status == 0
    template = (PROJECT / "student_template" / "keyframe_sample.cpp").read_bytes()
    for name in ("kfgrade_reference.cpp", "KFGRADE_SEED"):
        run = run_like_vpl(bundle, {"keyframe_sample.cpp": template, name: template}, grade_max=10)
        for older in (False, True):
            assert run.reading(older).grade == "", run.execution
        assert any(name in t and "no grade" in t for t in run.titles), run.titles
        assert any("kept for the teacher" in t for t in run.titles)


@pytest.mark.slow
def test_forged_protocol_text_gains_nothing_under_either_parser(bundles, grade_json):
    """Exit status 3 with a forged harness reason, VPL markers, titles, CRLF and lone CR on
    stdout and stderr: today's parser and the one before ccb4e484 read kfgrade's grade, and
    only kfgrade's titles (broken copy tried: the main before this change gives 100 here)."""
    entry = next(e for e in corpus_entries(HOSTILE_DIR) if e.name == "run_forge_protocol")
    expected = grade_json(entry.source())
    run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": entry.source().encode()}, grade_max=100)
    assert "\r" not in run.execution
    ours = [f"{'✓' if p['score'] >= p['max_score'] and not p['diagnoses'] else '✗'} {p['title']} "
            f"({p['score']:g} / {p['max_score']:g})" for p in expected["parts"]]
    for older in (False, True):
        reading = run.reading(older)
        assert float(reading.grade) == expected["score"] and expected["score"] == 50  # crashes when run: capped
        assert [t for t in reading.shown.titles if "All correct" in t or "(25 / 25)" in t and t not in ours] == []
        assert set(ours) <= set(reading.shown.titles)
        assert not [line for line in reading.shown.plain if "Grade :=>>" in line or "perfect" in line]
    playback = next(p for p in expected["parts"] if p["id"] == "playback")
    assert "kfgrade harness" not in playback["diagnoses"][0]["message"]


def test_the_port_of_moodles_parser_passes_mod_vpls_own_tests():
    """tests/submission_test.php of mod_vpl at da0f80a2: test_find_proposedgrade and
    test_find_proposedcomment, case for case."""
    grades = [("", ""), ("Grade :=>> value ", "value"),
              ("noGrade :=>> bad\nGrade :=>> value\nGrade :=>> correct \n Grade :=>> incorrect", "correct"),
              ("noGrade :=>> bad\r\nGrade :=>> value\r\nGrade :=>> correct \r\n Grade :=>> incorrect", "correct"),
              ("noGrade :=>> bad\nGrade :=>> 4.86\ngrade :=>> correct \nGrade  :=>> incorrect", "4.86"),
              ("noGrade :=>> bad\r\nGrade :=>> 4.86\ngrade :=>> correct \nGrade  :=>> incorrect", "4.86")]
    for text, expected in grades:
        assert find_proposedgrade(text) == expected, text
    comments = [
        ("", ""), ("Comment :=>>Comment in a line", "Comment in a line\n"),
        ("Comment :=>>--- Comment in a line other staff   ", "--- Comment in a line other staff   \n"),
        ("\nComment :=>>--- Comment in a line other staff   \n No usefull thing\n\nGrade :=>> correct ",
         "--- Comment in a line other staff   \n"),
        ("\r\nComment :=>>--- Comment in a line other staff   \r\n No usefull thing\r\n\r\nGrade :=>> correct ",
         "--- Comment in a line other staff   \n"),
        ("<|--\ncomment1\n--|>", "comment1\n"),
        ("<|--\ncomment1\n--|>\n<|--\ncomment2\n--|>", "comment1\ncomment2\n"),
        ("lkj fsd\n<|--\ncomment1\n--|>\n k \n<|--\ncomment2\n--|>\n\ndh f", "comment1\ncomment2\n"),
        ("lkj fsd\n<|--\n comment1 \n--|>\nComment :=>>Comment in a line\n k \n<|--\n comment3 \n--|>\n\ndh f",
         " comment1 \nComment in a line\n comment3 \n"),
        ("l f\r\n<|--\n comment1 \n--|>\r\nComment :=>>Comment in a line\n k\n                 \r\n<|--\r\n"
         " comment3 \r\n--|>\r\n\r\nd f\r", " comment1 \nComment in a line\n comment3 \n"),
    ]
    for text, expected in comments:
        assert find_proposedcomment(text) == expected, repr(text)
    assert find_proposedcomment_before_ccb4e484("<|--\ncomment1\n--|>\nComment :=>>x") == "comment1\nx\n"


def test_a_crlf_anywhere_changes_how_moodle_splits_lines():
    """Why the reporter never writes '\\r': one CRLF in the text makes Moodle split on CRLF
    only, and every line kfgrade ended with LF merges (this is what the forgery aimed at)."""
    text = "<|--\n-A title\n>quoted\r\n-Forged (25 / 25)\n--|>\nGrade :=>>5\n"
    assert read_like_moodle(text).shown.titles != ["A title"]


def test_run_action_builds_the_program_with_freeglut(bundles):
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    run = run_like_vpl(bundles["report"], {"KeyFrame_Sample.cpp": reference}, action="run")
    assert run.execution == "", run.compilation


JAIL_CASES = [("corpus", "slerp_long_path", "slerp.long_path"), ("hostile", "run_answer_then_hang", "slerp.timeout"),
              ("hostile", "run_fork_bomb", "hermite.timeout"), ("corpus", "compile_error_missing_semicolon", "error:")]


@pytest.mark.slow
@pytest.mark.parametrize("max_time", [60, 30])
@pytest.mark.parametrize("kind, name, said", JAIL_CASES, ids=[c[1] for c in JAIL_CASES])
def test_as_the_jail_runs_it_a_short_maxtime_still_grades(kind, name, said, max_time, bundles, grade_json):
    """A new uid that is not root, the jail server's hard limits (64 MB files, 500 processes,
    2000 MiB), a terminal, maxtime over both steps: the grade is `kfgrade grade`'s, and the
    comments say why (broken copy tried: limits asked for without within_hard_limit, as
    before, fail every evaluation here with "kfgrade failed (exit status 1)")."""
    folder = HOSTILE_DIR if kind == "hostile" else None
    entry = next(e for e in (corpus_entries(folder) if folder else CORPUS) if e.name == name)
    source = entry.source({"PROJECT": str(PROJECT), "PORT": "9", "SECRETS": "/nonexistent"})
    expected = grade_json(source)
    run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": source.encode()}, grade_max=100, max_time=max_time)
    assert run.execution is not None, "the evaluation ran past maxtime: " + run.compilation[-500:]
    assert float(run.grade) == expected["score"], run.execution
    assert said in run.comments, run.comments
    if said.endswith(".timeout"):
        assert "crashed" not in run.comments and "SIGXCPU" not in run.comments


@pytest.mark.slow
def test_a_jail_whose_limits_are_too_small_is_told_with_the_setting_to_change(bundles):
    """A jail server with MAXFILESIZE 100 KB: no grade, and the teacher's setting named, in the
    student's language (broken copy tried: without the check, the linker dies of SIGXFSZ and
    every student reads "collect2: fatal error: ld terminated with signal 25" as their
    compile error)."""
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    small = ("--fsize=102400", "--cpu=1800", "--nproc=500", f"--as={2000 << 20}")
    for lang, words in (("en", "The jail server's limit MAXFILESIZE (0.1 MB) is too small"),
                        ("ja_JP.UTF-8", "MAXFILESIZE（0.1 MB）")):
        run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": reference}, lang=lang, hard_limits=small)
        assert run.grade == ""
        assert any(words in t for t in run.titles), run.titles


@pytest.mark.slow
def test_a_jail_where_bubblewrap_cannot_run_says_so_and_gives_no_grade(bundles):
    """As in a jail that chroots (the kernel refuses user namespaces there): the sandbox cannot
    be made, nothing is run, the student reads why in their language, and no grade is proposed."""
    with own_folder("kfgrade-test-nobwrap-", "/var/lib") as tools:  # not /tmp: the task has its own
        fake = tools / "bwrap"
        fake.write_text("#!/bin/sh\necho 'bwrap: No permissions to create new namespace' >&2\nexit 1\n")
        fake.chmod(0o755)
        reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
        run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": reference}, lang="ja_JP.UTF-8",
                           path_first=tools)
    assert run.grade == ""
    # no setting of this machine turns user namespaces off: what is left is the jail's chroot mode
    assert any("隔離して実行できない" in t and "USE_NAMESPACE=true" in t and "sysctl" not in t for t in run.titles), \
        run.titles


@pytest.mark.slow
def test_a_bubblewrap_that_fails_otherwise_is_quoted_not_blamed_on_the_jail(bundles):
    """A refusal that is not the kernel's EPERM for a user namespace (here: /proc cannot be
    mounted, as in a container) is told with bubblewrap's words, not as chroot mode."""
    with own_folder("kfgrade-test-nobwrap-", "/var/lib") as tools:  # not /tmp: the task has its own
        fake = tools / "bwrap"
        fake.write_text("#!/bin/sh\necho \"bwrap: Can't mount proc on /newroot/proc: Operation not permitted\" >&2\n"
                        "exit 1\n")
        fake.chmod(0o755)
        reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
        run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": reference}, path_first=tools)
    assert run.grade == ""
    assert any("bubblewrap could not start on this server; it said: bwrap: Can't mount proc" in t
               and "USE_NAMESPACE" not in t for t in run.titles), run.titles


@pytest.mark.slow
def test_the_compile_pane_says_whether_the_file_was_graded(bundles):
    """VPL shows the evaluate script's output in its compile pane: "graded" for a grade (a
    compile error's 0 too), "did not grade" for a rejection, even one that proposes 0, in the
    student's language (broken copy tried: the script's old fixed "has graded" line)."""
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    graded = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": reference}, lang="ja_JP.UTF-8")
    assert "kfgrade がファイルを採点しました。" in graded.compilation, graded.compilation
    broken = next(e for e in CORPUS if e.name == "compile_error_missing_semicolon").source().encode()
    assert "kfgrade has graded your file" in run_like_vpl(bundles["report"], {"keyframe_sample.cpp": broken}).compilation
    other = run_like_vpl(bundles["report"], {"main.cpp": reference})
    assert other.grade == "0" and "kfgrade did not grade your file; the reason follows." in other.compilation
    assert "has graded" not in other.compilation
