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

import dataclasses
import multiprocessing
import os
import signal
from collections import OrderedDict
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

from .. import catalogue
from ..build import Toolchain
from ..child_processes import die_with
from ..filmstrip import LaterFilm, LaterFilms
from ..grading_folders import FILMS_PREFIX, LockedFolder
from ..head_start import grading_parent
from ..pipeline import empty_parts, grade_submission
from ..reporters import html_report
from ..reporters.json_report import to_dict
from ..result import Report, Status
from ..rubric import Assignment
from ..sandbox import Sandbox
from .jobs import Claimed

MAX_ATTEMPTS = 3  # a job that took the server (or its grading process) down this often is not tried again
DEADLINE_S = 300.0  # a grading not done by then is stopped: every stage has its own limit, far below this
HELD_PICTURES = 24  # graded jobs whose pictures a grading process keeps what they need for, at most
GRADINGS_PER_CHILD = 250  # a child is replaced after this many gradings, whatever it may have leaked
MAX_RSS_BYTES = 1 << 30  # or as soon as it holds more than this (README, "Sizing": about 75 MB)
# spawn, not fork: the server's threads (the web, the heartbeat, the other workers) may hold
# locks at the moment of a fork, which the child would inherit held
CONTEXT = multiprocessing.get_context("spawn")


@dataclass(frozen=True)
class Graded:
    """What a grading gives the worker: the contract's JSON result, the HTML page, and whether
    its pictures are still to draw (the page then says so, and its grading process holds what
    they need until they are wanted)."""

    result: dict
    page: str
    pictures_later: bool = False


@dataclass
class HeldPictures:
    """A graded job's pictures to draw: its report (with the dense samples) and its filmstrip to shoot."""

    report: Report
    lang: str
    film: LaterFilm | None


@dataclass(frozen=True)
class Grading:
    """What every job is graded with."""

    assignment: Assignment
    toolchain: Toolchain
    sandbox: Sandbox
    jobs_per_submission: int = 1
    held_pictures: int = HELD_PICTURES  # graded jobs whose pictures a grading process holds, at most

    def grade(self, job: Claimed, later_films: LaterFilms | None = None) -> Report:
        """The report of one job, as `kfgrade grade` would make it (and its pictures; with
        ``later_films``, its filmstrip is left there to shoot)."""
        if job.attempts > MAX_ATTEMPTS:
            reason = catalogue.phrase("not_tried_again", job.lang, attempts=MAX_ATTEMPTS)
            return Report(Status.INTERNAL_ERROR, empty_parts(self.assignment), job.file_name, reason=reason,
                          sandbox=self.sandbox.mode.value)
        try:
            return grade_submission(job.source, assignment=self.assignment, toolchain=self.toolchain,
                                    sandbox=self.sandbox, file_name=job.file_name, lang=job.lang,
                                    jobs=self.jobs_per_submission, size=len(job.source), pictures=True,
                                    later_films=later_films)
        except Exception as e:  # the grader's own failure: the job ends, with a result that says so
            return Report(Status.INTERNAL_ERROR, empty_parts(self.assignment), job.file_name,
                          reason=f"kfgrade failed: {type(e).__name__}: {e}", sandbox=self.sandbox.mode.value)

    def result(self, job: Claimed) -> Graded:
        """The job's JSON result and its whole HTML report, pictures and all."""
        report = self.grade(job)
        return Graded(to_dict(report, job.lang), html_report.render(report, job.lang))

    def verdict(self, job: Claimed, films_folder: str) -> tuple[Graded, HeldPictures | None]:
        """The job's JSON result and a page of its verdict, at once; what its pictures need, if
        it has any to draw (a part that went wrong, a filmstrip), for draw() when wanted."""
        later = LaterFilms(films_folder)
        report = self.grade(job, later)
        film = later.films[0] if later.films else None
        if not html_report.has_pictures(report):
            if film is not None:
                film.drop()
            return Graded(to_dict(report, job.lang), html_report.render(report, job.lang)), None
        return (Graded(to_dict(report, job.lang), html_report.render(report, job.lang, pictures_later=True), True),
                HeldPictures(report, job.lang, film))


def draw(held: HeldPictures) -> str:
    """The whole page of a held job: its filmstrip shot while its other pictures are drawn."""
    try:
        if held.film is None:
            return html_report.render(held.report, held.lang)
        drawn = html_report.DrawnWhileFilming(held.lang)
        with ThreadPoolExecutor(max_workers=1) as pool:
            shot = pool.submit(held.film.shoot)
            drawn(held.report)
            report = dataclasses.replace(held.report, filmstrip=shot.result())
        return drawn.page(report)
    finally:
        if held.film is not None:
            held.film.drop()


class ChildDied(Exception):
    """The grading process exited, was killed or overran before it answered."""


class GradingChild:
    """One process that grades one job at a time for one worker thread, and holds what the
    pictures of its last Grading.held_pictures graded jobs need (their reports, and their programs in
    a folder of this child's, removed with it) until they are drawn or dropped."""

    def __init__(self, grading: Grading, max_rss_bytes: int = MAX_RSS_BYTES):
        # 0711: the sandbox's uids pass through to the programs
        self._films = LockedFolder(FILMS_PREFIX, grading_parent(grading.sandbox), mode=0o711)
        self.films_folder = self._films.name
        self._conn, child_end = CONTEXT.Pipe()
        self.process = CONTEXT.Process(target=_serve, args=(child_end, grading, os.getpid(), self.films_folder),
                                       name="kfgrade-grading", daemon=True)
        try:
            self.process.start()
        except BaseException:
            self._films.cleanup()
            raise
        child_end.close()
        self.gradings = 0
        self.max_rss_bytes = max_rss_bytes

    def _ask(self, request: tuple, deadline_s: float):
        try:
            self._conn.send(request)
            if self._conn.poll(deadline_s):
                return self._conn.recv()
        except (EOFError, OSError) as e:
            raise ChildDied(f"the grading process {self.process.pid} ended "
                            f"(exit {self.process.exitcode}): {type(e).__name__}") from None
        self.close()
        raise ChildDied(f"the grading process {self.process.pid} gave no result in {deadline_s:.0f} s; stopped")

    def result(self, job: Claimed, deadline_s: float = DEADLINE_S) -> tuple[Graded, list[str]]:
        """What Grading.verdict gives, from the child (the job's pictures held, if it has any),
        and the jobs whose held pictures it dropped to make room; ChildDied if it gave nothing."""
        self.gradings += 1
        return self._ask(("grade", job), deadline_s)

    def draw(self, job_id: str, deadline_s: float = DEADLINE_S) -> str | None:
        """The whole page of a job whose pictures the child holds (then no more); None if it does not."""
        return self._ask(("draw", job_id), deadline_s)

    def regrade(self, job: Claimed, result: dict, deadline_s: float = DEADLINE_S) -> str | None:
        """The whole page of a job whose pictures no child holds (its node died, or they were
        dropped): graded again, pictures and all; None if the verdict is not ``result``'s."""
        self.gradings += 1
        return self._ask(("regrade", (job, result)), deadline_s)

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
        """Stop the process, close the pipe, remove its programs (again: nothing). By the worker's thread only."""
        self.kill()
        self._conn.close()
        self.process.join(10)
        self._films.cleanup()


def _serve(conn, grading: Grading, parent_pid: int, films_folder: str) -> None:
    """The child: grade what comes, and draw what is asked, until the parent closes its end (or dies)."""
    die_with(parent_pid)
    # A terminal's Ctrl-C or a service manager's SIGTERM reaches the whole process group; the
    # parent decides when a grading stops (it lets those running finish, then kills this).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    _warm()
    held: OrderedDict[str, HeldPictures] = OrderedDict()
    while True:
        try:
            kind, what = conn.recv()
        except (EOFError, OSError):
            return
        try:
            conn.send(_answer(kind, what, grading, held, films_folder))
        except (BrokenPipeError, OSError):
            return


def _answer(kind: str, what, grading: Grading, held: "OrderedDict[str, HeldPictures]", films_folder: str):
    if kind == "grade":
        graded, pictures = grading.verdict(what, films_folder)
        dropped = []
        if pictures is not None:
            held[what.id] = pictures
            while len(held) > grading.held_pictures:
                job_id, oldest = held.popitem(last=False)
                if oldest.film is not None:
                    oldest.film.drop()
                dropped.append(job_id)
        return graded, dropped
    if kind == "draw":
        pictures = held.pop(what, None)
        return None if pictures is None else _drawn_or_none(pictures)
    if kind == "regrade":
        job, result = what
        again = grading.result(job)
        same = _verdict(again.result) == _verdict(result)
        return again.page if same else None
    raise ValueError(f"no such request: {kind}")


def _verdict(result: dict) -> tuple:
    """What a grading decided: its status, total and each part's points."""
    return result.get("status"), result.get("score"), [(p.get("id"), p.get("score")) for p in result.get("parts", [])]


def _drawn_or_none(pictures: HeldPictures) -> str | None:
    try:
        return draw(pictures)
    except Exception:  # the pictures' own failure: the page of the verdict stays
        return None


def _warm() -> None:
    """Load what the first report draws with, before the first student waits for it."""
    from ..model_mesh import load_model
    from ..reporters import plots, viewer  # noqa: F401

    viewer.bundle()

    load_model()
