"""The worker pool: one thread a core, each taking the oldest queued job and grading
it with the very call `kfgrade grade` makes. Threads suffice: the work is done by
g++ and the sandboxed harness, in processes of their own."""

from __future__ import annotations

import os
import socket
import sys
import threading
from dataclasses import dataclass

from ..build import Toolchain
from ..pipeline import empty_parts, grade_submission
from ..reporters import html_report
from ..reporters.json_report import to_dict
from ..result import Report, Status
from ..rubric import Assignment
from ..sandbox import Sandbox
from .jobs import Claimed, JobStore

MAX_ATTEMPTS = 3  # a job that took the server down this often is not tried again
HEARTBEAT_S = 5.0  # how often the leases of the jobs being graded are renewed (pg_jobs.LEASE_S is 30 s)


@dataclass(frozen=True)
class Grading:
    """What every job is graded with."""

    assignment: Assignment
    toolchain: Toolchain
    sandbox: Sandbox
    jobs_per_submission: int = 1

    def grade(self, job: Claimed) -> Report:
        """The report of one job, as `kfgrade grade` would make it (and its pictures)."""
        if job.attempts > MAX_ATTEMPTS:
            reason = (f"kfgrade stopped {MAX_ATTEMPTS} times while grading this submission; "
                      "it was not tried again. Tell the course staff.")
            return Report(Status.INTERNAL_ERROR, empty_parts(self.assignment), job.file_name, reason=reason,
                          sandbox=self.sandbox.mode.value)
        return grade_submission(job.source, assignment=self.assignment, toolchain=self.toolchain,
                                sandbox=self.sandbox, file_name=job.file_name, lang=job.lang,
                                jobs=self.jobs_per_submission, size=len(job.source), pictures=True)


class WorkerPool:
    """``count`` threads draining the store's queue until stopped, and a heartbeat that renews
    the leases of the jobs they grade (the shared queue's; the SQLite queue needs none).
    Worker names carry the host and the process, so that they are unique across nodes."""

    def __init__(self, store: JobStore, grading: Grading, count: int, heartbeat_s: float | None = None):
        self.store, self.grading, self.count = store, grading, count
        # a sixth of the lease: five beats may be lost before another node takes the job
        self.heartbeat_s = heartbeat_s or min(HEARTBEAT_S, getattr(store, "lease_s", 30.0) / 6)
        self.node = f"{socket.gethostname()}-{os.getpid()}"
        self._wake = threading.Condition()
        self._stopping = threading.Event()
        self._threads: list[threading.Thread] = []
        self._grading: dict[str, str] = {}  # worker -> the job it grades
        self._grading_lock = threading.Lock()

    def start(self) -> None:
        """Start the threads (after the store has resumed what a dead server left running)."""
        for n in range(self.count):
            name = f"{self.node}-worker-{n}"
            thread = threading.Thread(target=self._work, args=(name,), name=f"kfgrade-worker-{n}", daemon=True)
            thread.start()
            self._threads.append(thread)
        if self.count and self.store.leases:
            threading.Thread(target=self._heartbeat, name="kfgrade-heartbeat", daemon=True).start()

    def _heartbeat(self) -> None:
        while not self._stopping.wait(self.heartbeat_s):
            with self._grading_lock:
                held = list(self._grading.items())
            for worker, job_id in held:
                try:
                    self.store.renew(job_id, worker)
                except Exception:  # the database away for longer than its retries: the next beat tries again
                    continue

    def notify(self) -> None:
        """A job was queued."""
        with self._wake:
            self._wake.notify()

    def stop(self, wait_s: float) -> None:
        """Take no more jobs; wait up to wait_s for those running (any left are resumed at the next start)."""
        self._stopping.set()
        with self._wake:
            self._wake.notify_all()
        for thread in self._threads:
            thread.join(wait_s / max(1, len(self._threads)))

    def _work(self, name: str) -> None:
        while not self._stopping.is_set():
            try:
                job = self.store.claim(name)
            except Exception:  # the database away for longer than its retries: ask again later
                job = None
            if job is None:
                with self._wake:
                    self._wake.wait(timeout=self.store.poll_s)
                continue
            with self._grading_lock:
                self._grading[name] = job.id
            try:
                report = self._grade(job)
                self.store.finish(job.id, name, to_dict(report, job.lang), html_report.render(report, job.lang))
            except Exception as e:  # not stored: the shared queue's lease runs out and another node takes
                # the job; the SQLite queue resumes it at the next start
                print(f"kfgrade: {name} could not store job {job.id}: {type(e).__name__}: {e}", file=sys.stderr)
            finally:
                with self._grading_lock:
                    self._grading.pop(name, None)

    def _grade(self, job: Claimed) -> Report:
        try:
            return self.grading.grade(job)
        except Exception as e:  # the grader's own failure: the job ends, with a result that says so
            return Report(Status.INTERNAL_ERROR, empty_parts(self.grading.assignment), job.file_name,
                          reason=f"kfgrade failed: {type(e).__name__}: {e}", sandbox=self.grading.sandbox.mode.value)
