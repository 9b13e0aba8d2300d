"""The class view (summary.html) of the batch's class of 200: what it shows, in the batch's
language, and Debian's chromium sorting its table and opening a report from it."""

from __future__ import annotations

import json
import shutil

import pytest

from conftest import PROJECT
from corpus_entries import corpus_entries
from grader.batch.store import StoredResult
from grader.batch.summary import summarise
from test_service_browser import CHROMIUM, CHROMIUM_FLAGS

SOURCES = {e.name: e.source() for e in corpus_entries()}
TEMPLATE = (PROJECT / "student_template" / "keyframe_sample.cpp").read_text(encoding="utf-8")


def stored(pid: str, result: dict, name: str | None = None) -> StoredResult:
    return StoredResult(pid, name or f"学生 {pid}", f"x_{pid}_assignsubmission_file", "keyframe_sample.cpp",
                        result["status"], result["score"], result["max_score"], (), result, "<html></html>")


def test_not_graded_stays_apart_and_parts_of_no_points_are_checks(grade_json):
    """A compile error is not a low score: the histogram's 0-10% bar holds only graded files;
    a part of no points reads as a check, never "0.00 / 0"; who has each diagnosis is listed;
    the scenarios failed are counted. Broken copy tried: counting every result in the
    histogram puts the compile error into 0-10%."""
    graded = grade_json(SOURCES["hermite_reversed_s"], "en")
    full = grade_json(SOURCES["correct_matrix_forms"], "en")
    broken = grade_json(SOURCES["compile_error_missing_semicolon"], "en")
    summary = summarise([stored("1", graded), stored("2", full), stored("3", broken)], {}, TEMPLATE, [], "en")
    assert summary.not_graded_count == 1 and dict(summary.histogram)["0-10%"] == 0
    assert sum(n for _, n in summary.histogram) == 2
    page = summary.html()
    assert "0.00 / 0" not in page and "pass the check (no points)" in page
    hermite = next(d for d in summary.found if d.code.startswith("hermite."))
    assert hermite.who == [("1", "学生 1")] and "Hermite" in hermite.heading
    assert any(part.startswith("Hermite") and failed == 1 and of == 2 for part, _, failed, of in summary.scenarios)


def test_the_summary_speaks_the_batch_language(grade_json):
    results = [stored("1", grade_json(SOURCES["hermite_reversed_s"], "ja")), stored("2", grade_json(SOURCES["compile_error_missing_semicolon"], "ja"))]
    summary = summarise(results, {}, TEMPLATE, [], "ja")
    text, page = summary.text(), summary.html()
    assert text.startswith("2 名\n") and "未採点：2 学生 2" in text
    assert "エルミート補間（位置）" in text and "hermite." not in text  # titles, not codes
    assert "クラスのまとめ" in page and "<html lang='ja'>" in page and "Class summary" not in page


@pytest.mark.slow
@pytest.mark.needs_browser
def test_the_class_view_of_200_sorts_and_opens_a_report(class_of_200):
    """summary.html loads in chromium; sorting by score puts the lowest graded score first and
    then, clicked again, the highest; a student's link opens their report beside it."""
    from playwright.sync_api import sync_playwright

    folder, given, _ = class_of_200
    out = folder / "out"
    assert shutil.which(CHROMIUM), "chromium is missing: run ci/setup.sh"
    scores = {pid: json.loads((out / "results" / f"{pid}.json").read_text()) for pid in given}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
        page = browser.new_page()
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto((out / "summary.html").as_uri())
        rows = page.locator("#students-table tbody tr")
        assert rows.count() == 200
        score_head = page.locator("#students-table th", has_text="Score")
        score_head.click()
        first = rows.nth(0).get_attribute("id").removeprefix("p-")
        graded = [r["score"] for r in scores.values() if r["status"] == "graded"]
        assert scores[first]["status"] != "graded"  # not graded sorts below every score
        score_head.click()
        top = rows.nth(0).get_attribute("id").removeprefix("p-")
        assert scores[top]["score"] == max(graded)
        assert score_head.get_attribute("aria-sort") == "descending"
        rows.nth(0).locator("a").click()
        page.wait_for_load_state()
        assert page.url.endswith(f"reports/{top}.html")
        assert page.locator("h1").count() >= 1 and not errors, errors
        browser.close()
