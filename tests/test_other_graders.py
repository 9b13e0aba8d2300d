"""Gradescope's and PrairieLearn's results, by their consumers' rules (FORMATS.md): in
Gradescope a test that lost points is `failed` (a compile error used to give passed tests at
0 / 25) and a compile error's output carries the compiler's words; in PrairieLearn a file that
cannot be graded is `gradable: false`. (Broken copy tried: status from the diagnoses alone
passes the compile error's tests again and fails here.)"""

from __future__ import annotations

import pytest

from corpus_entries import CORPUS_DIR, REFERENCE, CorpusEntry
from grader.batch.outputs import gradescope_results, prairielearn_results


def corpus(name: str) -> str:
    return CorpusEntry(name, CORPUS_DIR / f"{name}.cpp").source()


@pytest.fixture(scope="module")
def results(grade_json):
    return {"correct": grade_json(REFERENCE.read_text(encoding="utf-8")),
            "partial": grade_json(corpus("slerp_long_path")),
            "compile_error": grade_json(corpus("compile_error_missing_semicolon")),
            "rejected": grade_json(b'#include <cstdio>\nint main() { puts("hi"); }\n')}


def test_gradescope_fails_every_test_that_lost_points(results):
    for case, result in results.items():
        tests = gradescope_results(result)["tests"]
        for test, part in zip(tests, result["parts"]):
            lost = part["score"] < part["max_score"] or result["status"] != "graded"
            if lost:
                assert test["status"] == "failed", (case, test)
        if case == "correct":
            assert all(t["status"] == "passed" for t in tests)
    partial = {t["tags"][0]: t["status"] for t in gradescope_results(results["partial"])["tests"]}
    assert partial["slerp"] == "failed" and partial["hermite"] == "passed"
    assert all(t["status"] == "failed" for t in gradescope_results(results["compile_error"])["tests"])


def test_gradescope_shows_a_compile_errors_words(results):
    output = gradescope_results(results["compile_error"])["output"]
    assert "expected ',' or ';' before 'return'" in output and "Line " in output


def test_prairielearn_does_not_grade_what_cannot_be_graded(results):
    assert prairielearn_results(results["correct"])["gradable"] is True
    assert prairielearn_results(results["partial"])["gradable"] is True
    for case in ("compile_error", "rejected"):
        answer = prairielearn_results(results[case])
        assert answer["gradable"] is False and answer["message"], case
