"""Diagnoses that point at the line of thinking that went wrong: where the wrong values
are is said when it is a clue (broken copy tried: pattern() returning None leaves only
"Wrong values" and these fail)."""

from __future__ import annotations

import pytest

from corpus_entries import CORPUS_DIR, CorpusEntry


@pytest.mark.parametrize("name, code, en, ja", [
    ("hermite_wrong_tangents_times_t_squared", "hermite.wrong", "Scenarios whose segments all last 1 s pass",
     "どの区間も 1 秒のシナリオは正しく"),
    ("hermite_wrong_last_tangent_zero", "hermite.wrong", "Only the last segment is wrong", "最後の区間だけが誤りです"),
])
def test_where_the_wrong_values_are_is_said(name, code, en, ja, grade_json):
    source = CorpusEntry(name, CORPUS_DIR / f"{name}.cpp").source()
    for lang, words in (("en", en), ("ja", ja)):
        result = grade_json(source, lang)
        messages = [d["message"] for p in result["parts"] for d in p["diagnoses"] if d["code"] == code]
        assert messages and words in messages[0], messages


def test_no_clue_is_made_up(grade_json):
    """A Bézier without its thirds fails everywhere alike: it is named, with no pattern sentence."""
    source = CorpusEntry("bezier_no_third", CORPUS_DIR / "bezier_no_third.cpp").source()
    messages = [d["message"] for p in grade_json(source)["parts"] for d in p["diagnoses"]]
    assert messages and not any("segment is wrong" in m or "pass and" in m for m in messages)


def test_the_known_mistake_factor_is_the_rubric_s(tmp_path, toolchain, sandbox):
    """"Behaves like a mutant" is within the rubric's same_mistake_factor times the tolerance
    (it was a 10 written in compare.py): at a factor far too small, the mutant no longer names
    the scenarios where its floats differ from the submission's at all."""
    import shutil

    from grader.pipeline import grade_submission
    from grader.rubric import ASSIGNMENTS_DIR, load_assignment

    shutil.copy(ASSIGNMENTS_DIR / "scenarios.toml", tmp_path / "scenarios.toml")
    text = (ASSIGNMENTS_DIR / "report.toml").read_text(encoding="utf-8")
    (tmp_path / "report.toml").write_text(text.replace("same_mistake_factor = 10", "same_mistake_factor = 1e-30"),
                                          encoding="utf-8")
    source = CorpusEntry("bezier_no_third", CORPUS_DIR / "bezier_no_third.cpp").source().encode()
    codes = {}
    for rubric in (ASSIGNMENTS_DIR / "report.toml", tmp_path / "report.toml"):
        report = grade_submission(source, assignment=load_assignment(rubric), toolchain=toolchain, sandbox=sandbox)
        codes[rubric.parent.name] = [d.code for p in report.parts for d in p.diagnoses]
    assert codes["assignments"] == ["bezier.no_third"]
    assert "bezier.wrong" in codes[tmp_path.name], "where the floats differ at all, the mutant no longer explains"


def test_reading_the_global_keyframes_is_said_with_what_else_is_wrong(grade_json):
    """A Hermite whose tangent helper reads the global keyframes: named, and told that with the
    right keys it would be right; with a second mistake (the end tangent halved) as well, told
    that something else is wrong too, and that mistake is diagnosed on the values the function
    gives with the right keys (broken copy tried: without with_keys_in_global the second
    diagnosis is missing)."""
    source = CorpusEntry("hermite_reads_global_keyframes", CORPUS_DIR / "hermite_reads_global_keyframes.cpp").source()
    only = grade_json(source)
    [hermite] = [p for p in only["parts"] if p["id"] == "hermite"]
    assert [d["code"] for d in hermite["diagnoses"]] == ["hermite.reads_global_keyframes"]
    assert "using keys is the whole fix" in hermite["diagnoses"][0]["message"]
    both = grade_json(source.replace("Tangent(seg + 1) * T;", "Tangent(seg + 1) * T * 0.5f;"), "ja")
    [hermite] = [p for p in both["parts"] if p["id"] == "hermite"]
    codes = [d["code"] for d in hermite["diagnoses"]]
    assert codes[0] == "hermite.reads_global_keyframes" and len(codes) == 2, codes
    assert "ほかにも誤りがあります" in hermite["diagnoses"][0]["message"]
