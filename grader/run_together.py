"""Every part of a grading from one start of the program: the harness starts once in
the sandbox (the libraries load once, the OSMesa context is made once) and forks a
child for each job (each function part, each playback scenario, the filmstrip's
snapshots), with fresh copies of the program's globals and a run's whole limits.

This is the fast way for a program that works. A job that ran out of time here
would run out of time alone too (it had the same limit, without the program's
start), so it is told here. What failed otherwise (the whole process, or one job)
the pipeline runs again the slow way, each in a process of its own, so that a
failing program is graded, and told, exactly as before."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

from .limits import TOGETHER_MARGIN_S, TOGETHER_RUNS
from .run import (RUN_ENV, Frames, PartRun, RunStatus, Runner, SampleFileError, describe, failed_run,
                  function_input, playback_input, read_frames, read_function_samples)
from .sandbox import Limits, Mount, RunOutcome
from .scenarios import FunctionScenario, PlaybackScenario


@dataclass(frozen=True)
class Together:
    """What the one process settled: the function parts' runs and the playback scenarios'
    (by name) whose job worked or ran out of time; the others are to run alone."""

    functions: dict[str, PartRun]
    playbacks: dict[str, tuple[RunOutcome, Frames | str]]
    job_seconds: dict[str, float] = field(default_factory=dict)  # each job's child, as the harness timed it
    pictures: Path | None = None  # the folder of the filmstrip's snapshots, if that job worked or ran out of time


def _status(text: str) -> dict[int, RunOutcome]:
    """Job index -> how its child ended (stdout and stderr still to be read)."""
    ended = {}
    for line in text.splitlines():
        words = line.split()
        if len(words) == 10 and words[0] == "job" and words[2] == "exit":
            code, sig, late, seconds = int(words[3]), int(words[5]), words[7] == "1", float(words[9])
            ended[int(words[1])] = RunOutcome(-sig if sig else code, late, b"", b"", seconds)
    return ended


def run_together(binary: Path, functions: list[tuple[str, tuple[FunctionScenario, ...]]],
                 playbacks: tuple[PlaybackScenario, ...], workdir: Path, runner: Runner, limits: Limits,
                 parallel: int, pictures: tuple[PlaybackScenario, tuple[int, ...]] | None = None) -> Together | None:
    """Run every job from one start, ``parallel`` children at a time, each within
    ``limits``; None if the process itself failed (at start-up, or killed: it may take
    TOGETHER_RUNS run limits). With ``pictures`` (a scenario and frames), one more job
    takes the filmstrip's snapshots."""
    jobs = [f"functions {part} {part}.in {part}.out" for part, _ in functions]
    for part, scenarios in functions:
        (workdir / f"{part}.in").write_text(function_input(scenarios))
    for sc in playbacks:
        (workdir / f"playback-{sc.name}.in").write_text(playback_input(sc))
        jobs.append(f"playback playback-{sc.name}.in playback-{sc.name}.out")
    if pictures:
        (workdir / "filmstrip.in").write_text(playback_input(*pictures))
        jobs.append("playback filmstrip.in filmstrip.out")
    (workdir / "jobs").write_text("\n".join(jobs) + "\n")
    parallel = max(1, parallel)
    whole = replace(limits, wall_s=math.ceil(TOGETHER_RUNS / parallel) * limits.wall_s + TOGETHER_MARGIN_S)
    argv = [str(binary), "all", "jobs", "status", str(parallel), f"{limits.wall_s:g}"]
    outcome = runner(argv, workdir, whole, RUN_ENV, [Mount(binary), Mount(workdir, writable=True)])
    status = workdir / "status"
    if not outcome.ok or not status.is_file() or not status.read_text(errors="replace").endswith("end\n"):
        return None
    every = _status(status.read_text(errors="replace"))
    # a job is settled if it worked, or ran out of its time (told as alone); its output is its own
    ended = {i: replace(o, stdout=_read(workdir / f"job-{i}.stdout", limits),
                        stderr=_read(workdir / f"job-{i}.stderr", limits))
             for i, o in every.items() if o.ok or o.timed_out}
    names = [f"functions {part}" for part, _ in functions] + [f"playback {sc.name}" for sc in playbacks] + \
        ["filmstrip"] * bool(pictures)
    settled_functions = {}
    for i, (part, scenarios) in enumerate(functions):
        if i in ended and (run := _function_run(ended[i], part, scenarios, workdir, limits)) is not None:
            settled_functions[part] = run
    settled_playbacks = {}
    for i, sc in enumerate(playbacks, start=len(functions)):
        if i in ended and (result := _playback_result(ended[i], sc, workdir, limits)) is not None:
            settled_playbacks[sc.name] = result
    return Together(settled_functions, settled_playbacks,
                    {f"  job: {names[i]}": o.wall_s for i, o in every.items() if i < len(names)},
                    workdir if pictures and len(names) - 1 in ended else None)


def _read(path: Path, limits: Limits) -> bytes:
    try:
        with open(path, "rb") as f:
            return f.read(limits.output_bytes)
    except OSError:
        return b""


def _function_run(outcome: RunOutcome, part: str, scenarios: tuple[FunctionScenario, ...], workdir: Path,
                  limits: Limits) -> PartRun | None:
    """The part's run as run_functions tells it; None if its samples do not read (run it alone)."""
    if outcome.timed_out:
        return failed_run(outcome, describe(outcome, limits))
    try:
        samples = read_function_samples(workdir / f"{part}.out", part, scenarios)
    except SampleFileError:
        return None
    return PartRun(RunStatus.OK, samples=samples, stdout=outcome.stdout, stderr=outcome.stderr)


def _playback_result(outcome: RunOutcome, scenario: PlaybackScenario, workdir: Path,
                     limits: Limits) -> tuple[RunOutcome, Frames | str] | None:
    """The scenario's run as run_playback tells it; None if its frames do not read (run it alone)."""
    if outcome.timed_out:
        return outcome, describe(outcome, limits)
    try:
        return outcome, read_frames(workdir / f"playback-{scenario.name}.out", scenario)
    except SampleFileError:
        return None
