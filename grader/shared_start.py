"""Every part of a grading from one start of the program: the harness starts once in
the sandbox (the libraries load once, the OSMesa context is made once) and forks a
child for each job (each function part, each playback scenario), with fresh copies of the program's globals and a run's whole limits.

This is the fast way for a program that works. A job that ran out of time here
would run out of time alone too (it had the same limit, without the program's
start), so it is told here. What failed otherwise (the whole process, or one job)
the pipeline runs again the slow way, each in a process of its own, so that a
failing program is graded, and told, exactly as before."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from .channels import Channel, ChannelOverflow, Channels
from .limits import SHARED_START_MARGIN_S, SHARED_START_RUNS
from .run import (PROGRESS_BYTES, RUN_ENV, PartRun, RunStatus, Runner, SampleFileError, ScenarioRun, describe, failed_run,
                  frame_bound, function_input, out_of_time, playback_input, read_frames,
                  read_function_samples, sample_bound, stuck_in)
from .sandbox import Limits, Mount, RunOutcome
from .scenarios import FunctionScenario, PlaybackScenario

STATUS_VERSION = 1
STATUS_HEAD = re.compile(r"kfgrade-status (\d+) (\d+)")
STATUS_JOB = re.compile(r"job (\d+) (?:unstarted|exit (-?\d+) signal (\d+) timeout ([01]) seconds (\d+(?:\.\d+)?))")


@dataclass(frozen=True)
class SharedStartRun:
    """What the one process settled: the function parts' runs and the playback scenarios'
    (by name) whose job worked or ran out of time; the others are to run alone."""

    functions: dict[str, PartRun]
    playbacks: dict[str, ScenarioRun]
    job_seconds: dict[str, float] = field(default_factory=dict)  # each job's child, as the harness timed it
    pictures: dict[str, PartRun] = field(default_factory=dict)  # the pictures' dense samples that worked, by part


class StatusRecordError(ValueError):
    """The status record is not what the harness writes."""


def parse_status(text: str, jobs: int) -> dict[int, RunOutcome]:
    """Job index -> how its child ended (its output still to be read), from the status
    record; StatusRecordError on any deviation (a wrong version, a line out of place, a
    job told twice or unknown, no end): the record comes from a process the submission shares."""
    lines = text.split("\n")
    head = STATUS_HEAD.fullmatch(lines[0])
    if not head or int(head[1]) != STATUS_VERSION or int(head[2]) != jobs:
        raise StatusRecordError("not a status record of this version and job count")
    if lines[-2:] != ["end", ""]:
        raise StatusRecordError("the status record has no end")
    ended: dict[int, RunOutcome] = {}
    seen = set()
    for line in lines[1:-2]:
        m = STATUS_JOB.fullmatch(line)
        if not m or int(m[1]) >= jobs or int(m[1]) in seen:
            raise StatusRecordError("a malformed status line")
        seen.add(int(m[1]))
        if m[2] is not None:
            code, sig, late = int(m[2]), int(m[3]), m[4] == "1"
            ended[int(m[1])] = RunOutcome(-sig if sig else code, late, b"", b"", float(m[5]))
    return ended


@dataclass(frozen=True)
class _Job:
    """One job of the one start: its line of the spec and the channels it writes."""

    name: str
    out: Channel
    stdout: Channel
    stderr: Channel
    progress: Channel | None = None  # a playback's: the program's function running (run.stuck_in)


def run_shared_start(binary: Path, functions: list[tuple[str, tuple[FunctionScenario, ...]]],
                 playbacks: tuple[PlaybackScenario, ...], workdir: Path, runner: Runner, limits: Limits,
                 parallel: int, pictures: list[tuple[str, FunctionScenario]] = ()) -> SharedStartRun | None:
    """Run every job from one start, ``parallel`` children at a time, each within
    ``limits``; None if the process itself failed (at start-up, or killed: it may take
    SHARED_START_RUNS run limits, and a run limit more for every ``parallel`` of the
    ``pictures`` jobs). ``workdir`` is a folder the grader has just made.

    ``pictures`` are (part, scenario) jobs whose samples only the report's pictures use
    (motion.py): the harness starts them once every graded job has ended, and none for a
    part whose graded job failed or ran out of time; what they do (a crash, a time-out) is
    never part of the grading: a part whose job failed has no pictures."""
    with Channels() as channels:
        jobs, spec = [], []

        def job(name: str, out_bound: int, line: str, playback: bool = False) -> _Job:
            j = _Job(name, channels.open(out_bound), channels.open(limits.output_bytes),
                     channels.open(limits.output_bytes), channels.open(PROGRESS_BYTES) if playback else None)
            jobs.append(j)
            pictures_fd = ["-1"] if playback else []  # the filmstrip is drawn after the verdict (filmstrip.py)
            spec.append(" ".join([line, str(j.out.fd), *pictures_fd, str(j.stdout.fd), str(j.stderr.fd)]))
            return j

        for part, scenarios in functions:
            (workdir / f"{part}.in").write_text(function_input(scenarios))
            job(f"functions {part}", sample_bound(part, scenarios), f"functions {part} {part}.in")
        for sc in playbacks:
            j = job(f"playback {sc.name}", frame_bound(sc), f"playback playback-{sc.name}.in", playback=True)
            (workdir / f"playback-{sc.name}.in").write_text(playback_input(sc, progress_fd=j.progress.fd))
        for part, scenario in pictures:
            (workdir / f"pictures-{part}.in").write_text(function_input((scenario,)))
            job(f"pictures {part}", sample_bound(part, (scenario,)), f"pictures {part} pictures-{part}.in")
        (workdir / "jobs").write_text("\n".join(spec) + "\n")
        status = channels.open(64 + 96 * len(jobs))
        parallel = max(1, parallel)
        runs = math.ceil(SHARED_START_RUNS / parallel) + math.ceil(len(pictures) / parallel)
        whole = replace(limits, wall_s=runs * limits.wall_s + SHARED_START_MARGIN_S,
                        open_files=limits.open_files + len(channels.fds))
        argv = [str(binary), "all", "jobs", str(status.fd), str(parallel), f"{limits.wall_s:g}"]
        outcome = runner(argv, workdir, whole, RUN_ENV, [Mount(binary), Mount(workdir, scratch=True)], channels.fds)
        if not outcome.ok:
            return None
        try:
            every = parse_status(status.text(), len(jobs))
        except (StatusRecordError, ChannelOverflow):
            return None
        # a job is settled if it worked, or ran out of its time (told as alone); its output is its own
        ended = {i: replace(o, stdout=jobs[i].stdout.head(), stderr=jobs[i].stderr.head())
                 for i, o in every.items() if o.ok or out_of_time(o)}
        settled_functions = {}
        for i, (part, scenarios) in enumerate(functions):
            if i in ended and (run := _function_run(ended[i], part, scenarios, jobs[i].out, limits)) is not None:
                settled_functions[part] = run
        settled_playbacks = {}
        for i, sc in enumerate(playbacks, start=len(functions)):
            if i in ended and (result := _playback_result(ended[i], sc, jobs[i], limits)) is not None:
                settled_playbacks[sc.name] = result
        drawn = {}
        for i, (part, scenario) in enumerate(pictures, start=len(functions) + len(playbacks)):
            if i in every and every[i].ok and (run := _function_run(ended[i], part, (scenario,), jobs[i].out,
                                                                    limits)) is not None:
                drawn[part] = run
        return SharedStartRun(settled_functions, settled_playbacks,
                              {f"  job: {jobs[i].name}": o.wall_s for i, o in every.items()}, drawn)


def _function_run(outcome: RunOutcome, part: str, scenarios: tuple[FunctionScenario, ...], out: Channel,
                  limits: Limits) -> PartRun | None:
    """The part's run as run_functions tells it; None if its samples do not read (run it alone)."""
    if out_of_time(outcome):
        return failed_run(outcome, describe(outcome, limits))
    try:
        text, samples = read_function_samples(out, part, scenarios)
    except SampleFileError:
        return None
    return PartRun(RunStatus.OK, samples=samples, stdout=outcome.stdout, stderr=outcome.stderr, sample_text=text)


def _playback_result(outcome: RunOutcome, scenario: PlaybackScenario, job: _Job,
                     limits: Limits) -> ScenarioRun | None:
    """The scenario's run as run_playback tells it; None if its frames do not read (run it alone)."""
    if out_of_time(outcome):
        return ScenarioRun(outcome, None, describe(outcome, limits), stuck_in=stuck_in(job.progress, outcome))
    try:
        return ScenarioRun(outcome, read_frames(job.out, scenario))
    except SampleFileError:
        return None
