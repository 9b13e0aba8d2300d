"""The service past one machine: front ends and grading nodes on one PostgreSQL queue (a
throwaway cluster). Any front end answers for any job, every job is graded and its result
written exactly once, a grading node killed mid-job loses it to another after its lease, a
front end killed and restarted loses nothing, and a database restart is survived."""

from __future__ import annotations

import time
from concurrent.futures import ThreadPoolExecutor

import psycopg
import pytest

from conftest import kfgrade
from corpus_entries import REFERENCE
from grading_node import SHORT_LEASE_S, GradingNode
from own_processes import kill_grading_while_running
from service_server import Server, submit, wait_done
from test_service_api import corpus_source
from throwaway_postgres import postgres  # noqa: F401 (a fixture)

pytestmark = pytest.mark.slow


class Node(GradingNode):
    """A grading node with the tests' short lease."""

    def __init__(self, url: str, jobs: int = 1, lease_s: str = SHORT_LEASE_S):
        super().__init__(url, jobs, lease_s)


def front_end(tmp_path, name: str, url: str) -> Server:
    return Server(tmp_path / name, ("--queue", url, "--workers", "0", "--rate-per-minute", "0")).start()


def completions(url: str) -> list[tuple[str, str, bool]]:
    with psycopg.connect(url) as conn:
        return conn.execute("SELECT job_id, worker, accepted FROM completions").fetchall()


def running_owner(url: str, job_id: str) -> str | None:
    with psycopg.connect(url) as conn:
        row = conn.execute("SELECT lease_owner FROM jobs WHERE id = %s AND state = 'running'", (job_id,)).fetchone()
    return row[0] if row else None


def test_any_front_end_answers_any_job_and_each_is_graded_exactly_once(postgres, tmp_path):
    """40 jobs posted at once to two front ends, graded by two nodes: every one completes,
    each with exactly one accepted result, equal to `kfgrade grade --format json`; a job
    posted to one front end is answered by the other."""
    sources = {"reference": REFERENCE.read_bytes(), "slerp": corpus_source("slerp_long_path")}
    (tmp_path / "slerp.cpp").write_bytes(sources["slerp"])
    expected = {"reference": kfgrade("grade", REFERENCE, "--format", "json").json(),
                "slerp": kfgrade("grade", tmp_path / "slerp.cpp", "--format", "json").json()}
    a, b = front_end(tmp_path, "a", postgres.url), front_end(tmp_path, "b", postgres.url)
    nodes = [Node(postgres.url), Node(postgres.url)]
    try:
        kinds = ["reference" if i % 2 else "slerp" for i in range(40)]
        with ThreadPoolExecutor(8) as pool:
            posted = list(pool.map(lambda i: (submit((a, b)[i % 2].url, sources[kinds[i]]).json()["id"], kinds[i]),
                                   range(40)))
        for i, (job_id, kind) in enumerate(posted):
            view = wait_done((b, a)[i % 2].url, job_id)  # asked of the other front end
            got, want = view["result"], expected[kind]
            assert (got["status"], got["score"]) == (want["status"], want["score"])
            assert [p["score"] for p in got["parts"]] == [p["score"] for p in want["parts"]]
        log = completions(postgres.url)
        accepted = [job for job, _, ok in log if ok]
        assert sorted(accepted) == sorted(job for job, _ in posted)  # exactly once each
        assert {worker.rsplit("-worker-", 1)[0] for _, worker, _ in log} == {n.node for n in nodes}  # both worked
    finally:
        for node in nodes:
            node.stop()
        a.stop()
        b.stop()


def test_a_node_killed_mid_job_loses_it_to_another_after_its_lease(postgres, tmp_path):
    a = front_end(tmp_path, "a", postgres.url)
    first = Node(postgres.url)
    second = None
    try:
        job_id = submit(a.url, REFERENCE.read_bytes()).json()["id"]
        deadline = time.monotonic() + 60
        while running_owner(postgres.url, job_id) is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert running_owner(postgres.url, job_id).startswith(first.node)
        first.kill()  # mid-job: no chance to finish or give the job back
        killed_at = time.monotonic()
        second = Node(postgres.url)
        view = wait_done(a.url, job_id, timeout_s=120)
        assert time.monotonic() - killed_at >= float(SHORT_LEASE_S) - 1  # not before the lease ran out
        assert view["result"]["status"] == "graded" and view["result"]["score"] == 100
        log = completions(postgres.url)
        assert [(w.rsplit("-worker-", 1)[0], ok) for j, w, ok in log if j == job_id] == [(second.node, True)]
    finally:
        first.stop()
        if second:
            second.stop()
        a.stop()


def test_a_job_that_kills_its_grading_process_three_times_ends_as_an_internal_error(postgres, tmp_path):
    """On the shared queue too: a grading process killed mid-job gives the job back at once
    (no wait for its lease), the attempt counted; the fourth claim ends it with an internal
    error, stored once, and the node grades on."""
    a = front_end(tmp_path, "a", postgres.url)
    node = Node(postgres.url, lease_s="60")  # a job left to its lease would be taken again after a minute
    try:
        job_id = submit(a.url, corpus_source("bezier_timeout")).json()["id"]  # seconds long: time to kill

        def attempt_running():
            with psycopg.connect(postgres.url) as conn:
                state, attempts = conn.execute("SELECT state, attempts FROM jobs WHERE id = %s", (job_id,)).fetchone()
            return attempts if state == "running" else None

        started = time.monotonic()
        kill_grading_while_running(node.process.pid, attempt_running, times=3)
        result = wait_done(a.url, job_id)["result"]
        assert time.monotonic() - started < 60, "given back, not left for its lease to run out"
        assert result["status"] == "internal_error" and "not tried again" in result["reason"], result
        assert [(j, ok) for j, _, ok in completions(postgres.url)] == [(job_id, True)]
        assert wait_done(a.url, submit(a.url, REFERENCE.read_bytes()).json()["id"])["result"]["score"] == 100
    finally:
        node.stop()
        a.stop()


def test_a_front_end_restarted_and_the_database_restarted_lose_nothing(postgres, tmp_path):
    a = front_end(tmp_path, "a", postgres.url)
    node = Node(postgres.url)
    try:
        ids = [submit(a.url, REFERENCE.read_bytes()).json()["id"] for _ in range(4)]
        a.kill()  # the front end crashes: the jobs are in the database, not in it
        postgres.restart()  # and the database goes away and comes back while the node grades
        a.start()
        ids += [submit(a.url, REFERENCE.read_bytes()).json()["id"] for _ in range(2)]
        for job_id in ids:
            assert wait_done(a.url, job_id, timeout_s=240)["result"]["score"] == 100
        accepted = [j for j, _, ok in completions(postgres.url) if ok]
        assert sorted(accepted) == sorted(ids)
    finally:
        node.stop()
        a.stop()


def test_a_late_finish_from_an_expired_lease_is_discarded_and_logged(postgres):
    """Broken copy tried: with finish() not checking who holds the job, the late node's
    result is written over the job's and both attempts count as accepted. (A lease that ran
    out while no other node took the job is still its node's: test_service_faults.py.)"""
    from grader.service.jobs import NewJob
    from grader.service.pg_jobs import PostgresJobStore

    one, two = PostgresJobStore(postgres.url, 10, lease_s=1.0), PostgresJobStore(postgres.url, 10, lease_s=1.0)
    try:
        job_id = one.submit(NewJob(b"int main() {}", "keyframe_sample.cpp", "en", "127.0.0.1"))
        assert one.claim("slow-node").id == job_id
        assert two.claim("other-node") is None  # held: SKIP LOCKED and the lease keep it from a second node
        time.sleep(1.5)  # the lease ran out: another node takes the job over
        assert two.claim("other-node").id == job_id
        assert not one.renew(job_id, "slow-node")  # and the first holds it no more
        assert two.finish(job_id, "other-node", {"status": "graded", "score": 1}, "<p>other</p>")
        assert not one.finish(job_id, "slow-node", {"status": "graded", "score": 2}, "<p>slow</p>")
        assert one.get(job_id).result == {"status": "graded", "score": 1}
        assert sorted(one.completions()) == [(job_id, "other-node", True), (job_id, "slow-node", False)]
    finally:
        one.close()
        two.close()


def test_rate_limits_are_shared_by_every_front_end(postgres):
    from grader.service.guards import SharedRateLimiter
    from grader.service.pg_jobs import PostgresJobStore

    stores = [PostgresJobStore(postgres.url, 10), PostgresJobStore(postgres.url, 10)]
    try:
        limiters = [SharedRateLimiter(store, per_minute=6, burst=3) for store in stores]
        waits = [limiters[i % 2].take("10.0.0.7") for i in range(4)]
        assert waits[:3] == [0.0, 0.0, 0.0] and waits[3] > 5  # the fourth, at either front end, waits
        assert limiters[1].take("10.0.0.8") == 0.0  # another client has its own bucket
        limiters[0].refund("10.0.0.7")
        assert limiters[1].take("10.0.0.7") == 0.0
    finally:
        for store in stores:
            store.close()


def test_an_idle_node_wakes_on_a_notification_and_draws_the_pictures_a_front_end_wants(postgres, tmp_path):
    """An idle node waits on LISTEN, not a poll (its fallback poll is 5 s): a job posted to a
    front end elsewhere is claimed at once; the report opened through the front end gets its
    pictures from the node that holds them (broken copies tried: no NOTIFY at submit: the
    claim waits out the 5 s poll; no NOTIFY when wanted: the same for the pictures)."""
    from grader.service.pg_jobs import POLL_S

    front = Server(tmp_path / "front", ("--queue", postgres.url, "--workers", "0", "--rate-per-minute", "0")).start()
    node = GradingNode(postgres.url, 1, SHORT_LEASE_S, ("--pictures-when-opened-only",))
    try:
        time.sleep(2.0)  # the node is idle, listening
        posted = time.monotonic()
        job_id = submit(front.url, corpus_source("slerp_long_path")).json()["id"]
        while running_owner(postgres.url, job_id) is None and time.monotonic() - posted < 30:
            with psycopg.connect(postgres.url) as conn:
                if conn.execute("SELECT state FROM jobs WHERE id = %s", (job_id,)).fetchone()[0] == "done":
                    break
            time.sleep(0.05)
        assert time.monotonic() - posted < POLL_S / 2, "claimed on the notification, not the poll"
        wait_done(front.url, job_id)
        time.sleep(1.0)
        opened = time.monotonic()
        import httpx

        page = httpx.get(f"{front.url}/api/submissions/{job_id}/report", timeout=30).text
        assert "pictures-later" in page
        while "pictures-later" in page and time.monotonic() - opened < 30:
            time.sleep(0.1)
            page = httpx.get(f"{front.url}/api/submissions/{job_id}/report", timeout=30).text
        assert '<figure data-part="slerp" role="img"' in page and 'class="film"' in page
        assert time.monotonic() - opened < POLL_S, "drawn on the notification, not the poll"
    finally:
        node.stop()
        front.stop()
