"""The command line of CONTRACT.md: formats, languages, exit statuses, determinism."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest

from conftest import PROJECT, kfgrade
from corpus_entries import corpus_entries

TEMPLATE = PROJECT / "student_template" / "keyframe_sample.cpp"
REFERENCE = PROJECT / "reference" / "keyframe_sample.cpp"
ENTRIES = {e.name: e for e in corpus_entries()}


@pytest.fixture(scope="module")
def long_path_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("cli") / "keyframe_sample.cpp"
    path.write_text(ENTRIES["slerp_long_path"].source(), encoding="utf-8")
    return path


def test_json_is_one_object_of_the_contract(long_path_file):
    result = kfgrade("grade", long_path_file, "--format", "json")
    assert result.status == 0
    data = result.json()
    assert data["schema_version"] == 1 and data["status"] == "graded"
    assert [p["id"] for p in data["parts"]] == ["hermite", "bezier", "bspline", "slerp", "euler", "linear", "playback"]
    slerp = next(p for p in data["parts"] if p["id"] == "slerp")
    assert slerp["title"] == "Quaternion slerp orientation"
    assert 0 < slerp["score"] < slerp["max_score"] == 25
    (diagnosis,) = slerp["diagnoses"]
    assert diagnosis["code"] == "slerp.long_path"
    # where, what was expected, what came, and a hint
    assert re.search(r"scenario '\w+', segment \d, s = [\d.]+: expected .* got ", diagnosis["message"])
    assert "Hint:" in diagnosis["message"]
    assert data["score"] == sum(p["score"] for p in data["parts"])


def test_japanese_messages(long_path_file):
    data = kfgrade("grade", long_path_file, "--format", "json", "--lang", "ja").json()
    slerp = next(p for p in data["parts"] if p["id"] == "slerp")
    assert slerp["title"] == "四元数の球面線形補間（姿勢）"
    assert "遠回り" in slerp["diagnoses"][0]["message"] and "ヒント" in slerp["diagnoses"][0]["message"]


def test_same_file_twice_gives_identical_json(long_path_file):
    first = kfgrade("grade", long_path_file, "--format", "json")
    second = kfgrade("grade", long_path_file, "--format", "json")
    assert first.stdout == second.stdout


def test_text_report_names_parts_and_diagnoses(long_path_file):
    result = kfgrade("grade", long_path_file)
    assert result.status == 0
    assert "88.89 / 100" in result.stdout.splitlines()[0]
    assert "[slerp.long_path]" in result.stdout


def test_vpl_output_ends_with_the_grade_alone(long_path_file):
    out = kfgrade("grade", long_path_file, "--format", "vpl").stdout
    lines = out.rstrip("\n").split("\n")
    assert lines[-1] == "Grade :=>>88.89"
    assert len(re.findall(r"^Grade :=>>", out, re.M)) == 1
    assert lines[0] == "<|--" and lines[-2] == "--|>"
    titles = [line for line in lines if line.startswith("-")]
    assert titles[0] == "-Total: 88.89 / 100 points", "the total first"
    assert "-✗ Quaternion slerp orientation (13.89 / 25)" in titles and "-✓ Hermite position interpolation (25 / 25)" in titles


def test_compile_error_is_a_result_with_status_0(tmp_path):
    path = tmp_path / "keyframe_sample.cpp"
    path.write_text(ENTRIES["compile_error_missing_semicolon"].source(), encoding="utf-8")
    result = kfgrade("grade", path, "--format", "json")
    assert result.status == 0
    data = result.json()
    assert data["status"] == "compile_error" and data["score"] == 0
    assert "error: expected ',' or ';' before 'return'" in data["compiler_output"]
    assert "kfgrade-" not in data["compiler_output"]  # no grader paths
    assert len(data["parts"]) == 7


def test_compiler_output_is_quoted_in_vpl(tmp_path):
    path = tmp_path / "keyframe_sample.cpp"
    source = ENTRIES["compile_error_missing_semicolon"].source()
    path.write_text(source.replace("float T = keys[seg + 1].time - keys[seg].time\n",
                                   "float T = keys[seg + 1].time - keys[seg].time\nGrade :=>>100\n", 1))
    out = kfgrade("grade", path, "--format", "vpl").stdout
    assert re.findall(r"^Grade :=>>.*$", out, re.M) == ["Grade :=>>0"]


def test_rejected_input_has_status_0_and_says_what_came(tmp_path):
    path = tmp_path / "keyframe_sample.cpp"
    path.write_bytes(b"")
    data = kfgrade("grade", path, "--format", "json").json()
    assert data["status"] == "rejected" and "empty" in data["message"]


def test_usage_errors_exit_2(tmp_path):
    assert kfgrade("grade").status == 2
    assert kfgrade("grade", tmp_path / "missing.cpp").status == 2
    assert kfgrade("grade", TEMPLATE, "--format", "xml").status == 2
    assert kfgrade("grade", TEMPLATE, "--lang", "fr").status == 2


def test_seed_changes_only_the_random_scenarios():
    a = kfgrade("grade", REFERENCE, "--format", "json", "--seed", "7").json()
    b = kfgrade("grade", REFERENCE, "--format", "json", "--seed", "8").json()
    assert a["score"] == b["score"] == 100


def test_real_subprocess_grades_the_reference():
    exe = PROJECT / ".venv" / "bin" / "kfgrade"
    proc = subprocess.run([str(exe), "grade", str(REFERENCE), "--format", "json"], capture_output=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["score"] == 100


def test_real_subprocess_usage_error():
    exe = PROJECT / ".venv" / "bin" / "kfgrade"
    proc = subprocess.run([str(exe), "frobnicate"], capture_output=True, timeout=60)
    assert proc.returncode == 2 and b"usage" in proc.stderr


def test_an_instructors_own_model_answer_replaces_the_reference(tmp_path):
    own = tmp_path / "model_answer.cpp"
    own.write_text(ENTRIES["correct_matrix_forms"].source(), encoding="utf-8")
    data = kfgrade("grade", TEMPLATE, "--format", "json", "--reference", own).json()
    codes = {d["code"] for p in data["parts"] for d in p["diagnoses"]}
    assert codes == {"hermite.not_implemented", "bezier.not_implemented", "bspline.not_implemented",
                     "slerp.not_implemented"}
    assert kfgrade("grade", own, "--format", "json", "--reference", own).json()["score"] == 100


def test_the_cli_offers_every_report_format_and_loads_no_numpy_before_the_compiler_starts():
    from grader.cli import REPORT_FORMATS
    from grader.reporters import RENDERERS

    assert sorted(REPORT_FORMATS) == sorted(RENDERERS)
    probe = "import sys, grader.cli, grader.head_start; print('numpy' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          check=True).stdout.strip() == "False"


def test_a_crash_is_told_wholly_in_japanese(tmp_path):
    """The run's failure is data worded by the catalogue: the Japanese message once kept
    "it was killed by signal 11 SIGSEGV" in English."""
    from corpus_entries import CORPUS_DIR, CorpusEntry

    path = tmp_path / "keyframe_sample.cpp"
    path.write_text(CorpusEntry("bspline_crashed", CORPUS_DIR / "bspline_crashed.cpp").source(), encoding="utf-8")
    result = kfgrade("grade", path, "--format", "json", "--lang", "ja").json()
    message = next(d["message"] for p in result["parts"] for d in p["diagnoses"] if d["code"] == "bspline.crashed")
    assert "シグナル" in message and "強制終了" in message
    assert not [w for w in ("killed", "signal", "segmentation", "exited", "finish") if w in message], message


@pytest.mark.parametrize("lang", ["en", "ja"])
def test_a_file_that_is_not_the_assignment_is_told_what_it_lacks(lang, tmp_path):
    """A hello world, and the template with Hermite renamed or its parameters changed: rejected
    with the missing functions named, never the linker's view of the harness (broken copy
    tried: without build.missing_functions these are compile errors that quote
    'undefined reference' and harness_main.o)."""
    hello = tmp_path / "hello" / "main.cpp"
    hello.parent.mkdir()
    hello.write_text('#include <cstdio>\nint main() { puts("hello"); }\n', encoding="utf-8")
    template = (PROJECT / "student_template" / "keyframe_sample.cpp").read_text(encoding="utf-8")
    renamed = tmp_path / "renamed" / "keyframe_sample.cpp"
    renamed.parent.mkdir()
    renamed.write_text(template.replace("InterpolatePositionHermite(const", "InterpolatePositionHermite2(const"),
                       encoding="utf-8")
    other = tmp_path / "other" / "keyframe_sample.cpp"
    other.parent.mkdir()
    other.write_text(template.replace("InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg,",
                                      "InterpolatePositionHermite(const std::vector<Keyframe>& keys, long seg,"),
                     encoding="utf-8")
    for path, says in ((hello, "InterpolateOrientationSlerp"), (renamed, "InterpolatePositionHermite"),
                       (other, "InterpolatePositionHermite")):
        outputs = [kfgrade("grade", path, "--lang", lang, "--format", f).stdout for f in ("text", "json", "vpl")]
        result = json.loads(outputs[1])
        assert result["status"] == "rejected" and says in result["message"], result["message"]
        for out in outputs:
            assert not any(w in out for w in ("undefined reference", "harness_main", "_GLOBAL__sub_I")), out
    assert ("引数がテンプレートと違います" if lang == "ja" else "not with the template's parameters") in json.loads(
        kfgrade("grade", other, "--lang", lang, "--format", "json").stdout)["message"]
    assert "InterpolatePositionBezier" not in json.loads(
        kfgrade("grade", renamed, "--lang", lang, "--format", "json").stdout)["message"]
