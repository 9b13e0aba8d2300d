"""The shared queue under faults, on a real PostgreSQL (a throwaway cluster) with real front
ends and grading nodes: the database stopped under a waiting submission, a node stopped
with a frozen grading, a node's main process killed, submits racing over the queue limit
through two front ends, a result finished after a lease ran out, and names with control
characters. Each checks in the database itself and in the logs (grader/service/events.py).

Broken copies tried: the submit handler calling the store on the event loop again (GET /
waits as long as the POST); WorkerPool.stop without its second join (the job stays
`running` under the dead node's lease); the queue limit without its advisory lock (7-11
queued of 5); finish() checking lease_until again (the outage's result discarded);
_die_with without its prctl (the grading child outlives its node)."""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import httpx
import psycopg
import pytest

from corpus_entries import REFERENCE
from grading_node import SHORT_LEASE_S, GradingNode
from own_processes import children_of, grading_processes
from service_server import TOKEN, Server, submit, wait_done
from test_service_api import corpus_source
from throwaway_postgres import postgres  # noqa: F401 (a fixture)

pytestmark = pytest.mark.slow


class Logged(Server):
    """A server whose output is read as it comes (its events), so that its pipe never fills."""

    def start(self, timeout_s: float = 120.0) -> "Logged":
        super().start(timeout_s)
        self.lines: list[str] = []
        threading.Thread(target=lambda: self.lines.extend(r.decode(errors="replace") for r in self.process.stdout),
                         daemon=True).start()
        return self


def front_end(tmp_path, name: str, url: str, *options: str) -> Logged:
    return Logged(tmp_path / name, ("--queue", url, "--workers", "0", "--rate-per-minute", "0", *options)).start()


def job_row(url: str, job_id: str) -> tuple:
    with psycopg.connect(url) as conn:
        return conn.execute("SELECT state, lease_owner, attempts FROM jobs WHERE id = %s", (job_id,)).fetchone()


def wait_for(predicate, timeout_s: float, what: str):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if (answer := predicate()):
            return answer
        time.sleep(0.05)
    raise AssertionError(f"{what}: not within {timeout_s} s")


def test_with_the_database_stopped_pages_load_and_a_submission_gets_503(postgres, tmp_path):
    front = front_end(tmp_path, "front", postgres.url)
    try:
        postgres.stop()
        answers = {}
        posting = threading.Thread(target=lambda: answers.update(post=_timed(lambda: httpx.post(
            front.url + "/api/submissions?lang=ja", files={"file": ("keyframe_sample.cpp", REFERENCE.read_bytes())},
            data={"lang": "ja"}, timeout=30))))
        posting.start()
        time.sleep(0.3)  # the submission is waiting for the database
        page_s, page = _timed(lambda: httpx.get(front.url + "/", timeout=10))
        posting.join(30)
        post_s, post = answers["post"]
        assert page.status_code == 200 and page_s < 2, (page.status_code, page_s)
        assert post.status_code == 503 and post_s < 10, (post.status_code, post_s)
        assert int(post.headers["Retry-After"]) > 0
        assert post.json()["error"] == "database_away" and "データベース" in post.json()["message"]
        assert httpx.get(front.url + "/api/submissions/nothing-here", timeout=10).status_code == 503
        postgres.start()  # back, with no operator: the next submission is taken
        accepted = wait_for(lambda: (r := submit(front.url, REFERENCE.read_bytes())).status_code == 202 and r,
                            30, "a submission accepted after the database came back")
        assert job_row(postgres.url, accepted.json()["id"])[0] == "queued"
        said = "".join(front.lines)
        assert "event=database_lost" in said and "event=database_back" in said, said[-2000:]
    finally:
        front.stop()


def test_a_database_that_accepts_and_never_answers_costs_a_request_4_s_not_forever(postgres, tmp_path):
    """The postmaster and its backends stopped (SIGSTOP): connections are there, answers never
    come. Every one of 20 requests at once gets 503 within seconds (broken copy tried: with
    the impatient store waiting only for a pooled connection, the requests that hold one
    hang until the database wakes)."""
    front = front_end(tmp_path, "front", postgres.url)
    pids = _postgres_processes(postgres)
    try:
        for pid in pids:
            os.kill(pid, signal.SIGSTOP)
        with ThreadPoolExecutor(20) as pool:
            answers = list(pool.map(lambda _: _timed(lambda: httpx.get(front.url + "/api/health", timeout=30)),
                                    range(20)))
        assert all(a.status_code == 503 for _, a in answers), [a.status_code for _, a in answers]
        assert max(s for s, _ in answers) < 10, sorted(s for s, _ in answers)
        assert httpx.get(front.url + "/", timeout=5).status_code == 200
    finally:
        for pid in pids:
            os.kill(pid, signal.SIGCONT)
    wait_for(lambda: httpx.get(front.url + "/api/health", timeout=10).status_code == 200, 30, "health back")
    front.stop()


def _postgres_processes(postgres) -> list[int]:
    """The cluster's postmaster (postmaster.pid's first line) and its children."""
    main = int((postgres.data / "postmaster.pid").read_text().split()[0])
    return [main, *children_of(main)]


def _timed(call):
    start = time.monotonic()
    answer = call()
    return time.monotonic() - start, answer


def test_sigterm_gives_a_frozen_grading_back_before_the_node_exits(postgres, tmp_path):
    front = front_end(tmp_path, "front", postgres.url)
    node = GradingNode(postgres.url, 1, SHORT_LEASE_S)
    try:
        job_id = submit(front.url, REFERENCE.read_bytes()).json()["id"]
        wait_for(lambda: job_row(postgres.url, job_id)[0] == "running", 60, "the job running")
        for child in grading_processes(node.process.pid):
            os.kill(child, signal.SIGSTOP)  # frozen: it will never answer
        os.kill(node.process.pid, signal.SIGTERM)
        node.process.wait(60)
        exited = time.monotonic()
        state, owner, attempts = wait_for(lambda: (row := job_row(postgres.url, job_id))[0] == "queued" and row, 10,
                                          "the job back in the queue")
        assert time.monotonic() - exited < 10 and owner is None
        assert attempts == 0, "a grading its node stopped is not a failed attempt"
        assert node.events("given_back") and job_id in node.events("given_back")[0], node.lines[-10:]
        other = GradingNode(postgres.url, 1, SHORT_LEASE_S)
        try:
            assert wait_done(front.url, job_id, 120)["result"]["score"] == 100
        finally:
            other.stop()
    finally:
        node.kill() if node.process.poll() is None else None
        front.stop()


def test_a_nodes_grading_process_dies_with_the_node(postgres, tmp_path):
    front = front_end(tmp_path, "front", postgres.url)
    node = GradingNode(postgres.url, 1, SHORT_LEASE_S)
    try:
        job_id = submit(front.url, corpus_source("bezier_timeout")).json()["id"]
        wait_for(lambda: job_row(postgres.url, job_id)[0] == "running", 60, "the job running")
        children = wait_for(lambda: grading_processes(node.process.pid), 10, "the grading process")
        # grading (its compiler or sandbox started), not still importing what it grades with
        wait_for(lambda: all(children_of(pid) for pid in children), 60, "the grading process at work")
        for child in children:
            os.kill(child, signal.SIGSTOP)  # frozen: it would never notice its pipe close
        os.kill(node.process.pid, signal.SIGKILL)  # the main process only, not its group
        node.process.wait(10)
        try:
            wait_for(lambda: not any(_alive(pid) for pid in children), 5,
                     f"the grading process gone with its node ({[_state(pid) for pid in children]})")
        finally:
            for pid in children:  # (a broken copy's: not left behind)
                with contextlib.suppress(ProcessLookupError):
                    os.kill(pid, signal.SIGKILL)
    finally:
        node.kill() if node.process.poll() is None else None
        front.stop()


def _state(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/status") as status:
            return " ".join(line.strip() for line in status if line.startswith(("State", "PPid")))
    except OSError:
        return "gone"


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def test_the_queue_limit_holds_for_simultaneous_submits_through_two_front_ends(postgres, tmp_path):
    fronts = [front_end(tmp_path, f"front-{i}", postgres.url, "--queue-limit", "5") for i in range(2)]
    try:
        source = REFERENCE.read_bytes()
        with ThreadPoolExecutor(32) as pool:
            codes = list(pool.map(lambda i: submit(fronts[i % 2].url, source).status_code, range(32)))
        with psycopg.connect(postgres.url) as conn:
            (queued,) = conn.execute("SELECT COUNT(*) FROM jobs WHERE state = 'queued'").fetchone()
        assert queued == 5 and codes.count(202) == 5 and codes.count(429) == 27, (queued, codes)
    finally:
        for front in fronts:
            front.stop()


def test_a_result_finished_after_an_outage_longer_than_the_lease_is_kept(postgres):
    from grader.service.jobs import NewJob
    from grader.service.pg_jobs import PostgresJobStore

    store = PostgresJobStore(postgres.url, 10, lease_s=1.0)
    try:
        job_id = store.submit(NewJob(b"int main() {}", "keyframe_sample.cpp", "en", "127.0.0.1"))
        assert store.claim("cut-off-node").id == job_id
        time.sleep(1.5)  # the lease ran out; no other node took the job
        assert store.renew(job_id, "cut-off-node")
        time.sleep(1.5)
        assert store.finish(job_id, "cut-off-node", {"status": "graded", "score": 3}, "<p>kept</p>")
        assert store.get(job_id).result == {"status": "graded", "score": 3}
        assert store.completions() == [(job_id, "cut-off-node", True)]
    finally:
        store.close()


@pytest.mark.parametrize("queue", ["sqlite", "postgresql"])
def test_names_lose_their_control_characters_at_the_door_on_either_queue(queue, postgres, tmp_path):
    options = ("--queue", postgres.url, "--workers", "0") if queue == "postgresql" else ("--workers", "0")
    server = Logged(tmp_path / "server", (*options, "--rate-per-minute", "0")).start()
    try:
        # by hand: a client library would percent-encode the file name's control characters
        boundary = "kfgrade-test-boundary"
        body = (f"--{boundary}\r\nContent-Disposition: form-data; name=\"student\"\r\n\r\n"
                "山田\x00太郎\x1b[31m\u202e\u200e\u200b\ufeff\u061c\r\n"
                f"--{boundary}\r\nContent-Disposition: form-data; name=\"file\"; "
                "filename=\"key\x07frame\x1b[2J_sample.cpp\"\r\nContent-Type: text/x-c++src\r\n\r\n").encode()
        body += REFERENCE.read_bytes() + f"\r\n--{boundary}--\r\n".encode()
        answer = httpx.post(server.url + "/api/submissions", timeout=30, content=body,
                            headers={"Content-Type": f"multipart/form-data; boundary={boundary}"})
        assert answer.status_code == 202, answer.text
        rows = httpx.get(server.url + "/api/instructor/submissions", timeout=10,
                         headers={"Authorization": f"Bearer {TOKEN}"}).json()["submissions"]
        assert [(r["student"], r["file"]) for r in rows] == [("山田太郎[31m", "keyframe[2J_sample.cpp")], rows
    finally:
        server.stop()


def test_the_queue_limit_holds_for_submits_released_at_one_instant(postgres):
    """The same race at the store, 32 threads released by a barrier over two stores (two front
    ends' pools), five rounds: never more than the limit queued."""
    from grader.service.jobs import NewJob, QueueFull
    from grader.service.pg_jobs import PostgresJobStore

    stores = [PostgresJobStore(postgres.url, 5), PostgresJobStore(postgres.url, 5)]
    try:
        for _ in range(5):
            with psycopg.connect(postgres.url, autocommit=True) as conn:
                conn.execute("DELETE FROM jobs")
            barrier = threading.Barrier(32)

            def one(i: int) -> bool:
                barrier.wait()
                try:
                    stores[i % 2].submit(NewJob(b"x", "keyframe_sample.cpp", "en", f"10.0.0.{i}"))
                    return True
                except QueueFull:
                    return False

            with ThreadPoolExecutor(32) as pool:
                taken = sum(pool.map(one, range(32)))
            with psycopg.connect(postgres.url) as conn:
                (queued,) = conn.execute("SELECT COUNT(*) FROM jobs WHERE state = 'queued'").fetchone()
            assert taken == queued == 5, (taken, queued)
    finally:
        for store in stores:
            store.close()
