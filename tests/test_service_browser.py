"""The student's page in a real browser: Debian's chromium, driven by Playwright."""

from __future__ import annotations

import shutil

import httpx
import pytest

from service_server import TOKEN, Server
from corpus_entries import CORPUS_DIR, REFERENCE
from cpp_source import replace_functions
from test_service_api import corpus_source

pytestmark = pytest.mark.needs_browser
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                  "--disable-background-networking", "--no-first-run"]


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    assert shutil.which(CHROMIUM), "chromium is missing: run ci/setup.sh"
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
        yield browser
        browser.close()


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    with Server(tmp_path_factory.mktemp("browser"), ("--rate-per-minute", "0")) as s:
        yield s


def upload(browser, server, tmp_path, source: bytes, locale: str, width: int = 1280):
    """The page after a student uploads ``source`` and its grading is shown."""
    submission = tmp_path / "keyframe_sample.cpp"
    submission.write_bytes(source)
    page = browser.new_page(locale=locale, viewport={"width": width, "height": 900})
    page.goto(server.url + "/")
    page.set_input_files("#file", str(submission))
    page.fill("#student", "s0001")
    page.click("#send")
    page.wait_for_selector("#outcome:not([hidden])", timeout=120_000)
    return page


def fifty_points() -> bytes:
    """The Bézier without its thirds and the B-spline without its sixth: 50 / 100."""
    patch = "\n".join((CORPUS_DIR / f"{name}.cpp").read_text(encoding="utf-8")
                      for name in ("bezier_no_third", "bspline_missing_sixth"))
    return replace_functions(REFERENCE.read_text(encoding="utf-8"), patch).encode("utf-8")


def test_a_student_uploads_on_the_page_and_sees_the_score_and_the_diagnosis(browser, server, tmp_path):
    page = upload(browser, server, tmp_path, corpus_source("slerp_long_path"), "en-US")
    job_id = page.evaluate("location.hash.slice(1)")
    result = httpx.get(f"{server.url}/api/submissions/{job_id}").json()["result"]
    assert result["score"] < 100
    assert page.inner_text("#score") == f"graded: {result['score']:g} / 100"
    diagnosis = page.locator('#diagnoses [data-code="slerp.long_path"]')
    assert "long way" in diagnosis.inner_text() and "Turns the long way round" in diagnosis.locator("h3").inner_text()
    assert page.inner_text("#state") == "", "the state is said once, in the banner"
    classes = page.eval_on_selector_all("#parts tbody tr", "rows => rows.map(r => r.className)")
    assert classes[:4] == ["full", "full", "full", "partial"], "slerp lost some of its points: " + str(classes)
    frame = page.frame_locator("#report")
    # the pictures come after the verdict: the frame's page says so and reloads itself until they are there
    frame.locator("figure svg").first.wait_for(timeout=30_000)
    assert frame.locator(".pictures-later").count() == 0, "the notice is gone with the pictures there"
    assert frame.locator(".summary").is_hidden(), "the page shows the table and the diagnoses once"
    frame.locator('[data-kf-viewer][data-state="running"]').wait_for(timeout=20_000)  # the 3D view, in the page too
    page.close()


@pytest.mark.parametrize("locale", ["en-US", "ja-JP"])
def test_each_state_looks_like_what_it_is(browser, server, tmp_path, locale):
    """A compile error, a rejected file and a 50 / 100 file, each with its own banner and
    sentence, and rows coloured by their points (broken copies tried: rows coloured by
    whether there is a diagnosis make slerp's 12.5 / 25 'none' and fail the test above; the
    banner without its status class fails here)."""
    ja = locale == "ja-JP"
    compile_error = replace_functions(REFERENCE.read_text(encoding="utf-8"),
                                      (CORPUS_DIR / "compile_error_missing_semicolon.cpp").read_text(encoding="utf-8"))
    page = upload(browser, server, tmp_path, compile_error.encode("utf-8"), locale)
    assert "compile_error" in page.get_attribute("#banner", "class")
    assert page.inner_text("#score") == ("コンパイルエラー：まだ得点はありません" if ja else "compile error: no score yet")
    line = next(i for i, text in enumerate(compile_error.splitlines(), 1) if "return keys[seg].pos + s * T;" in text)
    assert (f"{line} 行目" if ja else f"Line {line}") in page.inner_text("#message")
    assert "return keys[seg].pos" in page.inner_text("#first-error")
    assert page.locator("#parts").is_hidden() and page.locator("#report").is_hidden()
    assert page.locator("#compiler").is_hidden(), "the compiler's whole output is folded"
    page.close()

    page = upload(browser, server, tmp_path, b'#include <cstdio>\nint main() { puts("hello"); }\n', locale)
    assert "rejected" in page.get_attribute("#banner", "class")
    message = page.inner_text("#message")
    assert "InterpolatePositionHermite" in message and ("定義されていません" if ja else "does not define") in message
    assert not any(word in page.inner_text("body") for word in ("undefined reference", "harness_main", "_GLOBAL__sub_I"))
    page.close()

    page = upload(browser, server, tmp_path, fifty_points(), locale)
    assert page.inner_text("#score") == ("採点済み：50 / 100 点" if ja else "graded: 50 / 100")
    classes = page.eval_on_selector_all("#parts tbody tr", "rows => rows.map(r => r.className)")
    assert classes[:4] == ["full", "none", "none", "full"], classes
    titles = page.inner_text("#diagnoses")
    assert ("制御点に 1/3 がない" if ja else "Control points lack the 1/3") in titles
    box = page.locator('#diagnoses [data-code="bezier.no_third"]')
    box.locator("summary").click()
    assert "InterpolatePositionBezier(keys," in box.locator("pre").inner_text()
    page.close()


def test_nothing_is_cut_off_on_a_phone(browser, server, tmp_path):
    page = upload(browser, server, tmp_path, fifty_points(), "ja-JP", width=390)
    assert page.evaluate("document.documentElement.scrollWidth") <= 390
    frame = page.frame_locator("#report")
    assert frame.locator("body").evaluate("b => b.scrollWidth") <= 390
    page.close()


def test_the_page_speaks_japanese(browser, server, tmp_path):
    page = upload(browser, server, tmp_path, corpus_source("euler_no_yaw_wrap"), "ja-JP")
    assert page.inner_text("#send") == "チェックする"
    assert page.inner_text("#score").startswith("採点済み：")
    assert "ヨー角" in page.inner_text("#diagnoses")
    page.close()


def test_the_instructor_page_lists_the_submissions_after_the_token(browser, server):
    page = browser.new_page()
    page.goto(server.url + "/instructor")
    page.fill("#token", "wrong")
    page.click("#login button")
    page.wait_for_function("document.getElementById('error').textContent.length > 0")
    assert page.locator("#view").is_hidden()
    page.fill("#token", TOKEN)
    page.click("#login button")
    page.wait_for_selector("#view:not([hidden])")
    page.wait_for_selector("#recent tbody tr")
    assert "s0001" in page.inner_text("#recent")
    page.close()


def test_the_instructor_page_keeps_its_view_filters_and_exports(browser, server, tmp_path):
    """Each student's latest submission by default and all on request; a search; both kept
    across the page's refresh and a reload; the CSV of what is shown, with a typed name that
    looks like a formula made harmless. Broken copy tried: without the latest-per-student
    filter, the default view lists both of the student's submissions."""
    from service_server import submit, wait_done

    first = submit(server.url, REFERENCE.read_bytes(), student="=s7777777").json()["id"]
    wait_done(server.url, first)
    second = submit(server.url, corpus_source("slerp_long_path"), student="=s7777777").json()["id"]
    wait_done(server.url, second)
    page = browser.new_page(accept_downloads=True)
    page.goto(server.url + "/instructor")
    page.fill("#token", TOKEN)
    page.click("#login button")
    page.wait_for_selector("#recent tbody tr")
    page.fill("#search", "s7777777")
    rows = page.locator("#recent tbody tr")
    assert rows.count() == 1 and second in rows.nth(0).inner_text()  # the latest only
    assert "unverified" in rows.nth(0).inner_text() and "Turns the long way round" in rows.nth(0).inner_text()
    page.check("#all")
    assert rows.count() == 2
    page.reload()
    page.wait_for_selector("#recent tbody tr")
    assert page.input_value("#search") == "s7777777" and page.is_checked("#all") and rows.count() == 2
    with page.expect_download() as download:
        page.click("#export")
    text = download.value.path().read_bytes().decode("utf-8-sig")
    lines = text.strip().splitlines()
    assert lines[0].startswith("submitted_at,student,verified") and len(lines) == 3
    assert all(",'=s7777777," in line for line in lines[1:])  # a spreadsheet shows it, never runs it
    page.close()
