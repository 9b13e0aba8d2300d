"""The worker pool: a thread a worker, each taking the oldest queued job and handing it
to a grading process of its own (grading_child), which grades it with the very call
`kfgrade grade` makes. The threads claim, renew leases and store results; the Python
of the grading runs in the children, on as many cores as there are workers.

The verdict comes first: a job is done, with a page of its verdict, as soon as it is
graded; its pictures (the filmstrip's run, the drawing) are drawn after, by the grading
process that holds what they need, when the report is opened (before that worker takes
another job) or, with nothing to grade, in the background. A report opened whose
pictures no worker holds (its node died, its process was replaced) is graded again,
pictures and all, by an idle worker."""

from __future__ import annotations

import os
import socket
import threading
import time

from ..grading_folders import FolderSweeper, Swept
from ..reporters import html_report
from .events import log_event
from .grading_child import MAX_ATTEMPTS, ChildDied, Grading, GradingChild
from .jobs import JobStore, Pictures

__all__ = ["Grading", "MAX_ATTEMPTS", "WorkerPool"]

HEARTBEAT_S = 5.0  # how often the leases of the jobs being graded are renewed (pg_jobs.LEASE_S is 30 s)
RESTART_WAIT_S = 5.0  # a worker whose grading process could not start waits this long to try again
GIVE_BACK_WAIT_S = 10.0  # at a stop, how long the workers of killed gradings get to give their jobs back


class WorkerPool:
    """``count`` threads draining the store's queue until stopped, each grading in a process of
    its own, and a heartbeat that renews the leases of the jobs they grade (the shared
    queue's; the SQLite queue needs none).
    Worker names carry the host and the process, so that they are unique across nodes."""

    def __init__(self, store: JobStore, grading: Grading, count: int, heartbeat_s: float | None = None,
                 background_pictures: bool = True):
        self.store, self.grading, self.count = store, grading, count
        self.background_pictures = background_pictures  # draw held pictures when idle, not only when wanted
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
        self._sweeper: FolderSweeper | None = None

    def start(self) -> None:
        """Start the threads (after the store has resumed what a dead server left running), and,
        for a shared queue, the listener that wakes them when any front end queues work. First the
        sweeper of the folders gradings killed before they ended left behind (grading_folders:
        at once, after a grading process dies, and every few minutes)."""
        if self.count:
            self._sweeper = FolderSweeper(self._said_swept).start()
        if self.count and hasattr(self.store, "listen"):
            threading.Thread(target=self.store.listen, args=(self.notify, self._stopped), name="kfgrade-listener",
                             daemon=True).start()
        for n in range(self.count):
            name = f"{self.node}-worker-{n}"
            thread = threading.Thread(target=self._work, args=(name,), name=f"kfgrade-worker-{n}", daemon=True)
            thread.start()
            self._threads.append(thread)
        if self.count and self.store.leases:
            threading.Thread(target=self._heartbeat, name="kfgrade-heartbeat", daemon=True).start()

    def _sweep_soon(self) -> None:
        """A grading process died: the folder of the grading it was doing is left behind."""
        if self._sweeper is not None:
            self._sweeper.now()

    def _said_swept(self, swept: Swept) -> None:
        log_event("swept_left_folders", node=self.node, folders=swept.folders, mib=f"{swept.bytes / 2**20:.1f}",
                  kept=swept.kept or None, where=":".join(swept.parents))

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
        """A job was queued, or a report's pictures are wanted (every worker looks: the one that
        holds them draws them)."""
        with self._wake:
            self._wake.notify_all()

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
        if self._sweeper is not None:
            self._sweeper.stop(wait_s=1.0)
        if still:
            log_event("stopped", node=self.node)

    def _work(self, name: str) -> None:
        """Until stopped: the pictures someone wants that this worker's grading process holds,
        then the oldest queued job; with no job, the pictures of reports opened whose holder
        is gone (graded again), then those it holds, in the background."""
        child = self._start_child(name)
        held: list[str] = []  # the jobs whose pictures the grading process holds, oldest first
        try:
            while not self._stopping.is_set():
                if child is None or child.worn:  # before a claim: a job is never taken without one
                    if child is not None:
                        child.close()
                        self._forget(name, held)
                    child = self._start_child(name)
                    if child is None:
                        self._stopping.wait(RESTART_WAIT_S)
                        continue
                try:
                    wanted = [i for i in self.store.wanted_pictures(name) if i in held] if held else []
                    job = None if wanted else self.store.claim(name)
                except Exception:  # the database away for longer than its retries: ask again later
                    wanted, job = [], None
                if wanted or job is None:
                    try:
                        drew = self._draw(name, child, held, wanted)
                    except ChildDied as e:
                        log_event("child_died", worker=name, detail=str(e))
                        child.close()
                        self._sweep_soon()
                        child = None
                        self._forget(name, held)
                        continue
                    if not drew:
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
                    self._grade_and_store(name, child, job, held)
                except ChildDied as e:
                    why = "stopping" if self._stopping.is_set() else "grading process ended"
                    log_event("child_died", job=job.id, worker=name, detail=str(e))
                    self._give_back(name, job.id, why)
                    child.close()
                    self._sweep_soon()
                    child = None
                    self._forget(name, held)
                finally:
                    with self._grading_lock:
                        self._grading.pop(name, None)
        finally:
            if child is not None:
                child.close()
                self._forget(name, held)

    def _forget(self, name: str, held: list[str]) -> None:
        """The grading process holds these jobs' pictures no more (it ended, or dropped them to
        make room): any worker may draw them. Empties ``held``."""
        try:
            self.store.drop_pictures(list(held), name)
        except Exception as e:  # left to ORPHAN_PATIENCE_S: their holder no longer draws them
            log_event("store_failed", worker=name, error=f"{type(e).__name__}: {e}")
        held.clear()

    def _draw(self, name: str, child: GradingChild, held: list[str], wanted: list[str]) -> bool:
        """Draw one report's pictures: a wanted one this worker holds, else (idle) a wanted one
        no worker holds, graded again, else one it holds. False if there was none."""
        if wanted:
            job_id, how = wanted[0], "wanted"
        else:
            try:
                orphan = self.store.claim_orphan_pictures(name)
            except Exception:
                orphan = None
            if orphan is not None:
                job, result = orphan
                page = child.regrade(job, result)
                self._store_pictures(name, job.id, page, job.lang, "graded again")
                return True
            if not held or not self.background_pictures:
                return False
            job_id, how = held[0], "background"
        held.remove(job_id)
        page = child.draw(job_id)
        self._store_pictures(name, job_id, page, None, how)
        return True

    def _store_pictures(self, name: str, job_id: str, page: str | None, lang: str | None, how: str) -> None:
        try:
            if page is not None:
                stored = self.store.pictures_drawn(job_id, page)
            else:  # not drawn: the verdict's page stops saying they are coming, in the student's language
                verdict_page = self.store.report_html(job_id) or ""
                lang = lang or getattr(self.store.get(job_id), "lang", "en")
                stored = self.store.pictures_drawn(job_id, html_report.without_pictures_to_come(verdict_page, lang),
                                                   Pictures.NOTHING)
        except Exception as e:
            log_event("store_failed", job=job_id, worker=name, error=f"{type(e).__name__}: {e}")
            return
        log_event("pictures_drawn" if page is not None else "pictures_failed", job=job_id, worker=name, how=how,
                  stored=stored)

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

    def _grade_and_store(self, name: str, child: GradingChild, job, held: list[str]) -> None:
        """Grade the job (in the child: ChildDied if it gave nothing) and store its result; the
        child holds its pictures, if it has any to draw."""
        if job.attempts > MAX_ATTEMPTS:  # nothing to grade: say so, here
            graded, dropped = self.grading.result(job), []
        else:
            graded, dropped = child.result(job)
        if dropped:
            held[:] = [i for i in held if i not in dropped]
            self._forget(name, list(dropped))
        result, page = graded.result, graded.page
        if graded.pictures_later:
            held.append(job.id)
        try:
            stored = self.store.finish(job.id, name, result, page, pictures_later=graded.pictures_later)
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
