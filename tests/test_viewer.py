"""The report's 3D view in a real browser (Debian's chromium): the paper plane flies along
the student's curve and the reference's, per method, with play/pause and a time slider; the
report's Content-Security-Policy lets only the grader's own script run (by its hash), and
the view's data is numbers and the catalogue's words, nothing of the submission's.
(Broken copies tried: a hash over other text, and the view fails to start, data-state
never 'running'; the report without its policy fails the policy test.)"""

from __future__ import annotations

import base64
import hashlib
import json
import re

import pytest

from corpus_entries import CORPUS_DIR, CorpusEntry
from grader import catalogue
from grader.pipeline import grade_submission
from grader.reporters import html_report
from test_service_browser import CHROMIUM, CHROMIUM_FLAGS

pytestmark = pytest.mark.needs_browser


@pytest.fixture(scope="module")
def report_html(assignment, toolchain, sandbox):
    source = CorpusEntry("bezier_no_third", CORPUS_DIR / "bezier_no_third.cpp").source()
    source = source.replace("int main(int argc, char** argv) {", 'int main(int argc, char** argv) {\n    puts("<b>printed</b>");')
    report = grade_submission(source.encode(), assignment=assignment, toolchain=toolchain, sandbox=sandbox,
                              pictures=True, lang="ja")
    return html_report.render(report, "ja")


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
        yield browser
        browser.close()


def open_report(browser, html: str, tmp_path):
    path = tmp_path / "report.html"
    path.write_text(html, encoding="utf-8")
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    page.goto(path.as_uri())
    return page


def test_the_view_plays_pauses_and_follows_the_slider(browser, report_html, tmp_path):
    page = open_report(browser, report_html, tmp_path)
    view = page.locator("[data-kf-viewer]")
    page.wait_for_function("document.querySelector('[data-kf-viewer]').dataset.state === 'running'", timeout=20_000)
    assert view.get_attribute("data-part") == "bezier", "the method that lost points first"
    start = float(view.get_attribute("data-time"))
    page.wait_for_timeout(600)
    assert float(view.get_attribute("data-time")) != start, "it plays"
    view.locator("button").first.click()
    paused = view.get_attribute("data-time")
    page.wait_for_timeout(400)
    assert view.get_attribute("data-time") == paused, "it pauses"
    view.locator("input[type=range]").fill("2.5")
    page.wait_for_timeout(200)
    assert float(view.get_attribute("data-time")) == pytest.approx(2.5)
    options = view.locator("option").all_inner_texts()
    assert options[0] == "ベジェ曲線補間（位置）" and "エルミート補間（位置）" in options
    view.locator("select").select_option("hermite")
    page.wait_for_timeout(100)
    assert view.get_attribute("data-part") == "hermite"
    page.close()


def test_dragging_turns_the_camera_and_the_buttons_find_the_largest_difference_and_reset_it(
        browser, report_html, tmp_path):
    """three.js's OrbitControls on the canvas: a drag moves the camera (a broken copy without
    the controls keeps data-camera where it was); "largest difference" pauses where the two
    planes are furthest apart; "reset" brings the camera home; the slider has a mark a key."""
    page = open_report(browser, report_html, tmp_path)
    view = page.locator("[data-kf-viewer]")
    page.wait_for_function("document.querySelector('[data-kf-viewer]').dataset.state === 'running'", timeout=20_000)
    home = view.get_attribute("data-camera")
    view.locator("canvas").scroll_into_view_if_needed()
    box = view.locator("canvas").bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    for step in range(1, 11):
        page.mouse.move(x + 20 * step, y + 4 * step)
    page.mouse.up()
    page.wait_for_timeout(100)
    turned = view.get_attribute("data-camera")
    assert turned != home, "dragging turned the camera"
    view.locator('[data-kf="reset"]').click()
    page.wait_for_timeout(100)
    assert view.get_attribute("data-camera") == home
    view.locator('[data-kf="largest"]').click()
    page.wait_for_timeout(200)
    at = float(view.get_attribute("data-time"))
    page.wait_for_timeout(300)
    assert float(view.get_attribute("data-time")) == at, "paused at the largest difference"
    assert at > 0, "the largest difference of a Bézier without its thirds is inside a segment, not at t = 0"
    assert view.locator("datalist option").count() >= 3, "a mark on the slider for each key"
    page.close()


def test_only_the_graders_script_runs(browser, report_html, tmp_path):
    scripts = re.findall(r"<script>(.*?)</script>", report_html, re.S)
    assert len(scripts) == 1
    digest = base64.b64encode(hashlib.sha256(scripts[0].encode()).digest()).decode()
    [policy] = re.findall(r'http-equiv="Content-Security-Policy" content="([^"]*)"', report_html)
    assert f"script-src 'sha256-{digest}'" in policy and "default-src 'none'" in policy
    injected = report_html.replace("</body>", "<script>document.title = 'ran'</script></body>")
    page = open_report(browser, injected, tmp_path)
    page.wait_for_function("document.querySelector('[data-kf-viewer]').dataset.state === 'running'", timeout=20_000)
    assert page.title() != "ran"
    page.close()


def test_the_views_data_is_numbers_and_the_catalogues_words(report_html):
    [text] = re.findall(r'<script type="application/json" id="kf-motion">(.*?)</script>', report_html, re.S)
    data = json.loads(text)
    allowed = {catalogue.part_title(p, "ja") for p in catalogue.PART_TITLES}
    allowed |= {catalogue.phrase(k, "ja") for k in catalogue.PHRASES if k.startswith("viewer_")}
    allowed |= set(catalogue.PART_TITLES)

    def strings(value):
        if isinstance(value, str):
            yield value
        elif isinstance(value, dict):
            for k, v in value.items():
                yield from strings(v)
        elif isinstance(value, list):
            for v in value:
                yield from strings(v)

    assert set(strings(data)) <= allowed
    assert "printed" not in text
    assert len(data["methods"][0]["times"]) >= 32 * (len(data["keys"]) - 1)
