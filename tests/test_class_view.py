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
    """A compile error is a 0 of its own, not a low score: the histogram has a bar of its own
    for it, the 0-10% bar holds only graded files, and it is not "not graded"; a part of no
    points reads as a check, never "0.00 / 0"; who has each diagnosis is listed; the
    scenarios failed are counted. Broken copy tried: counting every result in the histogram
    puts the compile error into 0-10%."""
    graded = grade_json(SOURCES["hermite_reversed_s"], "en")
    full = grade_json(SOURCES["correct_matrix_forms"], "en")
    broken = grade_json(SOURCES["compile_error_missing_semicolon"], "en")
    summary = summarise([stored("1", graded), stored("2", full), stored("3", broken)], {}, TEMPLATE, [], "en")
    assert summary.not_graded_count == 0 and summary.compile_error_count == 1
    assert dict(summary.histogram)["0-10%"] == 0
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
    assert text.startswith("2 名\n") and "コンパイルエラー（0 点）：2 学生 2" in text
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


# What a class of 120 is made of: a correct file, mistakes of every kind, a compile error,
# a file that is not the assignment; the names long, as Japanese full names with a number.
KINDS = ("correct_matrix_forms", "hermite_reversed_s", "bezier_no_third", "slerp_long_path", "euler_no_yaw_wrap",
         "compile_error_missing_semicolon")
LONG_NAME = "山田 太郎左衛門 {i}"
ONE_LINE_SCRIPT = """() => Array.from(document.querySelectorAll('#students-table tbody tr')).map((row) => {
  const cell = row.cells[0], style = getComputedStyle(cell);
  return {height: row.getBoundingClientRect().height, line: parseFloat(style.lineHeight),
          padding: parseFloat(style.paddingTop) + parseFloat(style.paddingBottom),
          link: row.querySelector('a') ? row.querySelector('a').href : null};
})"""
LABELS_SCRIPT = """() => Array.from(document.querySelectorAll('svg')).map((svg) =>
  Array.from(svg.querySelectorAll('text')).map((t) => { const r = t.getBoundingClientRect();
    return [r.left, r.top, r.right, r.bottom, t.textContent]; }))"""


def class_results(grade_json, lang: str, count: int = 120) -> list[dict]:
    """``count`` results, the KINDS in turn (and every seventh not the assignment), in ``lang``."""
    kinds = {k: grade_json(SOURCES[k], lang) for k in KINDS}
    kinds["not_the_assignment"] = grade_json('#include <cstdio>\nint main() { puts("hello"); }\n', lang)
    return [kinds["not_the_assignment"] if i % 7 == 6 else kinds[KINDS[i % len(KINDS)]] for i in range(count)]


def overlapping(boxes: list) -> list:
    """The pairs of text boxes of one chart that overlap (by more than a pixel)."""
    return [(a[4], b[4]) for i, a in enumerate(boxes) for b in boxes[i + 1:]
            if min(a[2], b[2]) - max(a[0], b[0]) > 1 and min(a[3], b[3]) - max(a[1], b[1]) > 1]


def assert_a_line_a_student(page, count: int) -> list[str]:
    """Every row of the students' table one line high (the first cell's line height and its
    padding, a pixel or two of borders), no chart's labels overlapping; the rows' links."""
    rows = page.evaluate(ONE_LINE_SCRIPT)
    assert len(rows) == count
    tallest = max(r["height"] for r in rows)
    assert tallest <= rows[0]["line"] + rows[0]["padding"] + 3, (tallest, rows[0])
    charts = page.evaluate(LABELS_SCRIPT)
    assert charts and not [o for boxes in charts if (o := overlapping(boxes))]
    return [r["link"] for r in rows]


@pytest.mark.needs_browser
def test_a_class_of_120_at_1280_px_is_a_line_a_student_each_linking_to_a_report(grade_json, tmp_path):
    """The batch's summary.html at 1280 px: each of 120 rows one line high (the long names, the
    statuses and the links do not wrap; the mistakes are cut, whole on hover), each linking to
    the student's report file, which exists; the part columns' short heads carry their full
    titles; the histogram's labels do not overlap. Broken copies tried: the table's cells
    allowed to wrap (rows of two and three lines); the chart's labels set side by side."""
    from playwright.sync_api import sync_playwright

    results = [stored(str(13000 + i), r, LONG_NAME.format(i=i)) for i, r in enumerate(class_results(grade_json, "ja"))]
    (tmp_path / "reports").mkdir()
    links = {}
    for r in results:
        (tmp_path / "reports" / f"{r.participant_id}.html").write_text(f"<h1>{r.participant_id}</h1>", encoding="utf-8")
        links[r.participant_id] = f"reports/{r.participant_id}.html"
    summary = summarise(results, {}, TEMPLATE, [], "ja", links)
    (tmp_path / "summary.html").write_text(summary.html(), encoding="utf-8")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.goto((tmp_path / "summary.html").as_uri())
        hrefs = assert_a_line_a_student(page, 120)
        assert all(h and (tmp_path / h.removeprefix(tmp_path.as_uri() + "/")).is_file() for h in hrefs)
        head = page.locator("#students-table thead th", has_text="エルミート")
        points = next(p["max_score"] for p in results[0].result["parts"] if p["id"] == "hermite")
        assert head.get_attribute("title") == f"エルミート補間（位置）（{points:g} 点）"
        browser.close()


@pytest.mark.needs_browser
def test_the_services_class_view_is_the_instructors_language_and_links_every_report(grade_json, tmp_path):
    """The service's class view of 120 finished jobs, students grading in both languages and
    some anonymous: every row one line at 1280 px, linking to its job's report; the whole page
    in the instructor's language (the statuses, the hardest scenarios in one table whatever
    each student's language, anonymous as 匿名); anonymous jobs and one student's tries from
    one address in no near-identical pair, while the copy between two students is. Broken
    copies tried: the part titles of each result's own language (the scenarios split in two);
    the pairs without the authors (the anonymous and the repeated pairs come back)."""
    from playwright.sync_api import sync_playwright

    from grader.service.instructor import class_summary
    from language_check import english_phrases, visible_text
    from grader.service.jobs import JobStore, NewJob

    store = JobStore(tmp_path / "jobs.sqlite", max_queued=1000)
    copied = SOURCES["hermite_reversed_s"] + "\n// mine\nstatic int a_helper_of_my_own() { return 41 + 1; }\n"
    tried = SOURCES["bezier_no_third"] + "\n// mine\nstatic float another_helper(float x) { return x * 3.0f; }\n"
    results = {lang: class_results(grade_json, lang, 60) for lang in ("ja", "en")}
    results["ja"][0] = results["en"][0] = grade_json(copied, "ja")
    ids = {}
    for i in range(120):
        lang = ("ja", "en")[i % 2]
        student = "" if i % 10 == 9 else f"s{1000 + i}"
        source = copied.encode() if i < 2 else f"// {i}\n".encode()
        if i in (3, 5):  # one student's two tries, from one browser, the name typed two ways
            student, source = ("s0042", "Ｓ0042 ")[i == 5], tried.encode()
        if i in (19, 29):  # two anonymous jobs with the copied file
            source = copied.encode()
        ids[i] = store.submit(NewJob(source, "keyframe_sample.cpp", lang, f"10.0.0.{i if i not in (3, 5) else 3}",
                                     student))
        claimed = store.claim()
        assert store.finish(claimed.id, "w", results[lang][i // 2], f"<h1>{claimed.id}</h1>")
    view = class_summary(store, TEMPLATE, "ja")
    page_html = view["html"]
    shown = visible_text(page_html)
    assert "匿名" in shown and not english_phrases(shown)
    pairs = {frozenset(p[:2]) for p in view["near_identical"]}
    assert pairs == {frozenset((ids[0], ids[1]))}, pairs  # not the anonymous, not s0042's two tries
    (tmp_path / "summary.html").write_text(page_html, encoding="utf-8")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.goto((tmp_path / "summary.html").as_uri())
        hrefs = assert_a_line_a_student(page, view["count"])
        assert all(store.report_html(h.rsplit("/", 2)[-2]) for h in hrefs)
        statuses = set(page.locator("#students-table tbody tr > :nth-child(4)").all_inner_texts())
        assert statuses == {"採点済み", "コンパイルエラー", "採点できません"}, statuses  # not "graded" for some
        scenario_parts = page.locator("table.scenarios tr td:first-child").all_inner_texts()
        assert scenario_parts and all(not t.isascii() for t in scenario_parts)  # one language: the instructor's
        names = page.locator("table.scenarios tr td:nth-child(2)").all_inner_texts()
        assert len(names) == len(set(zip(scenario_parts, names)))  # a scenario once, not once a language
        browser.close()
