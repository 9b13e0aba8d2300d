"""grade_submission: the one core call. ingest -> build -> run -> compare -> score -> Report."""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Callable

from . import catalogue, compare
from .build import BuildError, Toolchain
from .diagnose_functions import FunctionPartGrader
from .diagnose_playback import PlaybackPartGrader, program_freezes_or_crashes, registered_functions
from .filmstrip import EarlyFilm, LaterFilm, LaterFilms, film_scenario, filmed_methods, filmstrip, frames_where_they_differ, method_keys
from .head_start import HeadStart
from .limits import GradingLimits, probe_again_limits, runs_s
from .motion import motion_parts, motion_traces, traces_of
from .reference_runs import ReferenceRuns
from .result import PartResult, Report, ScoreCap, Status, Trace
from .rubric import FUNCTION_PARTS, POSITION_PARTS, Assignment
from .run import STUDENT, PartRun, RunStatus, combine_playbacks, run_functions, run_playback, run_probe
from .shared_start import SharedStartRun, run_shared_start
from .sandbox import Limits, Sandbox
from .scenarios import PlaybackScenario
from .timings import Timings

PROGRAM_OUTPUT_BYTES = 4096


def empty_parts(assignment: Assignment) -> tuple[PartResult, ...]:
    """Every part at zero: the parts of a result that was not graded."""
    return tuple(PartResult(p.id, 0.0, p.max_score) for p in assignment.parts)


def grade_submission(data: bytes, *, assignment: Assignment, toolchain: Toolchain, sandbox: Sandbox,
                     file_name: str = "keyframe_sample.cpp", lang: str = "en", jobs: int = 2,
                     size: int | None = None, limits: GradingLimits = GradingLimits(),
                     pictures: bool = False, timings: Timings | None = None,
                     head_start: HeadStart | None = None, while_filming: Callable[[Report], None] | None = None,
                     later_films: LaterFilms | None = None) -> Report:
    """Grade one submitted file (its bytes, as submitted; ``size`` if they are only its start).
    With ``pictures``, the report also holds what its pictures are drawn from: the graded
    methods' dense samples (run with the parts, in the one start) and a filmstrip of the
    drawn model (a run of its own, for the methods that went wrong: none when nothing
    did); ``while_filming`` is called with the report before its filmstrip, while the
    program films (a reporter draws its pictures meanwhile); with ``later_films``, the
    filmstrip is not shot: a LaterFilm is added to its films instead, for the caller to
    shoot when the pictures are wanted (and drop). ``timings`` collects where
    the time went; ``head_start`` is this file's build begun earlier (with
    limits.compile), else it begins here."""
    started = head_start or HeadStart(data, toolchain=toolchain, sandbox=sandbox, size=size, limits=limits.compile,
                                      timings=timings)
    with started:
        if started.refused:
            reason = started.refused.reason_ja if lang == "ja" else started.refused.reason_en
            return Report(Status.REJECTED, empty_parts(assignment), file_name, reason=reason,
                          sandbox=sandbox.mode.value)
        try:
            report = _grade_source(started, assignment, toolchain, sandbox, file_name, jobs, limits, pictures, lang,
                                   while_filming, later_films)
        except BuildError as e:
            report = Report(Status.INTERNAL_ERROR, empty_parts(assignment), file_name, reason=str(e))
    return dataclasses.replace(report, sandbox=sandbox.mode.value)


def not_the_assignment(missing: tuple[str, ...], source: str, lang: str) -> str:
    """Why a file whose link lacks the assignment's functions is not graded: which are missing,
    and which of them the file has under that name with other parameters."""
    other = [name for name in missing if re.search(rf"\b{name}\s*\(", source)]
    absent = [name for name in missing if name not in other]
    sentences = []
    if absent:
        sentences.append(catalogue.phrase("not_the_assignment", lang, functions=", ".join(absent)))
    if other:
        sentences.append(catalogue.phrase("other_parameters", lang, functions=", ".join(other)))
    return ("" if lang == "ja" else " ").join(sentences)


def _grade_source(started: HeadStart, assignment: Assignment, toolchain: Toolchain, sandbox: Sandbox,
                  file_name: str, jobs: int, limits: GradingLimits, pictures: bool, lang: str,
                  while_filming: Callable[[Report], None] | None, later_films: LaterFilms | None) -> Report:
    workdir, timings = started.workdir, started.timings
    references = ReferenceRuns(toolchain, workdir / "reference")
    # jobs processes at most at once (--jobs 1: one at a time)
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        reference_future = pool.submit(_timed, timings, "reference", references.run_all, assignment)
        built = started.built()
        if not built.ok:
            reference_future.cancel()
            if built.missing:
                return Report(Status.REJECTED, empty_parts(assignment), file_name,
                              reason=not_the_assignment(built.missing, started.decoded.text, lang))
            return Report(Status.COMPILE_ERROR, empty_parts(assignment), file_name, compiler_output=built.diagnostics)
        runs = workdir / "runs"
        runs.mkdir(mode=0o711)
        playbacks = assignment.part("playback").playback_scenarios
        dense = motion_parts(assignment, playbacks[0].keys) if pictures and playbacks else []
        # the filmstrip's program starts now and waits for what to film (none: it is told to stop)
        early = (EarlyFilm(built.output, film_scenario(playbacks[0].keys), runs, sandbox, toolchain, limits.run,
                           runs_s(limits.run.wall_s, jobs, len(dense)))
                 if dense and later_films is None else None)
        try:
            student = _run_parts(pool, built.output, assignment, runs, sandbox, limits.run, timings, jobs, dense)
            with timings.span("waiting for the reference"):
                reference = reference_future.result()
        except BaseException:
            if early is not None:
                early.cancel()
            raise
    try:
        return _verdict_and_pictures(started, assignment, toolchain, sandbox, file_name, jobs, limits, pictures,
                                     while_filming, later_films, references, built, runs, playbacks, student,
                                     reference, early)
    finally:
        if early is not None and not early.used:
            early.cancel()


def _verdict_and_pictures(started: HeadStart, assignment: Assignment, toolchain: Toolchain, sandbox: Sandbox,
                          file_name: str, jobs: int, limits: GradingLimits, pictures: bool,
                          while_filming: Callable[[Report], None] | None, later_films: LaterFilms | None,
                          references: ReferenceRuns, built, runs: Path, playbacks, student: StudentRuns,
                          reference: dict[str, PartRun], early: EarlyFilm | None) -> Report:
    """The parts graded from their runs; then, if asked, the pictures' numbers and the filmstrip."""
    timings, student_runs = started.timings, student.parts
    parts = []
    with timings.span("compare and diagnose"):
        for part in assignment.parts:
            if part.id in FUNCTION_PARTS:
                grader = FunctionPartGrader(part, student_runs[part.id], reference[part.id], assignment.tolerance)
            else:
                grader = PlaybackPartGrader(part, student_runs[part.id], assignment.tolerance,
                                            registered_functions(started.decoded.text))
            parts.append(grader.grade())
    output = b"".join(run.stdout + run.stderr for run in {id(r): r for r in student_runs.values()}.values())
    report = Report(Status.GRADED, tuple(parts), file_name,
                    program_output=output[:PROGRAM_OUTPUT_BYTES].decode("utf-8", "replace"),
                    traces=_traces(assignment, student_runs, reference), score_cap=score_cap(assignment, parts))
    if not (pictures and playbacks and student.failed_start is None):
        return report
    with timings.span("pictures"):
        keys = playbacks[0].keys
        if student.pictures is not None:  # the one start ran them
            motion = traces_of(student.pictures, assignment, keys, references)
        else:
            with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
                motion = motion_traces(pool, built.output, assignment, keys, references, runs, sandbox, limits.run)
        filmed = filmed_methods(parts)
        report = dataclasses.replace(report, filmed=filmed, motion=motion)
        if not filmed:
            if while_filming:
                while_filming(report)
            return report
        film = film_scenario(keys)
        frames = frames_where_they_differ(film, motion, filmed)
        if later_films is not None:
            later_films.films.append(LaterFilm(built.output, film, method_keys(filmed), frames, sandbox, toolchain,
                                               limits.run, later_films.folder))
            return report
        with ThreadPoolExecutor(max_workers=1) as pool:  # the program films in its sandbox while this thread draws
            if early is not None:
                early.used = True
                strip = pool.submit(early.shoot, method_keys(filmed), frames)
            else:
                strip = pool.submit(filmstrip, built.output, film, runs, sandbox, toolchain, limits.run,
                                    method_keys(filmed), frames)
            if while_filming:
                while_filming(report)
            return dataclasses.replace(report, filmstrip=tuple(strip.result()))


def score_cap(assignment: Assignment, parts: list[PartResult]) -> ScoreCap | None:
    """The lowest cap of the parts whose rubric caps the total when the program stops there
    (score_cap_when_program_stops) and whose run froze or crashed: playback, where the
    program a student runs froze or crashed (program_freezes_or_crashes); a function part,
    where its run did."""
    caps = []
    for rubric, result in zip(assignment.parts, parts):
        if rubric.cap_when_stops is None:
            continue
        stops = any(d.kind in ("crashed", "timeout") if rubric.id in FUNCTION_PARTS else program_freezes_or_crashes(d)
                    for d in result.diagnoses)
        if stops:
            caps.append(ScoreCap(rubric.id, rubric.cap_when_stops))
    return min(caps, key=lambda c: c.cap, default=None)


def _traces(assignment: Assignment, student: dict[str, PartRun], reference: dict[str, PartRun]) -> tuple[Trace, ...]:
    """The samples of every function part that ran, with the reference's, for pictures."""
    traces = []
    for part in assignment.parts:
        run = student[part.id]
        if part.id not in FUNCTION_PARTS or run.status is not RunStatus.OK:
            continue
        for sc, got, expected in zip(part.function_scenarios, run.samples[STUDENT], reference[part.id].samples[STUDENT]):
            times = tuple(sc.keys[seg].time + s * (sc.keys[seg + 1].time - sc.keys[seg].time) for seg, s in sc.queries)
            if part.id not in POSITION_PARTS:
                got, expected = compare.as_rotations(got), compare.as_rotations(expected)
            traces.append(Trace(part.id, sc.name, times, got, expected))
    return tuple(traces)


def _timed(timings: Timings, name: str, fn, *args, **kwargs):
    with timings.span(name):
        return fn(*args, **kwargs)


@dataclass(frozen=True)
class StudentRuns:
    """Every part's run of the submission, and how they came about."""

    parts: dict[str, PartRun]  # part id -> its run
    failed_start: PartRun | None = None  # the program failed before any part: every part is this run
    pictures: dict[str, PartRun] | None = None  # the pictures' dense runs that worked, if the one start ran them


def _run_parts(pool: ThreadPoolExecutor, binary: Path, assignment: Assignment, runs: Path, sandbox: Sandbox,
               limits: Limits, timings: Timings, jobs: int, dense: list | None = None) -> StudentRuns:
    """Every part's run, by an explicit plan:

    1. every part from one start of the program (shared_start.py): what it settles is kept;
    2. if that process failed as a whole, a probe tells whether the program fails at
       start-up: then every part fails the same way (said once a part), and that is all;
       a probe out of time is asked again, longer (probe_again_limits): a busy machine
       costs that time, not every part;
    3. whatever the one start did not settle runs again in a process of its own, each in a
       folder of its own (the only one it can write): so a failing program is graded, and
       told, exactly as it would be alone.

    ``dense`` are the pictures' jobs (motion.motion_parts), run last in the one start: a
    grading without pictures has none, and pays nothing for them."""
    function_parts = [(p.id, p.function_scenarios) for p in assignment.parts if p.id in FUNCTION_PARTS]
    playback_parts = [p for p in assignment.parts if p.id not in FUNCTION_PARTS]
    scenarios = tuple(sc for p in playback_parts for sc in p.playback_scenarios)
    with timings.span("shared start"):
        shared = run_shared_start(binary, function_parts, scenarios, _folder(runs, "shared-start"), sandbox.run, limits,
                                  parallel=jobs, pictures=dense or [])
    if shared is None:
        with timings.span("probe"):
            failed_start = run_probe(binary, _folder(runs, "probe"), sandbox.run, limits)
            if failed_start is not None and failed_start.status is RunStatus.TIMEOUT:
                failed_start = run_probe(binary, _folder(runs, "probe-again"), sandbox.run,
                                         probe_again_limits(limits, jobs))
        if failed_start is not None:
            return StudentRuns({p.id: failed_start for p in assignment.parts}, failed_start)
    ran_pictures = shared is not None and bool(dense)
    shared = shared or SharedStartRun({}, {})
    for job, seconds in shared.job_seconds.items():
        timings.add(job, seconds)
    alone_functions = {part: pool.submit(_timed, timings, f"run {part}", run_functions, binary, part, part_scenarios,
                                         _folder(runs, part), sandbox.run, limits=limits)
                       for part, part_scenarios in function_parts if part not in shared.functions}
    alone_playbacks = {sc.name: pool.submit(_timed, timings, f"run {sc.name}", run_playback, binary, sc,
                                            _folder(runs, f"playback-{sc.name}"), sandbox.run, limits)
                       for sc in scenarios if sc.name not in shared.playbacks}
    parts: dict[str, PartRun] = {}
    for part, _ in function_parts:
        parts[part] = alone_functions[part].result() if part in alone_functions else shared.functions[part]
    for p in playback_parts:
        parts[p.id] = combine_playbacks([alone_playbacks[sc.name].result() if sc.name in alone_playbacks
                                         else shared.playbacks[sc.name] for sc in p.playback_scenarios])
    return StudentRuns(parts, None, shared.pictures if ran_pictures else None)


def _folder(runs: Path, name: str) -> Path:
    folder = runs / name
    folder.mkdir()
    return folder
