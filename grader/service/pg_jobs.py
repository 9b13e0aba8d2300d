"""The job queue in PostgreSQL, shared by any number of front ends and grading nodes
(`kfgrade serve --queue postgresql://...`, `kfgrade worker --queue ...`): the same
operations as the embedded SQLite queue (jobs.JobStore), for many machines.

- A grading node claims the oldest job with `SELECT ... FOR UPDATE SKIP LOCKED`, so two
  nodes never take the same one and none waits for another's lock, and holds it by a
  lease (LEASE_S) that its heartbeat renews while it grades. A node that stops renewing
  (killed, cut off, frozen) loses the job to the next claim once the lease runs out.
- A result is written once: by the node that holds the job, while no other has taken it
  (a lease that ran out while the database was away is still the node's, until another
  claims the job). A late finish from a node whose job was taken over is discarded; every
  attempt, taken or not, is a row of `completions`, so "each job done exactly once" can be
  checked.
- Times are the database's (clock_timestamp()), so nodes' clocks need not agree.
- The schema is made, and migrated, by the program at start (under an advisory lock, so
  that nodes starting at once do not race); rate-limit buckets live here too, so every
  front end counts the same submissions.
"""

from __future__ import annotations

import copy
import json
from concurrent.futures import ThreadPoolExecutor
from concurrent.futures import TimeoutError as FutureTimeout
import secrets
import threading
import time

import psycopg
from psycopg.errors import OperationalError
from psycopg_pool import ConnectionPool, PoolTimeout

from .events import log_event
from .jobs import (JOB_COLUMNS, ORPHAN_PATIENCE_S, REGRADE_HOLD_S, Claimed, Job, JobState, NewJob, Pictures,
                   QueueFull, StoreUnavailable, job_from_row)

LEASE_S = 30.0  # how long a claim holds without a heartbeat
POLL_S = 5.0  # how often an idle grading node asks for work, should a wake-up be lost (it LISTENs: listen())
WAKE_CHANNEL = "kfgrade_wake"  # NOTIFYed when a job is queued or a report's pictures are wanted
LISTEN_RETRY_S = 2.0  # a listener whose connection failed connects again after this
SCHEMA_LOCK = 0x6B66677264  # pg_advisory_lock key: "kfgrd"
QUEUE_LOCK = 0x6B66677271  # pg_advisory_xact_lock key of the queue limit: "kfgrq"
NOW = "EXTRACT(EPOCH FROM clock_timestamp())"
SCHEMA = [
    """CREATE TABLE IF NOT EXISTS jobs (
        seq BIGSERIAL PRIMARY KEY,
        id TEXT NOT NULL UNIQUE,
        state TEXT NOT NULL,
        client TEXT NOT NULL,
        student TEXT NOT NULL,
        file_name TEXT NOT NULL,
        lang TEXT NOT NULL,
        source BYTEA NOT NULL,
        attempts INTEGER NOT NULL DEFAULT 0,
        submitted_at DOUBLE PRECISION NOT NULL,
        started_at DOUBLE PRECISION,
        finished_at DOUBLE PRECISION,
        result_json TEXT,
        report_html TEXT,
        verified BOOLEAN NOT NULL DEFAULT FALSE,
        lease_owner TEXT,
        lease_until DOUBLE PRECISION)""",
    "CREATE INDEX IF NOT EXISTS jobs_state ON jobs (state, seq)",
    """CREATE TABLE IF NOT EXISTS completions (
        job_id TEXT NOT NULL,
        worker TEXT NOT NULL,
        at DOUBLE PRECISION NOT NULL,
        accepted BOOLEAN NOT NULL)""",
    """CREATE TABLE IF NOT EXISTS rate_buckets (
        client TEXT PRIMARY KEY,
        tokens DOUBLE PRECISION NOT NULL,
        updated DOUBLE PRECISION NOT NULL)""",
]
# Columns added since the first schema, added to an older database at start.
MIGRATIONS: tuple[tuple[str, str, str], ...] = (("jobs", "pictures", "TEXT NOT NULL DEFAULT 'nothing'"),
                                                ("jobs", "pictures_owner", "TEXT"),
                                                ("jobs", "pictures_wanted_at", "DOUBLE PRECISION"))
RETRIES = 30  # a statement is tried again this many times, a second apart, while the database is away
REQUEST_WAIT_S = 4.0  # how long a client's request waits for the database before the answer is 503


class DatabaseHealth:
    """Whether the database answered last time, shared by the stores of one pool: its losses
    and returns are logged once each."""

    def __init__(self):
        self._lock, self._away = threading.Lock(), False

    def lost(self, error: Exception) -> None:
        with self._lock:
            if self._away:
                return
            self._away = True
        log_event("database_lost", error=f"{type(error).__name__}: {str(error).strip()[:200]}")

    def back(self) -> None:
        if not self._away:
            return
        with self._lock:
            if not self._away:
                return
            self._away = False
        log_event("database_back")


class PostgresJobStore:
    """The queue in a PostgreSQL database; safe to share between threads and machines."""

    poll_s = POLL_S
    leases = True  # a running job is held by a lease its node's heartbeat renews

    def __init__(self, url: str, max_queued: int, lease_s: float = LEASE_S):
        self.url, self.max_queued, self.lease_s = url, max_queued, lease_s
        # no check on every checkout (a round trip each): a broken connection fails its statement,
        # which _run tries again on a new one
        self._pool = ConnectionPool(url, min_size=2, max_size=16, kwargs={"autocommit": True, "connect_timeout": 5},
                                    open=True)
        self._patience_s: float | None = None  # None: as patient as RETRIES (the grading nodes' calls)
        # the threads requests wait on (a statement to a database that never answers keeps
        # its thread and its connection: at most the pool's size of them)
        self._requests = ThreadPoolExecutor(max_workers=16, thread_name_prefix="kfgrade-db-request")
        self._health = DatabaseHealth()
        self._run(self._create_schema)

    # -- plumbing -----------------------------------------------------------------------

    def _run(self, work):
        """work(connection), tried again while the database is restarting or unreachable (a
        second apart, RETRIES times). A store made by impatient() runs it in a thread of its
        own and waits REQUEST_WAIT_S at most, whatever the database does (refuses, or accepts
        and never answers), then raises StoreUnavailable. The first failure and the first
        success after it are logged (database_lost, database_back), once for every store
        sharing the pool."""
        if self._patience_s is None:
            return self._attempts(work, None)
        deadline = time.monotonic() + self._patience_s
        future = self._requests.submit(self._attempts, work, deadline)
        try:
            return future.result(timeout=self._patience_s + 0.5)
        except FutureTimeout:
            error = StoreUnavailable(f"the database gave no answer in {self._patience_s:g} s")
            self._health.lost(error)
            raise error from None

    def _attempts(self, work, deadline: float | None):
        if deadline is not None and time.monotonic() >= deadline:  # waited its turn too long: not started
            raise StoreUnavailable("no request thread was free in time")
        for attempt in range(RETRIES):
            try:
                wait = None if deadline is None else max(0.1, deadline - time.monotonic())
                with self._pool.connection(timeout=wait) as conn:
                    answer = work(conn)
                self._health.back()
                return answer
            except (OperationalError, PoolTimeout) as e:
                self._health.lost(e)
                if deadline is not None and time.monotonic() + 0.5 >= deadline:
                    raise StoreUnavailable(str(e)) from e
                if attempt == RETRIES - 1:
                    raise
                time.sleep(1.0 if deadline is None else 0.5)
        return None

    def impatient(self) -> "PostgresJobStore":
        """This store (its pool shared) for a request a client waits on: it gives up after
        REQUEST_WAIT_S (StoreUnavailable) rather than trying for half a minute."""
        view = copy.copy(self)
        view._patience_s = REQUEST_WAIT_S
        return view

    def _create_schema(self, conn) -> None:
        with conn.transaction():
            conn.execute("SELECT pg_advisory_xact_lock(%s)", (SCHEMA_LOCK,))
            for statement in SCHEMA:
                conn.execute(statement)
            for table, column, definition in MIGRATIONS:
                conn.execute(f"ALTER TABLE {table} ADD COLUMN IF NOT EXISTS {column} {definition}")

    # -- the queue --------------------------------------------------------------------

    def submit(self, job: NewJob) -> str:
        """Accept a job (QueueFull when max_queued are already waiting); returns its id."""
        job_id = secrets.token_urlsafe(12)

        def work(conn):
            with conn.transaction():
                # one submit counts and inserts at a time, whatever the front end: the limit holds
                conn.execute("SELECT pg_advisory_xact_lock(%s)", (QUEUE_LOCK,))
                (queued,) = conn.execute("SELECT COUNT(*) FROM jobs WHERE state = 'queued'").fetchone()
                if queued >= self.max_queued:
                    raise QueueFull()
                # ON CONFLICT: a retry after a commit whose answer was lost adds no second job
                conn.execute(
                    "INSERT INTO jobs (id, state, client, student, file_name, lang, source, submitted_at, verified) "
                    f"VALUES (%s, 'queued', %s, %s, %s, %s, %s, {NOW}, %s) ON CONFLICT (id) DO NOTHING",
                    (job_id, job.client, job.student, job.file_name, job.lang, job.source, job.verified))
                conn.execute(f"NOTIFY {WAKE_CHANNEL}")  # delivered at the commit
        self._run(work)
        return job_id

    def resume(self) -> int:
        """Nothing to do at a start: another node may be grading what is running; a job whose
        node died is taken again when its lease runs out."""
        return 0

    def claim(self, worker: str = "worker") -> Claimed | None:
        """Take the oldest job that is queued, or running on a lease that ran out, and hold it."""
        def work(conn):
            return conn.execute(
                "WITH picked AS (SELECT seq, lease_owner AS was_owner FROM jobs WHERE state = 'queued' "
                f"OR (state = 'running' AND lease_until < {NOW}) ORDER BY seq LIMIT 1 FOR UPDATE SKIP LOCKED) "
                f"UPDATE jobs SET state = 'running', started_at = {NOW}, attempts = attempts + 1, "
                f"lease_owner = %s, lease_until = {NOW} + %s FROM picked WHERE jobs.seq = picked.seq "
                "RETURNING id, source, file_name, lang, attempts, picked.was_owner", (worker, self.lease_s)).fetchone()
        row = self._run(work)
        return Claimed(row[0], bytes(row[1]), row[2], row[3], row[4], row[5]) if row else None

    def renew(self, job_id: str, worker: str) -> bool:
        """The heartbeat: extend this worker's lease on the job; False if it holds it no more
        (another node took it). A lease that ran out while no other node took the job (the
        database was away) is this worker's still."""
        def work(conn):
            return conn.execute(
                f"UPDATE jobs SET lease_until = {NOW} + %s WHERE id = %s AND state = 'running' "
                "AND lease_owner = %s", (self.lease_s, job_id, worker)).rowcount
        return bool(self._run(work))

    def release(self, job_id: str, worker: str, counts: bool = True) -> bool:
        """Put a job this worker holds back in the queue, in its place: its grading stopped before
        it gave a result (the attempt stays counted, unless not ``counts``: its node stopped it).
        False if the worker holds it no more."""
        return bool(self._run(lambda conn: conn.execute(
            "UPDATE jobs SET state = 'queued', started_at = NULL, lease_owner = NULL, lease_until = NULL, "
            "attempts = attempts - %s WHERE id = %s AND state = 'running' AND lease_owner = %s",
            (0 if counts else 1, job_id, worker)).rowcount))

    def finish(self, job_id: str, worker: str, result: dict, report_html: str, pictures_later: bool = False) -> bool:
        """Store a job's result if this worker holds the job (its lease, or a lease that ran
        out while no other node took the job); else discard it. Recorded either way.
        ``pictures_later``: the page is the verdict's, and ``worker`` holds what its pictures need."""
        pictures = Pictures.PENDING if pictures_later else Pictures.NOTHING

        def work(conn):
            with conn.transaction():
                changed = conn.execute(
                    f"UPDATE jobs SET state = 'done', finished_at = {NOW}, result_json = %s, report_html = %s, "
                    "lease_owner = NULL, lease_until = NULL, pictures = %s, pictures_owner = %s, "
                    "pictures_wanted_at = NULL WHERE id = %s AND state = 'running' AND lease_owner = %s",
                    (json.dumps(result, ensure_ascii=False), report_html, pictures.value,
                     worker if pictures_later else None, job_id, worker)).rowcount
                conn.execute(f"INSERT INTO completions (job_id, worker, at, accepted) VALUES (%s, %s, {NOW}, %s)",
                             (job_id, worker, bool(changed)))
                return bool(changed)
        return self._run(work)

    # -- reading ----------------------------------------------------------------------

    def get(self, job_id: str) -> Job | None:
        """A job, with its place in the queue when it waits (one statement: a page polls this)."""
        row = self._run(lambda conn: conn.execute(
            f"SELECT {', '.join('j.' + c.strip() for c in JOB_COLUMNS.split(','))}, "
            "CASE WHEN j.state = 'queued' THEN (SELECT COUNT(*) FROM jobs q WHERE q.state = 'queued' "
            "AND q.seq < j.seq) END FROM jobs j WHERE j.id = %s", (job_id,)).fetchone())
        return None if row is None else job_from_row(row, None if row[-1] is None else int(row[-1]))

    def report_html(self, job_id: str) -> str | None:
        row = self._run(lambda conn: conn.execute("SELECT report_html FROM jobs WHERE id = %s", (job_id,)).fetchone())
        return row[0] if row else None

    # -- the pictures, drawn after the verdict (jobs.Pictures) --------------------------------

    def report_page(self, job_id: str) -> tuple[str | None, Pictures]:
        """A finished job's page, and where its pictures are; opening it wants them, if they
        are still to draw (and wakes the grading nodes)."""
        def work(conn):
            with conn.transaction():
                wanted = conn.execute(f"UPDATE jobs SET pictures = 'wanted', pictures_wanted_at = {NOW} "
                                      "WHERE id = %s AND pictures = 'pending'", (job_id,)).rowcount
                if wanted:
                    conn.execute(f"NOTIFY {WAKE_CHANNEL}")
                return conn.execute("SELECT report_html, pictures FROM jobs WHERE id = %s", (job_id,)).fetchone()
        row = self._run(work)
        return (row[0], Pictures(row[1])) if row else (None, Pictures.NOTHING)

    def wanted_pictures(self, worker: str) -> list[str]:
        """The jobs whose pictures ``worker`` holds and someone wants, longest wanted first."""
        rows = self._run(lambda conn: conn.execute(
            "SELECT id FROM jobs WHERE pictures = 'wanted' AND pictures_owner = %s ORDER BY pictures_wanted_at",
            (worker,)).fetchall())
        return [r[0] for r in rows]

    def drop_pictures(self, job_ids: list[str], worker: str) -> None:
        """``worker`` holds these jobs' pictures no more."""
        if job_ids:
            self._run(lambda conn: conn.execute(
                "UPDATE jobs SET pictures_owner = NULL WHERE id = ANY(%s) AND pictures_owner = %s "
                "AND pictures IN ('pending', 'wanted')", (list(job_ids), worker)))

    def pictures_drawn(self, job_id: str, report_html: str, whole: Pictures = Pictures.DRAWN) -> bool:
        """The job's whole page, its pictures drawn (or a page that says they will not come)."""
        return bool(self._run(lambda conn: conn.execute(
            "UPDATE jobs SET report_html = %s, pictures = %s, pictures_owner = NULL "
            "WHERE id = %s AND pictures IN ('pending', 'wanted')", (report_html, whole.value, job_id)).rowcount))

    def claim_orphan_pictures(self, worker: str, patience_s: float = ORPHAN_PATIENCE_S) -> tuple[Claimed, dict] | None:
        """A wanted job whose pictures no worker holds (or whose holder has not drawn them in
        ``patience_s``), taken by ``worker`` to grade again: the job and its stored result."""
        def work(conn):
            return conn.execute(
                "WITH picked AS (SELECT seq FROM jobs WHERE pictures = 'wanted' AND (pictures_owner IS NULL "
                f"OR pictures_wanted_at < {NOW} - %s) ORDER BY pictures_wanted_at LIMIT 1 FOR UPDATE SKIP LOCKED) "
                f"UPDATE jobs SET pictures_owner = %s, pictures_wanted_at = {NOW} + %s FROM picked "
                "WHERE jobs.seq = picked.seq RETURNING id, source, file_name, lang, attempts, result_json",
                (patience_s, worker, REGRADE_HOLD_S)).fetchone()
        row = self._run(work)
        return (Claimed(row[0], bytes(row[1]), row[2], row[3], row[4]), json.loads(row[5])) if row else None

    def recent(self, limit: int) -> list[Job]:
        rows = self._run(lambda conn: conn.execute(f"SELECT {JOB_COLUMNS} FROM jobs ORDER BY seq DESC LIMIT %s",
                                                   (limit,)).fetchall())
        return [job_from_row(r) for r in rows]

    def done_with_sources(self, prefix_bytes: int) -> list[tuple[Job, bytes]]:
        rows = self._run(lambda conn: conn.execute(
            f"SELECT {JOB_COLUMNS}, substring(source from 1 for %s) FROM jobs WHERE state = 'done' ORDER BY seq",
            (prefix_bytes,)).fetchall())
        return [(job_from_row(r[:-1]), bytes(r[-1])) for r in rows]

    def counts(self) -> dict[str, int]:
        rows = self._run(lambda conn: conn.execute("SELECT state, COUNT(*) FROM jobs GROUP BY state").fetchall())
        return {s.value: 0 for s in JobState} | {state: int(n) for state, n in rows}

    def mean_seconds(self, last: int = 20) -> float | None:
        (mean,) = self._run(lambda conn: conn.execute(
            "SELECT AVG(finished_at - started_at) FROM (SELECT finished_at, started_at FROM jobs "
            "WHERE state = 'done' AND started_at IS NOT NULL ORDER BY seq DESC LIMIT %s) AS last", (last,)).fetchone())
        return float(mean) if mean is not None else None

    def completions(self) -> list[tuple[str, str, bool]]:
        """Every grading attempt that ended: (job id, worker, whether its result was taken)."""
        return [tuple(r) for r in self._run(lambda conn: conn.execute(
            "SELECT job_id, worker, accepted FROM completions ORDER BY at").fetchall())]

    # -- rate limits, shared by every front end -----------------------------------------

    def take_token(self, client: str, per_minute: float, burst: int) -> float:
        """The token bucket of guards.RateLimiter, kept in the database: 0 if the client may
        submit now (a token taken), else seconds until it may."""
        if per_minute <= 0:
            return 0.0
        rate = per_minute / 60.0

        def work(conn):
            with conn.transaction():
                conn.execute(f"INSERT INTO rate_buckets (client, tokens, updated) VALUES (%s, %s, {NOW}) "
                             "ON CONFLICT (client) DO NOTHING", (client, float(burst)))
                tokens, now = conn.execute(
                    f"SELECT LEAST(%s, tokens + ({NOW} - updated) * %s), {NOW} FROM rate_buckets "
                    "WHERE client = %s FOR UPDATE", (float(burst), rate, client)).fetchone()
                taken = tokens >= 1.0
                conn.execute("UPDATE rate_buckets SET tokens = %s, updated = %s WHERE client = %s",
                             (tokens - 1.0 if taken else tokens, now, client))
                return 0.0 if taken else (1.0 - tokens) / rate
        return self._run(work)

    def refund_token(self, client: str, burst: int) -> None:
        """Give back the token of a submission refused for another reason."""
        self._run(lambda conn: conn.execute("UPDATE rate_buckets SET tokens = LEAST(%s, tokens + 1) WHERE client = %s",
                                            (float(burst), client)))

    def listen(self, wake, stopping: threading.Event) -> None:
        """Call ``wake()`` whenever any front end queues a job or wants a report's pictures
        (LISTEN on a connection of its own), until ``stopping``; a lost connection is made again
        (logged once each way, with the store's health), and wakes the caller, which looks
        for work then. Run in a thread of its own: idle grading nodes wait on this, not on a poll."""
        while not stopping.is_set():
            try:
                with psycopg.connect(self.url, autocommit=True, connect_timeout=5) as conn:
                    conn.execute(f"LISTEN {WAKE_CHANNEL}")
                    self._health.back()
                    wake()  # what was queued while it was not listening
                    while not stopping.is_set():
                        for _ in conn.notifies(timeout=1.0, stop_after=1):
                            wake()
            except psycopg.Error as e:
                self._health.lost(e)
                stopping.wait(LISTEN_RETRY_S)

    def close(self) -> None:
        self._requests.shutdown(wait=False, cancel_futures=True)
        self._pool.close()
