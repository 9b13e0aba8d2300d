"""Grading a whole class: every participant of a Moodle download, in parallel, each
result stored in SQLite the moment it is done, so that an interrupted batch
resumes where it stopped (a submission is graded again only if its content
changed, or with regrade)."""

from __future__ import annotations

import dataclasses
import multiprocessing
import os
import signal
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from .. import catalogue
from ..build import Toolchain
from ..child_processes import die_with
from ..ingest import Submission, decode_source
from ..pipeline import empty_parts, grade_submission
from ..reporters import html_report
from ..reporters.json_report import to_dict
from ..result import Report, Status
from ..rubric import Assignment
from ..sandbox import Sandbox
from . import report_pdf
from .intake import StudentSubmission
from .store import ResultStore, StoredResult, content_hash

def missing_report(student: StudentSubmission, assignment: Assignment, lang: str = "en") -> Report:
    """The result of a participant with nothing to grade (why, in ``lang``: the submission's notes)."""
    reason = catalogue.phrase("list_separator", lang).join(student.notes) or catalogue.batch_word("no_submission_file", lang)
    return Report(Status.REJECTED, empty_parts(assignment), "keyframe_sample.cpp", reason=reason)


class Progress:
    """A progress bar with an ETA on stderr (a line every tenth when stderr is not a terminal)."""

    def __init__(self, total: int, skipped: int, lang: str = "en"):
        self.total, self.done, self.start, self.lang = total, 0, time.monotonic(), lang
        self.tty = sys.stderr.isatty()
        if skipped:
            print(catalogue.batch_word("resuming", lang, count=skipped), file=sys.stderr)

    def step(self) -> None:
        """One more submission done."""
        self.done += 1
        elapsed = time.monotonic() - self.start
        eta = elapsed / self.done * (self.total - self.done)
        bar = "#" * int(30 * self.done / self.total)
        line = f"[{bar:<30}] " + catalogue.batch_word("progress", self.lang, done=self.done, total=self.total,
                                                       elapsed=elapsed, eta=eta)
        if self.tty:
            print("\r" + line, end="" if self.done < self.total else "\n", file=sys.stderr, flush=True)
        elif self.done == self.total or self.done % max(1, self.total // 10) == 0:
            print(line, file=sys.stderr, flush=True)


def grade_student(student: StudentSubmission, assignment: Assignment, toolchain: Toolchain, sandbox: Sandbox,
                  lang: str) -> tuple[dict, str, float]:
    """One participant's result: the contract's JSON, with the report PDF's check added as
    `report_pdf`, the HTML report, and the seconds it took (run in a worker process)."""
    start = time.monotonic()
    drawn = html_report.DrawnWhileFilming(lang, with_viewer=False)  # a class's files: no 3D view each
    if student.source is None:
        report = missing_report(student, assignment, lang)
    else:
        report = grade_submission(student.source, assignment=assignment, toolchain=toolchain, sandbox=sandbox,
                                  file_name=Path(student.chosen).name, lang=lang, jobs=1, pictures=True,
                                  while_filming=drawn)
    result = to_dict(report, lang)
    decoded = decode_source(student.source) if student.source is not None else None
    source = decoded.text if isinstance(decoded, Submission) else None
    result["report_pdf"] = report_pdf.check(student.files, source, assignment.template.read_text(encoding="utf-8"))
    page = drawn.page(report, student=student.name, final=True)
    return result, page, time.monotonic() - start


def run_batch(students: list[StudentSubmission], store: ResultStore, *, assignment: Assignment, toolchain: Toolchain,
              sandbox: Sandbox, jobs: int, lang: str, regrade: bool, config: str) -> int:
    """Grade every participant not yet done; returns how many were graded now. Each of the
    ``jobs`` workers is a process of its own (the comparison, the pictures and the reports
    are Python, which threads would take turns at); results are stored here, as they come."""
    todo = [s for s in students if regrade or not store.is_done(s.participant_id, content_hash(s), config)]
    if not todo:
        return 0
    toolchain.reference_binary()  # build the shared parts once, before the workers race for them
    toolchain.precompiled_header()
    progress = Progress(len(todo), len(students) - len(todo), lang)
    context = multiprocessing.get_context("fork")
    cpus = sorted(os.sched_getaffinity(0))
    # As many workers as cores, or more: each worker on a core of its own (its compiler and
    # runs with it), which saves the scheduler's moving them about; fewer: they float.
    pinned = context.Value("i", 0) if jobs >= len(cpus) else None
    with ProcessPoolExecutor(max_workers=max(1, jobs), mp_context=context, initializer=_pin_worker,
                             initargs=(pinned, cpus, os.getpid())) as pool:
        futures = {pool.submit(grade_student, s, assignment, toolchain, sandbox, lang): s for s in todo}
        try:
            for future in as_completed(futures):
                result, html, seconds = future.result()
                student = futures[future]
                store.save(student, content_hash(student), config, result, html, seconds)
                progress.step()
        except KeyboardInterrupt:  # stop at once: what is not stored yet is graded again next time
            pool.shutdown(wait=False, cancel_futures=True)
            raise
    return len(todo)


def _pin_worker(counter, cpus: list[int], batch_pid: int) -> None:
    """A new worker dies with the batch (killed, the batch leaves no worker waiting for ever),
    leaves Ctrl-C to it (which stops the pool and says how to go on; a worker waiting for its
    next job would print a traceback), and takes the next core, if workers are pinned
    (counter is not None)."""
    die_with(batch_pid)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if counter is None:
        return
    with counter.get_lock():
        n = counter.value
        counter.value += 1
    os.sched_setaffinity(0, {cpus[n % len(cpus)]})


def current_results(store: ResultStore, students: list[StudentSubmission]) -> list[StoredResult]:
    """The stored result of each participant of this download, with this download's name,
    folder and notes (a resumed batch may have stored them from an earlier download)."""
    by_id = {s.participant_id: s for s in students}
    return [dataclasses.replace(r, name=by_id[r.participant_id].name, folder=by_id[r.participant_id].folder,
                                file=by_id[r.participant_id].chosen, notes=by_id[r.participant_id].notes,
                                team=by_id[r.participant_id].team)
            for r in store.results(list(by_id))]
