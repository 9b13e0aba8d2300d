"""The service's HTTP API against a real `kfgrade serve` on 127.0.0.1."""

from __future__ import annotations

import json
import re

import httpx
import pytest

from conftest import PROJECT, kfgrade
from corpus_entries import CORPUS_DIR, CorpusEntry
from service_server import TOKEN, Server, submit, wait_done, wait_whole_report

REFERENCE = PROJECT / "reference" / "keyframe_sample.cpp"


def corpus_source(name: str) -> bytes:
    """A whole keyframe_sample.cpp of the corpus."""
    return CorpusEntry(name, CORPUS_DIR / f"{name}.cpp").source().encode("utf-8")


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    with Server(tmp_path_factory.mktemp("service"), ("--rate-per-minute", "0")) as s:
        yield s


@pytest.mark.parametrize("name, lang, status", [("slerp_long_path", "en", "graded"), ("euler_no_yaw_wrap", "ja", "graded"),
                                                ("compile_error_missing_semicolon", "en", "compile_error")])
def test_a_posted_file_comes_back_with_the_result_of_kfgrade_grade(server, tmp_path, name, lang, status):
    path = tmp_path / "keyframe_sample.cpp"
    path.write_bytes(corpus_source(name))
    accepted = submit(server.url, path.read_bytes(), path.name, lang=lang)
    assert accepted.status_code == 202
    job_id = accepted.json()["id"]
    assert accepted.headers["location"] == f"/api/submissions/{job_id}"
    view = wait_done(server.url, job_id)
    assert view["id"] == job_id and view["state"] == "done"
    cli = kfgrade("grade", "--format", "json", "--lang", lang, path)
    assert view["result"] == cli.json()
    assert view["result"]["status"] == status and view["result"]["lang"] == lang


def test_a_waiting_job_says_queued_or_running_and_no_result(server):
    job_id = submit(server.url, REFERENCE.read_bytes()).json()["id"]
    view = httpx.get(f"{server.url}/api/submissions/{job_id}").json()
    assert view["state"] in ("queued", "running", "done")
    if view["state"] != "done":
        assert view["result"] is None
    assert wait_done(server.url, job_id)["result"]["score"] == 100.0


def test_the_report_page_holds_the_score_and_may_run_only_the_graders_script(server):
    """The report's header policy allows one script, by its hash: the 3D view's, the only
    executable script in the page (its data is a JSON block, which no browser runs)."""
    job_id = submit(server.url, corpus_source("slerp_long_path")).json()["id"]
    wait_done(server.url, job_id)
    wait_whole_report(server.url, job_id, embedded=False)  # its pictures (and the 3D view) come after the verdict
    page = httpx.get(f"{server.url}/api/submissions/{job_id}/report")
    assert page.status_code == 200 and "text/html" in page.headers["content-type"]
    policy = page.headers["content-security-policy"]
    assert "default-src 'none'" in policy and re.search(r"script-src 'sha256-[A-Za-z0-9+/=]+'$", policy)
    assert "slerp.long_path" in page.text
    executable = [tag for tag in re.findall(r"<script[^>]*>", page.text) if tag != '<script type="application/json" id="kf-motion">']
    assert executable == ["<script>"]


def test_an_unknown_id_is_404_in_the_students_language(server):
    answer = httpx.get(f"{server.url}/api/submissions/nope", headers={"Accept-Language": "ja"})
    assert answer.status_code == 404
    assert answer.json()["message"] == "この ID の提出はありません。"
    assert httpx.get(f"{server.url}/api/submissions/nope/report").status_code == 404


def test_a_post_without_a_file_is_400_with_a_sentence(server):
    answer = httpx.post(server.url + "/api/submissions", data={"lang": "en"})
    assert answer.status_code == 400
    assert "keyframe_sample.cpp" in answer.json()["message"]


def test_an_upload_over_the_limit_is_413_whether_announced_or_streamed(server):
    big = b"// x\n" * (3 * 1024 * 1024 // 5)
    announced = submit(server.url, big)
    assert announced.status_code == 413 and "2048 KiB" in announced.json()["message"]

    def chunks():  # no Content-Length: the limit must hold as the bytes arrive
        boundary = b"--b\r\nContent-Disposition: form-data; name=\"file\"; filename=\"k.cpp\"\r\n\r\n"
        yield boundary
        for _ in range(64):
            yield b"x" * 65536
        yield b"\r\n--b--\r\n"

    streamed = httpx.post(server.url + "/api/submissions", content=chunks(),
                          headers={"Content-Type": "multipart/form-data; boundary=b"})
    assert streamed.status_code == 413
    assert httpx.get(server.url + "/api/health").json()["ok"]


def test_a_file_kfgrade_refuses_is_graded_as_rejected_like_the_cli(server, tmp_path):
    binary = tmp_path / "keyframe_sample.cpp"
    binary.write_bytes(b"\x7fELF\x00\x00\x01\x02" * 100)
    view = wait_done(server.url, submit(server.url, binary.read_bytes()).json()["id"])
    assert view["result"]["status"] == "rejected"
    assert view["result"] == kfgrade("grade", "--format", "json", binary).json()


def test_the_instructor_api_needs_the_token(server):
    assert httpx.get(server.url + "/api/instructor/submissions").status_code == 401
    wrong = httpx.get(server.url + "/api/instructor/summary", headers={"Authorization": "Bearer guess"})
    assert wrong.status_code == 401
    job_id = submit(server.url, REFERENCE.read_bytes(), student="s1234567").json()["id"]
    wait_done(server.url, job_id)
    auth = {"Authorization": f"Bearer {TOKEN}"}
    recent = httpx.get(server.url + "/api/instructor/submissions", headers=auth).json()
    row = next(r for r in recent["submissions"] if r["id"] == job_id)
    assert row["student"] == "s1234567" and row["score"] == 100.0 and row["state"] == "done"
    summary = httpx.get(server.url + "/api/instructor/summary", headers=auth).json()
    assert summary["count"] >= 1 and "id='students-table'" in summary["html"]
    assert any(p["part"] == "slerp" for p in summary["part_averages"])


def test_the_pages_are_served(server):
    student = httpx.get(server.url + "/")
    assert student.status_code == 200 and 'type="file"' in student.text and "keyframe_sample.cpp" in student.text
    assert 'id="token"' in httpx.get(server.url + "/instructor").text


def test_a_client_over_its_rate_gets_429_with_retry_after(tmp_path):
    with Server(tmp_path, ("--rate-per-minute", "2", "--rate-burst", "2", "--jobs", "1")) as s:
        # (a refusal made before the upload is read knows the language from the query or the
        # headers, as the student page sends it, not from the form's lang field)
        answers = [httpx.post(s.url + "/api/submissions?lang=ja", files={"file": ("keyframe_sample.cpp",
                                                                                   REFERENCE.read_bytes())})
                   for _ in range(3)]
        assert [a.status_code for a in answers] == [202, 202, 429]
        assert int(answers[2].headers["retry-after"]) >= 1
        assert "秒後" in answers[2].json()["message"]
        forged = httpx.post(s.url + "/api/submissions", files={"file": ("k.cpp", b"int x;")},
                            headers={"X-Forwarded-For": "10.0.0.7"})
        assert forged.status_code == 429, "a forwarded header names no client unless its proxy is trusted"
        for a in answers[:2]:
            wait_done(s.url, a.json()["id"])
        recent = httpx.get(s.url + "/api/instructor/submissions", headers={"Authorization": f"Bearer {TOKEN}"})
        assert {r["client"] for r in recent.json()["submissions"]} == {"127.0.0.1"}


def test_a_named_proxy_s_forwarded_header_names_the_client(tmp_path):
    """Broken copy tried: uvicorn's default (FORWARDED_ALLOW_IPS 127.0.0.1, as before this
    change) makes the forged header of the test above win a bucket of its own."""
    with Server(tmp_path, ("--rate-per-minute", "2", "--rate-burst", "1", "--jobs", "1",
                           "--forwarded-allow-ips", "127.0.0.1")) as s:
        first = submit(s.url, REFERENCE.read_bytes())
        assert first.status_code == 202
        other = httpx.post(s.url + "/api/submissions", files={"file": ("k.cpp", b"int x;")},
                           headers={"X-Forwarded-For": "10.0.0.7"})  # another client behind the trusted proxy
        assert other.status_code == 202
        for a in (first, other):
            wait_done(s.url, a.json()["id"])
        recent = httpx.get(s.url + "/api/instructor/submissions", headers={"Authorization": f"Bearer {TOKEN}"})
        assert {r["client"] for r in recent.json()["submissions"]} == {"127.0.0.1", "10.0.0.7"}


def test_a_typed_name_is_unverified_and_never_replaces_another_client_s_line(tmp_path):
    """Anyone can type anyone's student number: the summary keeps each client's line and marks
    them (broken copy tried: the summary keyed by the typed name alone, as before, shows
    only the later submission's score for s1234567)."""
    with Server(tmp_path, ("--rate-per-minute", "0", "--jobs", "1", "--forwarded-allow-ips", "127.0.0.1")) as s:
        honest = submit(s.url, REFERENCE.read_bytes(), student="s1234567")
        wait_done(s.url, honest.json()["id"])
        template = (PROJECT / "student_template" / "keyframe_sample.cpp").read_bytes()
        forged = httpx.post(s.url + "/api/submissions", files={"file": ("keyframe_sample.cpp", template)},
                            data={"student": "s1234567"}, headers={"X-Forwarded-For": "10.9.9.9"})
        wait_done(s.url, forged.json()["id"])
        auth = {"Authorization": f"Bearer {TOKEN}"}
        rows = httpx.get(s.url + "/api/instructor/submissions", headers=auth).json()["submissions"]
        assert all(not r["verified"] and r["shown_as"] == "s1234567 (typed name, unverified)" for r in rows)
        summary = httpx.get(s.url + "/api/instructor/summary", headers=auth).json()
        assert summary["count"] == 2, "both lines are kept: the later one from elsewhere replaced nothing"
        assert "The names are typed on the student page and not checked." in summary["text"]
        assert "s1234567: submitted from 2 different addresses" in summary["text"]
        assert "s1234567 (from 10.9.9.9)" in summary["text"] or "s1234567 (from 10.9.9.9)" in summary["html"]


def test_a_full_queue_answers_429_and_loses_no_accepted_job(tmp_path):
    with Server(tmp_path, ("--rate-per-minute", "0", "--queue-limit", "2", "--jobs", "1")) as s:
        answers = [submit(s.url, REFERENCE.read_bytes()) for _ in range(8)]
        codes = [a.status_code for a in answers]
        assert set(codes) == {202, 429}, codes
        full = next(a for a in answers if a.status_code == 429)
        assert int(full.headers["retry-after"]) >= 1 and full.json()["error"] == "queue_full"
        for a in answers:
            if a.status_code == 202:
                assert wait_done(s.url, a.json()["id"])["result"]["score"] == 100.0
        counts = httpx.get(s.url + "/api/health").json()["counts"]
        assert counts == {"queued": 0, "running": 0, "done": codes.count(202)}


def test_the_api_is_described_by_openapi(server):
    spec = json.loads(httpx.get(server.url + "/api/openapi.json").text)
    assert "/api/submissions" in spec["paths"] and "/api/submissions/{job_id}" in spec["paths"]


def test_every_error_has_the_services_shape_in_the_clients_language(server):
    """A form field of the wrong kind (FastAPI's 422), a body that is not multipart, an unknown
    route: {"error", "message"}, the message from the catalogue (broken copy tried: without
    the handlers, {"detail": ...} in English)."""
    ja = {"Accept-Language": "ja"}
    wrong_field = httpx.post(server.url + "/api/submissions", data={"file": "not a file"}, headers=ja, timeout=30)
    no_boundary = httpx.post(server.url + "/api/submissions", content=b"x", timeout=30,
                             headers={**ja, "Content-Type": "multipart/form-data"})
    unknown = httpx.get(server.url + "/api/nothing-here", headers=ja, timeout=30)
    bad_limit = httpx.get(server.url + "/api/instructor/submissions?limit=abc", headers=ja, timeout=30)
    for answer, status, error in ((wrong_field, 400, "bad_request"), (no_boundary, 400, "bad_request"),
                                  (unknown, 404, "http_error"), (bad_limit, 400, "bad_parameter")):
        assert answer.status_code == status, (answer.status_code, answer.text)
        body = answer.json()
        assert set(body) == {"error", "message"} and body["error"] == error, body
        assert "リクエスト" in body["message"], body
    assert "limit" in bad_limit.json()["message"]
    for path in ("/api/submissions/%00", "/api/submissions/%00/report", "/api/submissions/" + "x" * 300):
        answer = httpx.get(server.url + path, headers=ja, timeout=30)  # no job can have such an id
        assert answer.status_code == 404 and answer.json()["error"] == "not_found", (path, answer.text)
    assert httpx.head(server.url + "/", timeout=30).status_code == 200


def test_the_queue_a_server_makes_is_its_owners_only(tmp_path):
    """The data folder holds every submitted program, typed name and client address: one the
    server makes is readable by its owner only (broken copy tried: a plain mkdir, 0755)."""
    import stat

    data = tmp_path / "made by the server"
    with Server(data, ("--rate-per-minute", "0", "--jobs", "1")) as s:
        assert httpx.get(s.url + "/api/health").status_code == 200
        assert stat.S_IMODE(data.stat().st_mode) == 0o700
