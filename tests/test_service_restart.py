"""The server killed mid-queue and started again: every accepted job completes, once."""

from __future__ import annotations

import sqlite3
import subprocess
import sys
import time

import httpx

from own_processes import kill_grading_while_running, own_folder, processes_mentioning
from service_server import PROJECT, Server, submit, wait_done
from test_service_api import REFERENCE, corpus_source


def _states(data) -> dict[str, str]:
    with sqlite3.connect(data / "jobs.sqlite") as db:
        return dict(db.execute("SELECT id, state FROM jobs").fetchall())


def _completions(data) -> list[str]:
    with sqlite3.connect(data / "jobs.sqlite") as db:
        return [r[0] for r in db.execute("SELECT job_id FROM completions").fetchall()]


def test_a_killed_server_resumes_every_accepted_job_and_does_none_twice(tmp_path):
    """The leftover check counts only this server's runs (their folders are in a TMPDIR of
    this test's own): counting every bwrap on the machine, as before, failed whenever
    another grading ran beside the suite."""
    with own_folder("kfgrade-test-restart-") as runs:
        _kill_and_resume(tmp_path, runs)


def _kill_and_resume(tmp_path, runs):
    sources = [REFERENCE.read_bytes(), corpus_source("slerp_long_path"), corpus_source("bezier_no_third")] * 2
    server = Server(tmp_path, ("--jobs", "1", "--rate-per-minute", "0"), tmpdir=runs).start()
    try:
        ids = [submit(server.url, s).json()["id"] for s in sources]
        deadline = time.monotonic() + 60
        while "running" not in _states(tmp_path).values():  # kill it while a job runs, others wait
            assert time.monotonic() < deadline, "no job started"
            time.sleep(0.05)
    finally:
        server.kill()
    before = _states(tmp_path)
    assert "running" in before.values() and "queued" in before.values(), before
    deadline = time.monotonic() + 10
    while processes_mentioning(runs):
        assert time.monotonic() < deadline, f"a sandboxed run outlived the killed server: {processes_mentioning(runs)}"
        time.sleep(0.1)

    server = Server(tmp_path, ("--jobs", "2", "--rate-per-minute", "0"))
    with server:
        views = [wait_done(server.url, job_id) for job_id in ids]
        assert httpx.get(server.url + "/api/health").json()["counts"]["done"] == len(ids)
    assert [v["result"]["score"] for v in views[:3]] == [v["result"]["score"] for v in views[3:]]
    assert views[0]["result"]["score"] == 100.0 and views[1]["result"]["score"] < 100.0
    done = _completions(tmp_path)
    assert sorted(done) == sorted(ids), "each accepted job is completed exactly once"


def test_a_stopped_server_keeps_its_queue_for_the_next_start(tmp_path):
    with Server(tmp_path, ("--jobs", "1", "--rate-per-minute", "0")) as server:
        ids = [submit(server.url, REFERENCE.read_bytes()).json()["id"] for _ in range(4)]
    assert set(_states(tmp_path)) == set(ids)
    with Server(tmp_path, ("--jobs", "1", "--rate-per-minute", "0")) as server:
        assert all(wait_done(server.url, i)["result"]["score"] == 100.0 for i in ids)
    assert sorted(_completions(tmp_path)) == sorted(ids)


def test_a_second_server_on_the_same_queue_is_refused(tmp_path):
    with Server(tmp_path, ("--jobs", "1")):
        second = subprocess.run([sys.executable, "-m", "grader", "serve", "--port", "0", "--data", str(tmp_path)],
                                cwd=PROJECT, capture_output=True, text=True, timeout=120)
    assert second.returncode == 1 and "another kfgrade serve" in second.stderr


def test_a_job_that_kills_its_grading_process_three_times_ends_as_an_internal_error(tmp_path):
    """Each worker grades in a process of its own. Killed mid-job (out of memory, say), the
    job goes back to the queue, its attempt counted; after the third, the job ends with an
    internal error instead of taking the grader down again, and the worker grades on with a
    new process. (Broken copy tried: with the job not given back, it stays running for good.)"""
    server = Server(tmp_path, ("--jobs", "1", "--rate-per-minute", "0")).start()
    try:
        job_id = submit(server.url, corpus_source("bezier_timeout")).json()["id"]  # seconds long: time to kill

        def attempt_running():
            with sqlite3.connect(tmp_path / "jobs.sqlite") as db:
                state, attempts = db.execute("SELECT state, attempts FROM jobs WHERE id = ?", (job_id,)).fetchone()
            return attempts if state == "running" else None

        kill_grading_while_running(server.process.pid, attempt_running, times=3)
        result = wait_done(server.url, job_id)["result"]
        assert result["status"] == "internal_error" and "not tried again" in result["reason"], result
        assert _completions(tmp_path) == [job_id], "one result, the last attempt's"
        after = wait_done(server.url, submit(server.url, REFERENCE.read_bytes()).json()["id"])
        assert after["result"]["score"] == 100.0
    finally:
        server.stop()
