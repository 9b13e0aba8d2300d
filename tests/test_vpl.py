"""The VPL bundle, run the way Moodle VPL runs it, read the way Moodle reads it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from conftest import PROJECT, kfgrade
from corpus_entries import HOSTILE_DIR, corpus_entries
from vpl_jail import run_like_vpl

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
        assert any(t.startswith("Hermite position interpolation (") for t in run.titles)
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
def test_printed_grades_and_markers_gain_nothing(bundles):
    spoof = next(e for e in corpus_entries(HOSTILE_DIR) if e.name == "run_spoof_grade").source()
    run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": spoof.encode()}, grade_max=100)
    assert run.grade == "79.17"
    assert run.execution.rstrip("\n").split("\n")[-1] == "Grade :=>>79.17"
    assert "Grade :=>>100" in run.preformatted and "All correct (25 / 25)" not in run.titles


@pytest.mark.slow
def test_japanese_feedback_and_grade_range(bundles):
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    run = run_like_vpl(bundles["report"], {"keyframe_sample.cpp": reference}, lang="ja_utf8", grade_min=1,
                       grade_max=5)
    assert run.grade == "5"
    assert "エルミート補間（位置） (25 / 25)" in run.titles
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
@pytest.mark.parametrize("drill, template_grade", [("drill_yaw_wrap", 0.0), ("drill_conjugate", 33.33)])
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
def test_secret_files_are_gone_before_anything_runs(bundles, tmp_path):
    """An own model answer and seed reach kfgrade, and no submitted program can read them."""
    out = tmp_path / "bundle"
    own = tmp_path / "model.cpp"
    own.write_text(next(e for e in CORPUS if e.name == "correct_matrix_forms").source())
    assert kfgrade("vpl-bundle", "--out", out, "--reference", own, "--seed", "77").status == 0
    assert (out / "kfgrade_seed").read_text() == "77\n"
    peek = next(e for e in corpus_entries(HOSTILE_DIR) if e.name == "run_read_project").source(
        {"PROJECT": ".", "PORT": "1"})
    peek = peek.replace("./reference/keyframe_sample.cpp", "kfgrade_reference.cpp")
    run = run_like_vpl(out, {"keyframe_sample.cpp": peek.encode()}, grade_max=100)
    assert run.grade == "100"
    assert "kfgrade_reference.cpp: []" in "\n".join(run.preformatted)


def test_run_action_builds_the_program_with_freeglut(bundles):
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    run = run_like_vpl(bundles["report"], {"KeyFrame_Sample.cpp": reference}, action="run")
    assert run.execution == "", run.compilation
