"""The student page's layout rules, in a real browser (Debian's chromium): no blank space
under a result after a re-check, the hint its own element, a program that freezes never in
the success state, and no label a character a line on a phone. Broken copies tried (each
fails its test): the frame measured by documentElement.scrollHeight and never shrunk, as
before (4,000 px blank); the diagnosis as one paragraph; the banner's class without
"stopped"; the filmstrip's row labels in a 1.5em column."""

from __future__ import annotations

import pytest

from service_server import Server
from test_feedback_layout import TEMPLATE, idle_that_never_returns
from test_service_browser import browser, fifty_points  # noqa: F401 (the module's browser fixture)
from corpus_entries import REFERENCE

pytestmark = pytest.mark.needs_browser

BLANK_UNDER_RESULT = """() => {
  const frame = document.getElementById("report");
  const inner = frame.contentDocument.querySelector("main");
  const content = inner.getBoundingClientRect().bottom;
  return frame.getBoundingClientRect().height - content;
}"""

# Elements whose text is at least three characters and which are narrower than two of them:
# a label broken a character a line.
CHARACTER_A_LINE = """(root) => {
  const out = [];
  for (const el of root.querySelectorAll("th, td, h1, h2, h3, h4, figcaption, label, button, summary, p")) {
    const text = el.innerText.trim();
    const size = parseFloat(getComputedStyle(el).fontSize);
    const box = el.getBoundingClientRect();
    if (text.length >= 3 && box.width > 0 && box.width < 2 * size) out.push(`${el.tagName}: ${text.slice(0, 20)}`);
  }
  return out;
}"""


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    with Server(tmp_path_factory.mktemp("feedback-page"), ("--rate-per-minute", "0")) as s:
        yield s


def check(page, path, source: bytes) -> None:
    """Upload ``source`` on a page already open and wait for its result and its pictures."""
    path.write_bytes(source)
    page.set_input_files("#file", str(path))
    page.click("#send")
    page.wait_for_function("document.getElementById('state').textContent === ''"
                           " && !document.getElementById('outcome').hidden", timeout=120_000)
    page.wait_for_function("(() => { const f = document.getElementById('report');"
                           " return f.hidden || (f.contentDocument && f.contentDocument.querySelector('main')"
                           " && parseFloat(f.style.height) > 0); })()", timeout=60_000)
    page.wait_for_timeout(500)


@pytest.mark.parametrize("width", [1280, 390])
def test_a_recheck_leaves_no_blank_space_under_the_result(browser, server, tmp_path, width):  # noqa: F811
    page = browser.new_page(locale="ja-JP", viewport={"width": width, "height": 900})
    page.goto(server.url + "/")
    path = tmp_path / "keyframe_sample.cpp"
    check(page, path, TEMPLATE.read_bytes())
    first = page.evaluate("document.getElementById('report').getBoundingClientRect().height")
    check(page, path, REFERENCE.read_bytes())
    blank = page.evaluate(BLANK_UNDER_RESULT)
    assert blank < 300, f"{blank} px blank under the model answer's result (the template's frame was {first} px)"
    assert "テンプレート" not in page.inner_text("#message"), "the model answer has no stubs"
    page.close()


def test_the_hint_is_its_own_element_and_the_stubs_one_line(browser, server, tmp_path):  # noqa: F811
    page = browser.new_page(locale="ja-JP", viewport={"width": 1280, "height": 900})
    page.goto(server.url + "/")
    path = tmp_path / "keyframe_sample.cpp"
    check(page, path, fifty_points())
    box = page.locator('#diagnoses [data-code="bezier.no_third"]')
    assert box.locator(".hint").inner_text().startswith("ヒント：")
    assert "ヒント" not in box.locator(".what").inner_text()
    assert box.locator("details").get_attribute("open") is None, "the details are folded"
    check(page, path, TEMPLATE.read_bytes())
    assert "4つの課題がまだテンプレートのままです" in page.inner_text("#message")
    assert "下の診断" not in page.inner_text("#message"), "no diagnosis to point to"
    assert page.locator("#diagnoses .d").count() == 0, "no diagnosis for a stub"
    frame = page.frame_locator("#report")
    frame.locator('[data-kf-viewer][data-state="running"]').wait_for(timeout=20_000)  # the whole page (pictures after)
    assert frame.locator("figure.chart, .methods figure, section.film").count() == 0, "no pictures of a stub"
    methods = frame.locator("[data-kf-viewer] option").evaluate_all("options => options.map(o => o.value)")
    assert methods and not {"hermite", "bezier", "bspline", "slerp"} & set(methods), methods
    page.close()


@pytest.mark.parametrize("locale", ["ja-JP", "en-US"])
def test_a_frozen_idle_is_never_shown_as_success(browser, server, tmp_path, locale):  # noqa: F811
    page = browser.new_page(locale=locale, viewport={"width": 1280, "height": 900})
    page.goto(server.url + "/")
    check(page, tmp_path / "keyframe_sample.cpp", idle_that_never_returns())
    classes = page.get_attribute("#banner", "class").split()
    assert "stopped" in classes and "full" not in classes, classes
    warning = page.inner_text("#warning")
    assert "Idle" in warning and ("止まります" if locale == "ja-JP" else "freezes") in warning
    colour = page.evaluate("getComputedStyle(document.getElementById('banner')).backgroundColor")
    assert colour != "rgb(232, 245, 233)", "not the success green"
    page.close()


def test_no_label_breaks_a_character_a_line_on_a_phone(browser, server, tmp_path):  # noqa: F811
    page = browser.new_page(locale="ja-JP", viewport={"width": 390, "height": 900})
    page.goto(server.url + "/")
    check(page, tmp_path / "keyframe_sample.cpp", fifty_points())
    assert page.evaluate(CHARACTER_A_LINE, page.locator("body").element_handle()) == []
    frame = page.frame_locator("#report")
    frame.locator("section.film").first.wait_for(timeout=30_000)  # the pictures come after the verdict
    assert frame.locator("section.film").count() == 1, "a filmstrip: the Bézier lost points"
    assert frame.locator("body").evaluate(CHARACTER_A_LINE) == []
    assert frame.locator(".film-row").first.evaluate("r => getComputedStyle(r).overflowX") == "auto", "it swipes"
    page.close()
