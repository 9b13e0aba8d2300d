"""The batch's SQLite file: each participant's result stored the moment it is done, so
that an interrupted batch resumes where it stopped."""

from __future__ import annotations

import hashlib
import json
import sqlite3
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from .intake import StudentSubmission

SCHEMA = """
CREATE TABLE IF NOT EXISTS results (
    participant_id TEXT PRIMARY KEY,
    name TEXT NOT NULL,
    folder TEXT NOT NULL,
    file TEXT,
    content_hash TEXT NOT NULL,
    config TEXT NOT NULL,
    status TEXT NOT NULL,
    score REAL NOT NULL,
    max_score REAL NOT NULL,
    notes TEXT NOT NULL,
    result_json TEXT NOT NULL,
    report_html TEXT NOT NULL,
    graded_at REAL NOT NULL,
    seconds REAL NOT NULL DEFAULT 0
);
"""
# Columns added since a store could first have been written, each with how to add it.
MIGRATIONS = {"seconds": "ALTER TABLE results ADD COLUMN seconds REAL NOT NULL DEFAULT 0"}


# Results that are no grade: a file that is not the assignment, a folder without one, the
# grader's own failure. Nothing gives them a grade: their worksheet rows are left as they were,
# blank, grades.csv's score is blank, the summary says "not graded" (a compile error is a
# result: 0).
NOT_GRADED = ("rejected", "internal_error")


@dataclass(frozen=True)
class StoredResult:
    """One participant's stored result."""

    participant_id: str
    name: str
    folder: str
    file: str | None
    status: str
    score: float
    max_score: float
    notes: tuple[str, ...]
    result: dict  # the contract's JSON
    html: str  # the student's report page
    team: bool = False  # a group's submission: participant_id is the group id (intake.StudentSubmission)
    seconds: float = 0.0  # how long its grading took (0 where a store from before kept no time)

    @property
    def is_a_grade(self) -> bool:
        """Whether the result gives a grade (NOT_GRADED's do not)."""
        return self.status not in NOT_GRADED


class ResultStore:
    """The SQLite file in the output folder; safe to use from several threads."""

    def __init__(self, path: Path):
        self.path = path
        self._lock = threading.Lock()
        self._db = sqlite3.connect(path, check_same_thread=False, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=NORMAL")
        self._db.executescript(SCHEMA)
        present = {row[1] for row in self._db.execute("PRAGMA table_info(results)")}
        for column, statement in MIGRATIONS.items():
            if column not in present:  # a store written by an older kfgrade: resume it, do not regrade
                self._db.execute(statement)

    def is_done(self, participant_id: str, content_hash: str, config: str) -> bool:
        """Whether this exact content was graded under this configuration."""
        with self._lock:
            row = self._db.execute("SELECT content_hash, config FROM results WHERE participant_id = ?",
                                   (participant_id,)).fetchone()
        return row == (content_hash, config)

    def save(self, student: StudentSubmission, content_hash: str, config: str, result: dict, html: str,
             seconds: float = 0.0) -> None:
        """Store a result at once (one transaction a row: a crash loses at most the one in flight)."""
        with self._lock:
            self._db.execute(
                "INSERT OR REPLACE INTO results (participant_id, name, folder, file, content_hash, config, status, "
                "score, max_score, notes, result_json, report_html, graded_at, seconds) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (student.participant_id, student.name, student.folder, student.chosen, content_hash, config,
                 result["status"], result["score"], result["max_score"], json.dumps(list(student.notes)),
                 json.dumps(result, ensure_ascii=False, sort_keys=True), html, time.time(), seconds))

    def results(self, participant_ids: list[str] | None = None) -> list[StoredResult]:
        """Stored results, by participant id (numerically), optionally only these participants
        (``current_results`` gives them with the names of the current download)."""
        with self._lock:
            rows = self._db.execute("SELECT participant_id, name, folder, file, status, score, max_score, notes, "
                                    "result_json, report_html, seconds FROM results").fetchall()
        wanted = set(participant_ids) if participant_ids is not None else None
        out = [StoredResult(r[0], r[1], r[2], r[3], r[4], r[5], r[6], tuple(json.loads(r[7])), json.loads(r[8]), r[9],
                            seconds=r[10])
               for r in rows if wanted is None or r[0] in wanted]
        return sorted(out, key=lambda r: int(r.participant_id) if r.participant_id.isdigit() else 0)

    def count(self) -> int:
        """How many results are stored."""
        with self._lock:
            return self._db.execute("SELECT COUNT(*) FROM results").fetchone()[0]

    def close(self) -> None:
        """Close the database."""
        self._db.close()


def content_hash(student: StudentSubmission) -> str:
    """What identifies a submission's content: its file names, the chosen one, and the
    content of every file kept (the graded source and the report PDF)."""
    h = hashlib.sha256("\0".join([student.chosen or "", *sorted(student.files)]).encode())
    for name in sorted(student.files):
        h.update(hashlib.sha256(student.files[name]).digest())
    return h.hexdigest()
