"""Grading in child processes. Each worker of the pool hands its jobs to a process of its
own, started once and kept warm: half of a grading is Python (the comparison, the
pictures, the report), and two gradings in threads of one process take turns at
Python's interpreter lock, so that two workers did little more than one
(`bench/load.py --count 40`, 2 workers on 2 cores: 59-66 a minute as threads, 95-104
as processes).

A child that dies (killed, out of memory) or overruns DEADLINE_S gives its job back
to the queue, as a server that died would: the job's attempts count it, and a job
that took its grader down MAX_ATTEMPTS times is not tried again."""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
from dataclasses import dataclass

from .. import catalogue
from ..build import Toolchain
from ..pipeline import empty_parts, grade_submission
from ..reporters import html_report
from ..reporters.json_report import to_dict
from ..result import Report, Status
from ..rubric import Assignment
from ..sandbox import Sandbox
from .jobs import Claimed

MAX_ATTEMPTS = 3  # a job that took the server (or its grading process) down this often is not tried again
DEADLINE_S = 300.0  # a grading not done by then is stopped: every stage has its own limit, far below this
GRADINGS_PER_CHILD = 250  # a child is replaced after this many gradings, whatever it may have leaked
MAX_RSS_BYTES = 1 << 30  # or as soon as it holds more than this (README, "Sizing": about 75 MB)
# spawn, not fork: the server's threads (the web, the heartbeat, the other workers) may hold
# locks at the moment of a fork, which the child would inherit held
CONTEXT = multiprocessing.get_context("spawn")
PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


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
            reason = catalogue.phrase("not_tried_again", job.lang, attempts=MAX_ATTEMPTS)
            return Report(Status.INTERNAL_ERROR, empty_parts(self.assignment), job.file_name, reason=reason,
                          sandbox=self.sandbox.mode.value)
        try:
            return grade_submission(job.source, assignment=self.assignment, toolchain=self.toolchain,
                                    sandbox=self.sandbox, file_name=job.file_name, lang=job.lang,
                                    jobs=self.jobs_per_submission, size=len(job.source), pictures=True)
        except Exception as e:  # the grader's own failure: the job ends, with a result that says so
            return Report(Status.INTERNAL_ERROR, empty_parts(self.assignment), job.file_name,
                          reason=f"kfgrade failed: {type(e).__name__}: {e}", sandbox=self.sandbox.mode.value)

    def result(self, job: Claimed) -> tuple[dict, str]:
        """The job's JSON result and HTML report."""
        report = self.grade(job)
        return to_dict(report, job.lang), html_report.render(report, job.lang)


class ChildDied(Exception):
    """The grading process exited, was killed or overran before it answered."""


class GradingChild:
    """One process that grades one job at a time for one worker thread."""

    def __init__(self, grading: Grading, max_rss_bytes: int = MAX_RSS_BYTES):
        self._conn, child_end = CONTEXT.Pipe()
        self.process = CONTEXT.Process(target=_serve, args=(child_end, grading, os.getpid()), name="kfgrade-grading",
                                       daemon=True)
        self.process.start()
        child_end.close()
        self.gradings = 0
        self.max_rss_bytes = max_rss_bytes

    def result(self, job: Claimed, deadline_s: float = DEADLINE_S) -> tuple[dict, str]:
        """What Grading.result gives, from the child; ChildDied if it gave nothing."""
        self.gradings += 1
        try:
            self._conn.send(job)
            if self._conn.poll(deadline_s):
                return self._conn.recv()
        except (EOFError, OSError) as e:
            raise ChildDied(f"the grading process {self.process.pid} ended "
                            f"(exit {self.process.exitcode}): {type(e).__name__}") from None
        self.close()
        raise ChildDied(f"the grading process {self.process.pid} gave no result in {deadline_s:.0f} s; stopped")

    @property
    def worn(self) -> bool:
        """Due to be replaced: dead, or after GRADINGS_PER_CHILD gradings, or grown past max_rss_bytes."""
        return (self.gradings >= GRADINGS_PER_CHILD or not self.process.is_alive()
                or self.resident_bytes() > self.max_rss_bytes)

    def resident_bytes(self) -> int:
        """The child's resident memory now (0 if it cannot be read: it has ended)."""
        try:
            with open(f"/proc/{self.process.pid}/status", "rb") as status:
                for line in status:
                    if line.startswith(b"VmRSS:"):
                        return int(line.split()[1]) * 1024
        except (OSError, ValueError, IndexError):
            pass
        return 0

    def kill(self) -> None:
        """Kill the process, whatever it is doing: the worker waiting on it hears it end (from
        another thread: closing the pipe under a waiting poll() would not wake it)."""
        if self.process.is_alive():
            self.process.kill()

    def close(self) -> None:
        """Stop the process and close the pipe (again: nothing). By the worker's thread only."""
        self.kill()
        self._conn.close()
        self.process.join(10)


def _die_with(parent_pid: int) -> None:
    """This process is killed when the thread that started it ends, its node's main process
    killed included (PR_SET_PDEATHSIG: a pipe would only be noticed at the next job); if
    the parent is already gone, now. Its sandboxes die with it (bubblewrap's --die-with-parent)."""
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_PDEATHSIG)")
    if os.getppid() != parent_pid:
        os._exit(1)


def _serve(conn, grading: Grading, parent_pid: int) -> None:
    """The child: grade what comes until the parent closes its end (or dies)."""
    _die_with(parent_pid)
    # A terminal's Ctrl-C or a service manager's SIGTERM reaches the whole process group; the
    # parent decides when a grading stops (it lets those running finish, then kills this).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    _warm()
    while True:
        try:
            job = conn.recv()
        except (EOFError, OSError):
            return
        try:
            conn.send(grading.result(job))
        except (BrokenPipeError, OSError):
            return


def _warm() -> None:
    """Load what the first report draws with, before the first student waits for it."""
    import pygal  # noqa: F401  (the charts' library: 60 ms)

    from ..model_mesh import load_model

    load_model()
