"""The worker pool: a thread a worker, each taking the oldest queued job and handing it
to a grading process of its own (grading_child), which grades it with the very call
`kfgrade grade` makes. The threads claim, renew leases and store results; the Python
of the grading runs in the children, on as many cores as there are workers."""

from __future__ import annotations

import os
import socket
import threading
import time

from .events import log_event
from .grading_child import MAX_ATTEMPTS, ChildDied, Grading, GradingChild
from .jobs import JobStore

__all__ = ["Grading", "MAX_ATTEMPTS", "WorkerPool"]

HEARTBEAT_S = 5.0  # how often the leases of the jobs being graded are renewed (pg_jobs.LEASE_S is 30 s)
RESTART_WAIT_S = 5.0  # a worker whose grading process could not start waits this long to try again
GIVE_BACK_WAIT_S = 10.0  # at a stop, how long the workers of killed gradings get to give their jobs back


class WorkerPool:
    """``count`` threads draining the store's queue until stopped, each grading in a process of
    its own, and a heartbeat that renews the leases of the jobs they grade (the shared
    queue's; the SQLite queue needs none).
    Worker names carry the host and the process, so that they are unique across nodes."""

    def __init__(self, store: JobStore, grading: Grading, count: int, heartbeat_s: float | None = None):
        self.store, self.grading, self.count = store, grading, count
        # a sixth of the lease: five beats may be lost before another node takes the job
        self.heartbeat_s = heartbeat_s or min(HEARTBEAT_S, getattr(store, "lease_s", 30.0) / 6)
        self.node = f"{socket.gethostname()}-{os.getpid()}"
        self._wake = threading.Condition()
        self._stopping = threading.Event()
        self._stopped = threading.Event()  # the stop is over: the heartbeat ends
        self._threads: list[threading.Thread] = []
        self._grading: dict[str, str] = {}  # worker -> the job it grades
        self._children: dict[str, GradingChild] = {}  # worker -> its grading process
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
        # (it beats on while a stop waits for the gradings and their give-backs: the leases must
        # not lapse under a node that still holds its jobs)
        while not self._stopped.wait(self.heartbeat_s):
            with self._grading_lock:
                held = list(self._grading.items())
            for worker, job_id in held:
                try:
                    self.store.renew(job_id, worker)
                except Exception:  # the database away for longer than its retries: the next beat tries again
                    continue

    def running_jobs(self) -> list[str]:
        """The ids of the jobs being graded now."""
        with self._grading_lock:
            return sorted(self._grading.values())

    def alive(self) -> bool:
        """Whether every worker thread still runs (what a node's health check tells)."""
        return bool(self._threads) and all(thread.is_alive() for thread in self._threads)

    def notify(self) -> None:
        """A job was queued."""
        with self._wake:
            self._wake.notify()

    def stop(self, wait_s: float) -> None:
        """Take no more jobs; wait up to wait_s for those running, then stop their grading
        processes (a job so stopped goes back to the queue, or is resumed at the next start)."""
        self._stopping.set()
        with self._wake:
            self._wake.notify_all()
        for thread in self._threads:
            thread.join(wait_s / max(1, len(self._threads)))
        with self._grading_lock:
            children = list(self._children.values())
            still = dict(self._grading)
        if still:
            log_event("stopping", node=self.node, running=len(still), jobs=",".join(sorted(still.values())))
        for child in children:
            child.kill()  # its worker gives its job back and closes it
        # the give-backs reach the store before the caller closes it and the process exits
        deadline = time.monotonic() + GIVE_BACK_WAIT_S
        for thread in self._threads:
            thread.join(max(0.0, deadline - time.monotonic()))
        self._stopped.set()
        if still:
            log_event("stopped", node=self.node)

    def _work(self, name: str) -> None:
        child = self._start_child(name)
        try:
            while not self._stopping.is_set():
                if child is None or child.worn:  # before a claim: a job is never taken without one
                    if child is not None:
                        child.close()
                    child = self._start_child(name)
                    if child is None:
                        self._stopping.wait(RESTART_WAIT_S)
                        continue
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
                if job.taken_from:
                    log_event("taken_over", job=job.id, worker=name, attempt=job.attempts, lease_lapsed_of=job.taken_from)
                else:
                    log_event("claimed", job=job.id, worker=name, attempt=job.attempts)
                try:
                    self._grade_and_store(name, child, job)
                except ChildDied as e:
                    why = "stopping" if self._stopping.is_set() else "grading process ended"
                    log_event("child_died", job=job.id, worker=name, detail=str(e))
                    self._give_back(name, job.id, why)
                    child.close()
                    child = None
                finally:
                    with self._grading_lock:
                        self._grading.pop(name, None)
        finally:
            if child is not None:
                child.close()

    def _start_child(self, name: str) -> GradingChild | None:
        """A new grading process for the worker, or None if none could start (said why)."""
        try:
            child = GradingChild(self.grading)
        except OSError as e:  # out of processes or memory: the worker waits and tries again
            log_event("child_not_started", worker=name, error=str(e), retry_s=RESTART_WAIT_S)
            return None
        with self._grading_lock:
            self._children[name] = child
        return child

    def _grade_and_store(self, name: str, child: GradingChild, job) -> None:
        """Grade the job (in the child: ChildDied if it gave nothing) and store its result."""
        if job.attempts > MAX_ATTEMPTS:  # nothing to grade: say so, here
            result, page = self.grading.result(job)
        else:
            result, page = child.result(job)
        try:
            stored = self.store.finish(job.id, name, result, page)
        except Exception as e:  # not stored: the shared queue's lease runs out and another node takes
            # the job; the SQLite queue resumes it at the next start
            log_event("store_failed", job=job.id, worker=name, error=f"{type(e).__name__}: {e}")
            return
        if stored is False:
            log_event("discarded", job=job.id, worker=name, why="another node took the job after this one's lease ran out")
        else:
            log_event("finished", job=job.id, worker=name, status=result.get("status"), score=result.get("score"))

    def _give_back(self, name: str, job_id: str, why: str) -> None:
        try:
            # a grading its own server stopped did not fail: that attempt is not counted
            given = self.store.release(job_id, name, counts=why != "stopping")
        except Exception as e:  # the store closed, or away: resumed at the next start, or by its lease
            log_event("give_back_failed", job=job_id, worker=name, error=f"{type(e).__name__}: {e}")
            return
        if given is False:
            log_event("give_back_failed", job=job_id, worker=name, error="another node holds it now")
        else:
            log_event("given_back", job=job_id, worker=name, why=why)
