"""The job store (a real SQLite file) and the rate limiter, without a server."""

from __future__ import annotations

import sqlite3
import threading
from pathlib import Path

import pytest

from grader.service.guards import RateLimiter, retry_after
from grader.service.jobs import JobState, JobStore, NewJob, QueueFull


def job(n: int = 0) -> NewJob:
    return NewJob(f"// {n}".encode(), "keyframe_sample.cpp", "en", "127.0.0.1")


def test_jobs_are_claimed_oldest_first_each_by_one_worker(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite", max_queued=100)
    ids = [store.submit(job(n)) for n in range(40)]
    claimed, lock = [], threading.Lock()

    def worker():
        while (c := store.claim()) is not None:
            with lock:
                claimed.append(c.id)
            assert store.finish(c.id, threading.current_thread().name, {"status": "graded"}, "<p>")

    threads = [threading.Thread(target=worker) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert sorted(claimed) == sorted(ids) and len(claimed) == len(set(claimed))
    assert store.counts() == {"queued": 0, "running": 0, "done": 40}
    with sqlite3.connect(tmp_path / "jobs.sqlite") as db:
        assert db.execute("SELECT COUNT(*), COUNT(DISTINCT job_id) FROM completions").fetchone() == (40, 40)


def test_a_job_is_finished_once_and_only_while_running(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite", max_queued=10)
    job_id = store.submit(job())
    assert not store.finish(job_id, "w", {}, "")  # still queued
    assert store.get(job_id).position == 0
    store.claim()
    assert store.finish(job_id, "w", {"score": 1}, "")
    assert not store.finish(job_id, "w", {"score": 2}, "")
    assert store.get(job_id).result == {"score": 1} and store.get(job_id).state is JobState.DONE


def test_the_queue_is_bounded_and_a_reopened_store_resumes_running_jobs(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite", max_queued=2)
    first, second = store.submit(job(1)), store.submit(job(2))
    with pytest.raises(QueueFull):
        store.submit(job(3))
    assert store.claim().id == first
    store.submit(job(4))  # a place came free
    store.close()
    again = JobStore(tmp_path / "jobs.sqlite", max_queued=2)
    assert again.resume() == 1
    assert again.get(first).state is JobState.QUEUED and again.get(second).position == 1
    assert again.claim().attempts == 2  # the job the dead server ran counts its second try


def test_the_rate_limiter_lets_a_burst_through_then_one_a_period():
    now = [0.0]
    limiter = RateLimiter(per_minute=6, burst=2, clock=lambda: now[0])
    assert limiter.take("a") == 0 and limiter.take("a") == 0
    wait = limiter.take("a")
    assert wait == pytest.approx(10.0) and retry_after(wait) == "10"
    assert limiter.take("b") == 0, "clients have buckets of their own"
    now[0] = 10.0
    assert limiter.take("a") == 0 and limiter.take("a") > 0
    limiter.refund("a")
    assert limiter.take("a") == 0
    assert RateLimiter(per_minute=0, burst=1).take("a") == 0


def test_a_job_that_keeps_taking_the_server_down_ends_with_an_internal_error(assignment, toolchain, sandbox):
    from grader.service.jobs import Claimed
    from grader.service.grading_child import MAX_ATTEMPTS, Grading

    report = Grading(assignment, toolchain, sandbox).grade(
        Claimed("x", b"int main() {}", "keyframe_sample.cpp", "en", MAX_ATTEMPTS + 1))
    assert report.status.value == "internal_error" and "not tried again" in report.reason
    report = Grading(assignment, toolchain, sandbox).grade(
        Claimed("x", b"int main() {}", "keyframe_sample.cpp", "ja", MAX_ATTEMPTS + 1))
    assert "3 回止まった" in report.reason, "in the student's language"


def test_a_job_graded_twice_shows_in_the_completions_log(tmp_path):
    """Every grading attempt that ends is logged, taken or discarded, so the load script's
    "exactly once" sees a second grading (broken copy tried: logging only the running->done
    transition, as before, leaves one row and the check passes)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("load", Path(__file__).parent.parent / "bench" / "load.py")
    load = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(load)
    store = JobStore(tmp_path / "jobs.sqlite", max_queued=10)
    job_id = store.submit(job())
    store.claim()
    store.resume()  # as after a restart: the job runs again while the first attempt still works
    store.claim()
    assert store.finish(job_id, "second", {"score": 1}, "")
    assert not store.finish(job_id, "first", {"score": 2}, "")  # late: discarded, but logged
    store.close()
    with sqlite3.connect(tmp_path / "jobs.sqlite") as db:
        assert db.execute("SELECT worker, accepted FROM completions ORDER BY at").fetchall() == [("second", 1),
                                                                                                  ("first", 0)]
    assert load.check(tmp_path, [job_id]) == [f"done 2 times: {job_id}"]


def test_an_older_queue_file_gains_the_new_columns(tmp_path):
    path = tmp_path / "jobs.sqlite"
    with sqlite3.connect(path) as db:
        db.executescript("CREATE TABLE jobs (seq INTEGER PRIMARY KEY AUTOINCREMENT, id TEXT NOT NULL UNIQUE, "
                         "state TEXT NOT NULL, client TEXT NOT NULL, student TEXT NOT NULL, file_name TEXT NOT NULL, "
                         "lang TEXT NOT NULL, source BLOB NOT NULL, attempts INTEGER NOT NULL DEFAULT 0, "
                         "submitted_at REAL NOT NULL, started_at REAL, finished_at REAL, result_json TEXT, "
                         "report_html TEXT);"
                         "CREATE TABLE completions (job_id TEXT NOT NULL, worker TEXT NOT NULL, at REAL NOT NULL);")
    store = JobStore(path, max_queued=10)
    job_id = store.submit(job())
    assert store.get(job_id).verified is False
    store.close()


def test_a_grading_process_grades_as_this_one_does_and_is_stopped_past_its_deadline(assignment, toolchain, sandbox):
    """The worker's child process (spawned: nothing inherited but what it is sent) gives the
    result this process gives; one that has not answered by its deadline is killed and says so
    (broken copy tried: without the kill, the overrunning child is still alive after)."""
    from corpus_entries import REFERENCE
    from test_service_api import corpus_source

    from grader.service.grading_child import ChildDied, Grading, GradingChild
    from grader.service.jobs import Claimed

    grading = Grading(assignment, toolchain, sandbox)
    child = GradingChild(grading)
    try:
        reference = Claimed("r", REFERENCE.read_bytes(), "keyframe_sample.cpp", "ja", 1)
        graded, dropped = child.result(reference)
        here = grading.result(reference)
        assert graded.result["score"] == here.result["score"] == 100.0 and dropped == []
        assert [p["scenarios"] for p in graded.result["parts"]] == [p["scenarios"] for p in here.result["parts"]]
        assert "<html" in graded.page and "エルミート" in graded.page  # the report, in the job's language
        assert not graded.pictures_later, "nothing went wrong: the page is whole at once"
        assert child.draw("r") is None, "nothing held"
        assert 20 << 20 < child.resident_bytes() < child.max_rss_bytes and not child.worn
        child.max_rss_bytes = 20 << 20
        assert child.worn, "a child grown past its memory is replaced"
        slow = Claimed("s", corpus_source("bezier_timeout"), "keyframe_sample.cpp", "en", 1)
        with pytest.raises(ChildDied, match="no result in 0 s"):
            child.result(slow, deadline_s=0.4)
        assert not child.process.is_alive() and child.worn
    finally:
        child.close()
    child.close()  # again: nothing


def test_a_grading_process_holds_the_pictures_of_its_last_jobs_and_draws_them_when_asked(assignment, toolchain,
                                                                                         sandbox):
    """A mistake's verdict comes with a page that says its pictures are coming; asked, the
    grading process draws them (charts, method strip, filmstrip) and holds them no more; past
    its limit, it drops the oldest, says which, and removes its program (broken copy tried:
    the oldest kept: the first draw still answers)."""
    from test_service_api import corpus_source

    from grader.service.grading_child import Grading, GradingChild
    from grader.service.jobs import Claimed

    child = GradingChild(Grading(assignment, toolchain, sandbox, held_pictures=1))
    try:
        first = Claimed("a", corpus_source("slerp_long_path"), "keyframe_sample.cpp", "en", 1)
        graded, dropped = child.result(first)
        assert graded.pictures_later and dropped == [] and "pictures-later" in graded.page
        assert "<figure" not in graded.page and 'http-equiv="refresh"' in graded.page
        assert len(list(Path(child.films_folder).iterdir())) == 1, "its program kept for the filmstrip"
        graded, dropped = child.result(Claimed("b", corpus_source("bezier_no_third"), "keyframe_sample.cpp", "en", 1))
        assert graded.pictures_later and dropped == ["a"]
        assert child.draw("a") is None, "dropped"
        assert len(list(Path(child.films_folder).iterdir())) == 1, "the dropped one's program removed"
        page = child.draw("b")
        assert '<figure data-part="bezier" role="img"' in page and 'class="film"' in page
        assert "pictures-later" not in page and 'http-equiv="refresh"' not in page
        assert child.draw("b") is None, "drawn once"
        assert list(Path(child.films_folder).iterdir()) == []
        folder = child.films_folder
    finally:
        child.close()
    assert not Path(folder).exists(), "the process's programs go with it"
