"""The student's page in a real browser: Debian's chromium, driven by Playwright."""

from __future__ import annotations

import shutil

import httpx
import pytest

from service_server import TOKEN, Server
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


def test_a_student_uploads_on_the_page_and_sees_the_score_and_the_diagnosis(browser, server, tmp_path):
    submission = tmp_path / "keyframe_sample.cpp"
    submission.write_bytes(corpus_source("slerp_long_path"))
    page = browser.new_page(locale="en-US")
    page.goto(server.url + "/")
    page.click("#lang-en")
    page.set_input_files("#file", str(submission))
    page.fill("#student", "s0001")
    page.click("#send")
    page.wait_for_selector("#outcome:not([hidden])", timeout=120_000)
    job_id = page.evaluate("location.hash.slice(1)")
    result = httpx.get(f"{server.url}/api/submissions/{job_id}").json()["result"]
    assert result["score"] < 100
    assert page.inner_text("#score") == f"Score: {result['score']:g} / 100"
    diagnosis = page.locator('#diagnoses [data-code="slerp.long_path"]')
    assert "long way" in diagnosis.inner_text()
    assert page.inner_text("#state") == "Done."
    frame = page.frame_locator("#report")
    assert frame.locator("svg").count() > 0, "the report shows pictures"
    page.close()


def test_the_page_speaks_japanese(browser, server, tmp_path):
    submission = tmp_path / "keyframe_sample.cpp"
    submission.write_bytes(corpus_source("euler_no_yaw_wrap"))
    page = browser.new_page(locale="ja-JP")
    page.goto(server.url + "/")
    assert page.inner_text("#send") == "チェックする"
    page.set_input_files("#file", str(submission))
    page.click("#send")
    page.wait_for_selector("#outcome:not([hidden])", timeout=120_000)
    assert page.inner_text("#score").startswith("点数: ")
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
