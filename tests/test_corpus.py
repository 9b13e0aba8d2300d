"""The corpus graded end to end: every correct variant at full marks, every
mutant losing points in its own part only, with its diagnosis."""

from __future__ import annotations

import json

import pytest

from corpus_entries import corpus_entries, summary
from grader.rubric import PART_ORDER

ENTRIES = corpus_entries()


@pytest.mark.slow
@pytest.mark.parametrize("entry", ENTRIES, ids=[e.name for e in ENTRIES])
def test_corpus_entry_grades_as_expected(entry, grade_json, update_goldens):
    got = summary(grade_json(entry.source()))
    if update_goldens:
        entry.expected_file.write_text(json.dumps(got, indent=1) + "\n", encoding="utf-8")
    assert got == entry.expected()


@pytest.mark.parametrize("entry", ENTRIES, ids=[e.name for e in ENTRIES])
def test_expectation_is_the_named_outcome(entry):
    """A file named PART_... loses points (or is diagnosed) in PART only; correct_... nowhere."""
    expected = entry.expected()
    prefix = entry.name.split("_", 1)[0]
    if prefix == "correct":
        assert expected == {"status": "graded", "score": 100.0, "parts": {}}
    elif prefix in PART_ORDER:
        assert list(expected["parts"]) == [prefix]
        codes = expected["parts"][prefix]["codes"]
        assert codes and all(c.startswith(prefix + ".") for c in codes)
        kind = entry.name.split("_", 1)[1]
        assert any(kind.startswith(c.split(".", 1)[1]) or c.split(".", 1)[1] in kind for c in codes), codes
    else:
        assert prefix == "compile" and expected["status"] == "compile_error"
