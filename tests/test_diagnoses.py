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
