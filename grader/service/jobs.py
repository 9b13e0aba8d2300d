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
    verified INTEGER NOT NULL DEFAULT 0,
    pictures TEXT NOT NULL DEFAULT 'nothing',
    pictures_owner TEXT,
    pictures_wanted_at REAL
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
              ("completions", "accepted", "INTEGER NOT NULL DEFAULT 1"),
              ("jobs", "pictures", "TEXT NOT NULL DEFAULT 'nothing'"),
              ("jobs", "pictures_owner", "TEXT"),
              ("jobs", "pictures_wanted_at", "REAL"))


class JobState(enum.Enum):
    """Where a job is (the API's "state")."""

    QUEUED = "queued"
    RUNNING = "running"
    DONE = "done"


class Pictures(enum.Enum):
    """Where a done job's pictures are. A page stored before its pictures (the verdict's) says
    they are coming: they are drawn by the worker that holds what they need (``owner``) when
    the report is opened (WANTED), or when it has nothing else to do; by any worker, graded
    again, where none holds them (its node died, or it dropped them) and the report is opened."""

    NOTHING = "nothing"  # nothing to draw, or drawn with the page: the page is whole
    PENDING = "pending"  # to draw
    WANTED = "wanted"  # to draw, and someone opened the report
    DRAWN = "drawn"  # drawn after the verdict: the page is whole


ORPHAN_PATIENCE_S = 20.0  # a wanted picture its owner has not drawn in this time is any worker's to draw
REGRADE_HOLD_S = 300.0  # one grading again for pictures holds them this long (a grading's deadline) from others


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
        """At start-up: jobs left running by a server that died go back to the queue, and the
        pictures its grading processes held are no one's (this server holds the data folder's
        lock: no other holds them), to draw by grading again when wanted."""
        with self._lock:
            self._db.execute("UPDATE jobs SET pictures_owner = NULL WHERE pictures IN ('pending', 'wanted')")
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

    def finish(self, job_id: str, worker: str, result: dict, report_html: str, pictures_later: bool = False) -> bool:
        """Store a job's result; False (and the result discarded) if it was not running.
        The attempt is logged either way. ``pictures_later``: the page is the verdict's, and
        ``worker`` holds what its pictures need."""
        pictures = Pictures.PENDING if pictures_later else Pictures.NOTHING
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            try:
                changed = self._db.execute(
                    "UPDATE jobs SET state = 'done', finished_at = ?, result_json = ?, report_html = ?, pictures = ?, "
                    "pictures_owner = ?, pictures_wanted_at = NULL WHERE id = ? AND state = 'running'",
                    (time.time(), json.dumps(result, ensure_ascii=False), report_html, pictures.value,
                     worker if pictures_later else None, job_id)).rowcount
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

    # -- the pictures, drawn after the verdict ---------------------------------------------

    def report_page(self, job_id: str) -> tuple[str | None, Pictures]:
        """A finished job's page, and where its pictures are; opening it wants them (WANTED),
        if they are still to draw."""
        with self._lock:
            self._db.execute("UPDATE jobs SET pictures = 'wanted', pictures_wanted_at = ? "
                             "WHERE id = ? AND pictures = 'pending'", (time.time(), job_id))
            row = self._db.execute("SELECT report_html, pictures FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return (row[0], Pictures(row[1])) if row else (None, Pictures.NOTHING)

    def wanted_pictures(self, worker: str) -> list[str]:
        """The jobs whose pictures ``worker`` holds and someone wants, longest wanted first."""
        with self._lock:
            rows = self._db.execute("SELECT id FROM jobs WHERE pictures = 'wanted' AND pictures_owner = ? "
                                    "ORDER BY pictures_wanted_at", (worker,)).fetchall()
        return [r[0] for r in rows]

    def drop_pictures(self, job_ids: list[str], worker: str) -> None:
        """``worker`` holds these jobs' pictures no more (its grading process dropped them, or ended)."""
        with self._lock:
            self._db.executemany("UPDATE jobs SET pictures_owner = NULL WHERE id = ? AND pictures_owner = ? "
                                 "AND pictures IN ('pending', 'wanted')", [(i, worker) for i in job_ids])

    def pictures_drawn(self, job_id: str, report_html: str, whole: Pictures = Pictures.DRAWN) -> bool:
        """The job's whole page, its pictures drawn (or, ``whole`` NOTHING, a page that says they
        will not come); False if they were drawn already."""
        with self._lock:
            return bool(self._db.execute(
                "UPDATE jobs SET report_html = ?, pictures = ?, pictures_owner = NULL "
                "WHERE id = ? AND pictures IN ('pending', 'wanted')", (report_html, whole.value, job_id)).rowcount)

    def claim_orphan_pictures(self, worker: str, patience_s: float = ORPHAN_PATIENCE_S) -> tuple[Claimed, dict] | None:
        """A wanted job whose pictures no worker holds (or whose holder has not drawn them in
        ``patience_s``), taken by ``worker`` to grade again: the job and its stored result."""
        now = time.time()
        with self._lock:
            row = self._db.execute(
                "UPDATE jobs SET pictures_owner = ?, pictures_wanted_at = ? WHERE seq = (SELECT seq FROM jobs "
                "WHERE pictures = 'wanted' AND (pictures_owner IS NULL OR pictures_wanted_at < ?) "
                "ORDER BY pictures_wanted_at LIMIT 1) RETURNING id, source, file_name, lang, attempts, result_json",
                (worker, now + REGRADE_HOLD_S, now - patience_s)).fetchone()
        return (Claimed(*row[:5]), json.loads(row[5])) if row else None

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
