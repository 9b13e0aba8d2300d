"""Every part of a grading from one start of the program: the harness starts once in
the sandbox (the libraries load once, the OSMesa context is made once) and forks a
child for each job: the function parts one after another in one child, and a child
for each playback scenario, with fresh copies of the program's globals.

This is the fast way for a program that works. What fails here (the whole process,
or one job) the pipeline runs again the slow way, each in a process of its own, so
that a failing program is graded, and told, exactly as before."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

from .limits import TOGETHER_MARGIN_S
from .run import (RUN_ENV, Frames, PartRun, RunStatus, Runner, SampleFileError, function_input, playback_input,
                  read_frames, read_function_samples)
from .sandbox import Limits, Mount, RunOutcome
from .scenarios import FunctionScenario, PlaybackScenario


@dataclass(frozen=True)
class Together:
    """What the one process gave: the function parts' runs if their job worked, and the
    playback scenarios whose job worked (by name)."""

    functions: dict[str, PartRun] | None
    playbacks: dict[str, tuple[RunOutcome, Frames]]
    job_seconds: dict[str, float] = field(default_factory=dict)  # each job's child, as the harness timed it
    pictures: Path | None = None  # the folder of the filmstrip's snapshots, if that job worked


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
    ``limits``; None if the process itself failed (at start-up, or killed). With
    ``pictures`` (a scenario and frames), one more job takes the filmstrip's snapshots."""
    jobs = [" ".join(["functions"] + [f"{p} {p}.in {p}.out" for p, _ in functions])]
    for part, scenarios in functions:
        (workdir / f"{part}.in").write_text(function_input(scenarios))
    for sc in playbacks:
        (workdir / f"playback-{sc.name}.in").write_text(playback_input(sc))
        jobs.append(f"playback playback-{sc.name}.in playback-{sc.name}.out")
    if pictures:
        (workdir / "filmstrip.in").write_text(playback_input(*pictures))
        jobs.append("playback filmstrip.in filmstrip.out")
    (workdir / "jobs").write_text("\n".join(jobs) + "\n")
    rounds = math.ceil(len(jobs) / max(1, parallel))
    whole = replace(limits, wall_s=rounds * limits.wall_s + TOGETHER_MARGIN_S)
    argv = [str(binary), "all", "jobs", "status", str(max(1, parallel)), f"{limits.wall_s:g}"]
    outcome = runner(argv, workdir, whole, RUN_ENV, [Mount(binary), Mount(workdir, writable=True)])
    status = workdir / "status"
    if not outcome.ok or not status.is_file() or not status.read_text(errors="replace").endswith("end\n"):
        return None
    every = _status(status.read_text(errors="replace"))
    ended = {i: replace(o, stdout=_read(workdir / f"job-{i}.stdout", limits),
                        stderr=_read(workdir / f"job-{i}.stderr", limits)) for i, o in every.items() if o.ok}
    names = ["functions"] + [f"playback {sc.name}" for sc in playbacks] + ["filmstrip"] * bool(pictures)
    return Together(_functions(ended.get(0), functions, workdir),
                    {sc.name: (ended[i], frames) for i, sc in enumerate(playbacks, start=1) if i in ended
                     for frames in [_frames(workdir / f"playback-{sc.name}.out", sc)] if frames is not None},
                    {f"  job: {names[i]}": o.wall_s for i, o in every.items() if i < len(names)},
                    workdir if pictures and len(playbacks) + 1 in ended else None)


def _read(path: Path, limits: Limits) -> bytes:
    try:
        with open(path, "rb") as f:
            return f.read(limits.output_bytes)
    except OSError:
        return b""


def _functions(outcome: RunOutcome | None, functions, workdir: Path) -> dict[str, PartRun] | None:
    if outcome is None:
        return None
    runs = {}
    for n, (part, scenarios) in enumerate(functions):
        try:
            samples = read_function_samples(workdir / f"{part}.out", part, scenarios)
        except SampleFileError:
            return None
        # what the program printed belongs to the one job, told once
        runs[part] = PartRun(RunStatus.OK, samples=samples, stdout=outcome.stdout if n == 0 else b"",
                             stderr=outcome.stderr if n == 0 else b"")
    return runs


def _frames(path: Path, scenario: PlaybackScenario) -> Frames | None:
    try:
        return read_frames(path, scenario)
    except SampleFileError:
        return None
