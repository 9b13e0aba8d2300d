"""The service's job queue, persisted in SQLite: every accepted submission is a row
the moment it is accepted, so a restart (or a crash) loses none. A job goes
queued -> running -> done; a job still running when the server died is queued
again at the next start. Every grading attempt that ends is logged in its own
table, whether its result was taken (the job was running) or discarded (it was not):
so a job graded twice shows as two rows, and "each job done exactly once" can be
checked, not assumed.

Names are typed by whoever submits: ``verified`` is false for every submission the
public API takes (the service has no verified identities yet)."""

from __future__ import annotations

import enum
import json
import secrets
import sqlite3
import threading
import time
from dataclasses import dataclass
from pathlib import Path

SCHEMA = """
CREATE TABLE IF NOT EXISTS jobs (
    seq INTEGER PRIMARY KEY AUTOINCREMENT,
    id TEXT NOT NULL UNIQUE,
    state TEXT NOT NULL,
    client TEXT NOT NULL,
    student TEXT NOT NULL,
    file_name TEXT NOT NULL,
    lang TEXT NOT NULL,
    source BLOB NOT NULL,
    attempts INTEGER NOT NULL DEFAULT 0,
    submitted_at REAL NOT NULL,
    started_at REAL,
    finished_at REAL,
    result_json TEXT,
    report_html TEXT,
    verified INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX IF NOT EXISTS jobs_state ON jobs (state, seq);
CREATE TABLE IF NOT EXISTS completions (
    job_id TEXT NOT NULL,
    worker TEXT NOT NULL,
    at REAL NOT NULL,
    accepted INTEGER NOT NULL DEFAULT 1
);
"""
# Columns added since the first schema: (table, column, its definition), added to older files at start.
MIGRATIONS = (("jobs", "verified", "INTEGER NOT NULL DEFAULT 0"),
              ("completions", "accepted", "INTEGER NOT NULL DEFAULT 1"))


class JobState(enum.Enum):
    """Where a job is (the API's "state")."""

    QUEUED = "queued"
    RUNNING = "running"
    DONE = "done"


class QueueFull(Exception):
    """The queue holds as many waiting jobs as it may."""


@dataclass(frozen=True)
class NewJob:
    """What a submission brings."""

    source: bytes
    file_name: str
    lang: str
    client: str
    student: str = ""
    verified: bool = False  # the name was checked by someone the service trusts (none can be, yet)


@dataclass(frozen=True)
class Job:
    """A job as stored."""

    id: str
    state: JobState
    student: str
    file_name: str
    lang: str
    client: str
    attempts: int
    submitted_at: float
    started_at: float | None
    finished_at: float | None
    result: dict | None  # the contract's JSON, when done
    verified: bool = False  # whether ``student`` was checked; a typed name is not
    position: int | None = None  # how many queued jobs are ahead, when queued


class StoreUnavailable(RuntimeError):
    """The job store did not answer in the time a client's request may wait (the shared
    queue's database is away): the service answers 503 with Retry-After."""


@dataclass(frozen=True)
class Claimed:
    """A job a worker took: what it needs to grade it."""

    id: str
    source: bytes
    file_name: str
    lang: str
    attempts: int
    taken_from: str | None = None  # the node whose lease on it ran out (the shared queue's takeover)


JOB_COLUMNS = ("id, state, student, file_name, lang, client, attempts, submitted_at, started_at, finished_at, "
            "result_json, verified")


def job_from_row(row: tuple, position: int | None = None) -> Job:
    """A Job from a row of JOB_COLUMNS (either queue's)."""
    return Job(row[0], JobState(row[1]), row[2], row[3], row[4], row[5], row[6], row[7], row[8], row[9],
               json.loads(row[10]) if row[10] else None, bool(row[11]), position)


class JobStore:
    """The queue's SQLite file. One store a process, shared by the web handlers and the workers."""

    poll_s = 1.0  # an idle worker's wait for work (a submission here wakes it at once)
    leases = False  # one process holds every running job: nothing to renew

    def __init__(self, path: Path, max_queued: int):
        self.path = path
        self.max_queued = max_queued
        self._lock = threading.Lock()
        self._db = sqlite3.connect(path, check_same_thread=False, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=FULL")  # an accepted job survives a power cut, not only a kill
        self._db.executescript(SCHEMA)
        for table, column, definition in MIGRATIONS:
            if column not in {r[1] for r in self._db.execute(f"PRAGMA table_info({table})")}:
                self._db.execute(f"ALTER TABLE {table} ADD COLUMN {column} {definition}")

    def submit(self, job: NewJob) -> str:
        """Accept a job (QueueFull when max_queued are already waiting); returns its id,
        unguessable, since it is all a student needs to read the result."""
        job_id = secrets.token_urlsafe(12)
        with self._lock:
            (queued,) = self._db.execute("SELECT COUNT(*) FROM jobs WHERE state = 'queued'").fetchone()
            if queued >= self.max_queued:
                raise QueueFull()
            self._db.execute(
                "INSERT INTO jobs (id, state, client, student, file_name, lang, source, submitted_at, verified) "
                "VALUES (?, 'queued', ?, ?, ?, ?, ?, ?, ?)",
                (job_id, job.client, job.student, job.file_name, job.lang, job.source, time.time(), int(job.verified)))
        return job_id

    def resume(self) -> int:
        """At start-up: jobs left running by a server that died go back to the queue."""
        with self._lock:
            return self._db.execute("UPDATE jobs SET state = 'queued', started_at = NULL "
                                    "WHERE state = 'running'").rowcount

    def claim(self, worker: str = "worker") -> Claimed | None:
        """Take the oldest queued job, atomically (one UPDATE), or None (``worker`` is for the
        shared queue's leases: here one process holds every running job)."""
        with self._lock:
            row = self._db.execute(
                "UPDATE jobs SET state = 'running', started_at = ?, attempts = attempts + 1 "
                "WHERE seq = (SELECT seq FROM jobs WHERE state = 'queued' ORDER BY seq LIMIT 1) "
                "RETURNING id, source, file_name, lang, attempts", (time.time(),)).fetchone()
        return Claimed(*row) if row else None

    def release(self, job_id: str, worker: str, counts: bool = True) -> bool:
        """Put a running job back in the queue, in its place: its grading stopped before it gave
        a result (the attempt stays counted, unless not ``counts``: the server stopped it).
        False if it was not running."""
        with self._lock:
            return bool(self._db.execute("UPDATE jobs SET state = 'queued', started_at = NULL, "
                                         "attempts = attempts - ? WHERE id = ? AND state = 'running'",
                                         (0 if counts else 1, job_id)).rowcount)

    def finish(self, job_id: str, worker: str, result: dict, report_html: str) -> bool:
        """Store a job's result; False (and the result discarded) if it was not running.
        The attempt is logged either way."""
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            try:
                changed = self._db.execute(
                    "UPDATE jobs SET state = 'done', finished_at = ?, result_json = ?, report_html = ? "
                    "WHERE id = ? AND state = 'running'",
                    (time.time(), json.dumps(result, ensure_ascii=False), report_html, job_id)).rowcount
                self._db.execute("INSERT INTO completions (job_id, worker, at, accepted) VALUES (?, ?, ?, ?)",
                                 (job_id, worker, time.time(), int(bool(changed))))
                self._db.execute("COMMIT")
            except BaseException:
                self._db.execute("ROLLBACK")
                raise
        return bool(changed)

    def get(self, job_id: str) -> Job | None:
        """A job, with its place in the queue when it waits."""
        with self._lock:
            row = self._db.execute(f"SELECT {JOB_COLUMNS}, seq FROM jobs WHERE id = ?", (job_id,)).fetchone()
            if row is None:
                return None
            position = None
            if row[1] == JobState.QUEUED.value:
                (position,) = self._db.execute("SELECT COUNT(*) FROM jobs WHERE state = 'queued' AND seq < ?",
                                               (row[-1],)).fetchone()
        return job_from_row(row, position)

    def report_html(self, job_id: str) -> str | None:
        """The HTML report of a finished job."""
        with self._lock:
            row = self._db.execute("SELECT report_html FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return row[0] if row else None

    def recent(self, limit: int) -> list[Job]:
        """The newest jobs first."""
        with self._lock:
            rows = self._db.execute(f"SELECT {JOB_COLUMNS} FROM jobs ORDER BY seq DESC LIMIT ?", (limit,)).fetchall()
        return [job_from_row(r) for r in rows]

    def done_with_sources(self, prefix_bytes: int) -> list[tuple[Job, bytes]]:
        """Every finished job with the first ``prefix_bytes`` of its source, oldest first (for
        the class summary)."""
        with self._lock:
            rows = self._db.execute(f"SELECT {JOB_COLUMNS}, substr(source, 1, ?) FROM jobs WHERE state = 'done' "
                                    "ORDER BY seq", (prefix_bytes,)).fetchall()
        return [(job_from_row(r[:-1]), r[-1]) for r in rows]

    def counts(self) -> dict[str, int]:
        """How many jobs are in each state."""
        with self._lock:
            rows = self._db.execute("SELECT state, COUNT(*) FROM jobs GROUP BY state").fetchall()
        return {s.value: 0 for s in JobState} | dict(rows)

    def mean_seconds(self, last: int = 20) -> float | None:
        """The mean grading time of the last finished jobs (for Retry-After)."""
        with self._lock:
            (mean,) = self._db.execute(
                "SELECT AVG(finished_at - started_at) FROM (SELECT finished_at, started_at FROM jobs "
                "WHERE state = 'done' AND started_at IS NOT NULL ORDER BY seq DESC LIMIT ?)", (last,)).fetchone()
        return mean

    def impatient(self) -> "JobStore":
        """This store, for a request a client waits on (a local file: it never goes away)."""
        return self

    def close(self) -> None:
        """Close the database."""
        with self._lock:
            self._db.close()
