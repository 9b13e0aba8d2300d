"""The graded methods in motion, for the report's pictures: each function part called
densely (MOTION_SAMPLES a segment) on the keys the program plays, the submission's and
the reference's, so that the pictures show the student's own Hermite, Bézier, B-spline
and slerp, not the program's default linear/Euler playback."""

from __future__ import annotations

import dataclasses
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from .reference_runs import ReferenceRuns
from .result import Trace
from .rubric import FUNCTION_PARTS, POSITION_PARTS, Assignment
from .run import STUDENT, PartRun, RunStatus, run_functions
from .sandbox import Limits, Sandbox
from .scenarios import FunctionScenario, Key
from . import compare

MOTION_SAMPLES = 32  # a segment


def moments(errors: np.ndarray, times: np.ndarray, count: int, least: float = 1e-3) -> list[int]:
    """The ``count`` samples where the error is largest (and more than ``least``: never a moment
    where the two coincide), at least a (2 count)-th of the animation apart: the moments the
    pictures show (the method strips, the filmstrip)."""
    spacing = (times[-1] - times[0]) / (2 * count)
    chosen: list[int] = []
    errors = np.nan_to_num(errors, nan=np.inf)
    for i in np.argsort(-errors, kind="stable"):
        if not errors[i] > least:
            break
        if all(abs(times[i] - times[j]) > spacing for j in chosen):
            chosen.append(int(i))
        if len(chosen) == count:
            break
    return sorted(chosen)


def motion_scenario(keys: tuple[Key, ...]) -> FunctionScenario:
    """The keys, sampled MOTION_SAMPLES times a segment (and the last key)."""
    last = len(keys) - 2
    queries = tuple((seg, i / MOTION_SAMPLES) for seg in range(last + 1)
                    for i in range(MOTION_SAMPLES + (1 if seg == last else 0)))
    return FunctionScenario("motion", "the program's keys, sampled densely for the pictures", keys, queries,
                            public=False)


def motion_parts(assignment: Assignment, keys: tuple[Key, ...]) -> list[tuple[str, FunctionScenario]]:
    """(part, its dense scenario) for every function part: the jobs of the pictures."""
    scenario = motion_scenario(keys)
    return [(p.id, scenario) for p in assignment.parts if p.id in FUNCTION_PARTS]


def traces_of(runs: dict[str, PartRun], assignment: Assignment, keys: tuple[Key, ...],
              references: ReferenceRuns) -> tuple[Trace, ...]:
    """The traces of the parts whose dense run worked, the submission's beside the reference's
    (a part whose run failed has none: its pictures are its diagnosis)."""
    scenario = motion_scenario(keys)
    reference_binary = references.toolchain.reference_binary()
    times = tuple(keys[seg].time + s * (keys[seg + 1].time - keys[seg].time) for seg, s in scenario.queries)
    traces = []
    for part in assignment.parts:
        run = runs.get(part.id)
        if part.id not in FUNCTION_PARTS or run is None or run.status is not RunStatus.OK:
            continue
        dense = dataclasses.replace(part, function_scenarios=(scenario,))
        got, expected = run.samples[STUDENT][0], references.run_part(reference_binary, dense).samples[STUDENT][0]
        if part.id not in POSITION_PARTS:
            got, expected = compare.as_rotations(got), compare.as_rotations(expected)
        traces.append(Trace(part.id, scenario.name, times, got, expected, keys))
    return tuple(traces)


def motion_traces(pool: ThreadPoolExecutor, binary: Path, assignment: Assignment, keys: tuple[Key, ...],
                  references: ReferenceRuns, workdir: Path, sandbox: Sandbox, limits: Limits) -> tuple[Trace, ...]:
    """Every function part's dense samples on ``keys``, each part run in a process of its own:
    where the one start of every part failed (its pictures' jobs are those of the one start)."""
    folder = workdir / "motion"
    folder.mkdir()

    def student(part_id: str, scenario: FunctionScenario) -> PartRun:
        (folder / part_id).mkdir()
        return run_functions(binary, part_id, (scenario,), folder / part_id, sandbox.run, limits=limits)

    runs = {part: pool.submit(student, part, scenario) for part, scenario in motion_parts(assignment, keys)}
    return traces_of({part: run.result() for part, run in runs.items()}, assignment, keys, references)
