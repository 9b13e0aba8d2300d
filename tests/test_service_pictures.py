"""The service's verdict first, its pictures after (a real `kfgrade serve` on 127.0.0.1, its
SQLite file read as it is): a file with a slerp and a Hermite mistake is done with a page
of its verdict that says its pictures are coming and reloads itself; opened, the report
gets its charts, method strips and filmstrip from the worker that holds them, and stops
reloading; the model answer's page is whole at once (nothing to draw); a server stopped
before the pictures were drawn draws them after its restart, by grading again; pictures
that cannot come are said so, in the student's language, and the page stops reloading.
(Broken copies tried: report_page not marking the pictures wanted: the page keeps its
notice; a restarted server with the old owner kept: the pictures never come.)"""

from __future__ import annotations

import re
import sqlite3
import time

import httpx

from conftest import PROJECT
from corpus_entries import CorpusEntry, CORPUS_DIR
from cpp_source import replace_functions
from service_server import Server, is_whole, report_page, submit, wait_done, wait_whole_report

REFERENCE = (PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8")
OPTIONS = ("--rate-per-minute", "0", "--jobs", "1", "--pictures-when-opened-only")


def two_mistakes() -> bytes:
    patch = "\n".join((CORPUS_DIR / f"{name}.cpp").read_text(encoding="utf-8")
                      for name in ("slerp_long_path", "hermite_swapped_basis"))
    return replace_functions(REFERENCE, patch).encode("utf-8")


def pictures_state(server: Server, job_id: str) -> str:
    with sqlite3.connect(server.data / "jobs.sqlite") as db:
        return db.execute("SELECT pictures FROM jobs WHERE id = ?", (job_id,)).fetchone()[0]


def report(server: Server, job_id: str) -> str:
    return report_page(server.url, job_id)


def wait_for_pictures(server: Server, job_id: str, timeout_s: float = 60.0) -> str:
    try:
        return wait_whole_report(server.url, job_id, timeout_s)
    except TimeoutError as late:
        raise AssertionError(f"{late}: {pictures_state(server, job_id)}") from None


def assert_has_every_picture(page: str) -> None:
    for part in ("slerp", "hermite"):
        assert f'<figure class="chart" data-part="{part}">' in page, part
        assert f'<figure data-part="{part}" role="img"' in page, part
    assert 'class="film"' in page and len(re.findall(r'src="data:image/png;base64,', page)) >= 4
    assert "data-kf-viewer" in page, "the 3D view"


def drawn_how(server: Server, job_id: str) -> list[str]:
    """How the stopped server's log says the job's pictures were drawn."""
    log = server.process.stdout.read().decode(errors="replace")
    return re.findall(rf"event=pictures_drawn job={re.escape(job_id)} \S+ how=(\w+|\"[^\"]*\")", log)


def test_the_verdict_comes_first_and_the_pictures_when_the_report_is_opened(tmp_path):
    server = Server(tmp_path / "data", OPTIONS).start()
    try:
        job_id = submit(server.url, two_mistakes()).json()["id"]
        view = wait_done(server.url, job_id)
        assert view["result"]["status"] == "graded" and view["result"]["score"] < 100
        time.sleep(1.5)  # idle: with --pictures-when-opened-only, nothing is drawn unasked
        assert pictures_state(server, job_id) == "pending"
        with sqlite3.connect(server.data / "jobs.sqlite") as db:
            (stored,) = db.execute("SELECT report_html FROM jobs WHERE id = ?", (job_id,)).fetchone()
        assert "pictures-later" in stored and 'http-equiv="refresh"' in stored and "<figure" not in stored
        first = report(server, job_id)  # opening it wants them
        assert not is_whole(first) or pictures_state(server, job_id) == "drawn"
        page = wait_for_pictures(server, job_id)
        assert_has_every_picture(page)
        assert pictures_state(server, job_id) == "drawn"
    finally:
        server.stop()
    assert drawn_how(server, job_id) == ["wanted"], "drawn once, by the worker that held them"


def test_the_model_answers_page_is_whole_at_once(tmp_path):
    with Server(tmp_path / "data", OPTIONS) as server:
        job_id = submit(server.url, REFERENCE.encode("utf-8")).json()["id"]
        assert wait_done(server.url, job_id)["result"]["score"] == 100
        assert pictures_state(server, job_id) == "nothing"
        page = report(server, job_id)
        assert is_whole(page) and "<figure" not in page and 'class="film"' not in page


def test_pictures_a_stopped_server_held_are_drawn_after_its_restart(tmp_path):
    server = Server(tmp_path / "data", OPTIONS).start()
    try:
        job_id = submit(server.url, two_mistakes()).json()["id"]
        wait_done(server.url, job_id)
        assert pictures_state(server, job_id) == "pending"
        server.stop()
        server.start()
        assert pictures_state(server, job_id) == "pending"
        assert_has_every_picture(wait_for_pictures(server, job_id))
    finally:
        server.stop()
    assert drawn_how(server, job_id) == ['"graded again"']


def test_pictures_a_killed_server_held_are_drawn_at_once_after_its_restart(tmp_path):
    """SIGKILL leaves the owner in the file; the restarted server holds the data folder's lock,
    so no other holds them: opened, they are drawn by grading again without waiting out the
    patience for a live holder (broken copy tried: resume() leaving the owner: 20 s and more)."""
    from grader.service.jobs import ORPHAN_PATIENCE_S

    server = Server(tmp_path / "data", OPTIONS).start()
    try:
        job_id = submit(server.url, two_mistakes()).json()["id"]
        wait_done(server.url, job_id)
        server.kill()
        server.start()
        opened = time.monotonic()
        assert_has_every_picture(wait_for_pictures(server, job_id))
        assert time.monotonic() - opened < ORPHAN_PATIENCE_S / 2
    finally:
        server.stop()


def test_pictures_that_cannot_come_are_said_so_in_the_students_language_and_the_page_stops_reloading(tmp_path):
    """A report whose grading again disagrees with its stored verdict (here: the stored score
    changed while the server was stopped) gets no pictures: its page stops reloading and says,
    in Japanese for a Japanese submission, that the points above are final (broken copy tried:
    the verdict's page stored as it was: it reloads for ever)."""
    import json

    from grader import catalogue

    server = Server(tmp_path / "data", OPTIONS).start()
    try:
        job_id = submit(server.url, two_mistakes(), lang="ja").json()["id"]
        assert wait_done(server.url, job_id)["result"]["lang"] == "ja"
        server.stop()
        with sqlite3.connect(server.data / "jobs.sqlite") as db:
            result = json.loads(db.execute("SELECT result_json FROM jobs WHERE id = ?", (job_id,)).fetchone()[0])
            result["score"] -= 1
            db.execute("UPDATE jobs SET result_json = ? WHERE id = ?", (json.dumps(result), job_id))
        server.start()
        deadline = time.monotonic() + 60
        page = report(server, job_id)
        while 'http-equiv="refresh"' in page and time.monotonic() < deadline:
            time.sleep(0.3)
            page = report(server, job_id)
    finally:
        server.stop()
    assert 'http-equiv="refresh"' not in page, pictures_state(server, job_id)
    assert catalogue.phrase("pictures_unavailable", "ja") in page
    assert catalogue.phrase("pictures_later", "ja") not in page and "<figure" not in page
    assert re.search(rf"event=pictures_failed job={re.escape(job_id)} \S+ how=\"graded again\"",
                     server.process.stdout.read().decode(errors="replace"))
