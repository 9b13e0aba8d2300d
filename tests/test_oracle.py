"""The reference proved against an independent oracle (scipy), on every scenario
of the assignment and on random scenarios of several seeds."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from grader import compare, scenarios as sc
from grader.oracle import disagreement, oracle, well_posed_euler
from grader.reference_runs import ReferenceRuns
from grader.rubric import FUNCTION_PARTS, PartRubric, load_assignment
from grader.run import run_playbacks, trusted_runner


def assert_agrees(part: str, scenario: sc.FunctionScenario, got: np.ndarray) -> None:
    said = disagreement(part, scenario, got)
    assert not said, said


@pytest.fixture(scope="module")
def reference_binary(toolchain):
    return toolchain.reference_binary()


@pytest.mark.parametrize("seed", [None, 1, 2, 3])
@pytest.mark.parametrize("part", FUNCTION_PARTS)
def test_reference_matches_scipy(part, seed, toolchain, reference_binary, tmp_path):
    assignment = load_assignment(seed=seed)
    rubric = assignment.part(part)
    run = ReferenceRuns(toolchain, tmp_path).run_part(reference_binary, rubric)
    for scenario, got in zip(rubric.function_scenarios, run.samples["student"]):
        assert_agrees(part, scenario, got)


@pytest.mark.parametrize("part", ["hermite", "bspline", "slerp", "euler"])
def test_reference_matches_scipy_on_every_fixed_scenario(part, toolchain, reference_binary, tmp_path, assignment):
    """Beyond the rubric's choice: each fixed scenario of the right kind."""
    book = sc.load_scenarios(Path(__file__).parent.parent / "grader" / "assignments" / "scenarios.toml")
    kind_of = {"hermite": "pos", "bspline": "pos", "slerp": "ori", "euler": "ori"}[part]
    chosen = tuple(s for s in book.functions.values()
                   if (kind_of == "pos") == any(any(k.pos) for k in s.keys)
                   and (part != "euler" or all(well_posed_euler(k.matrix) for k in s.keys)))
    run = ReferenceRuns(toolchain, tmp_path).run_part(reference_binary, PartRubric(part, 1.0, chosen, ()))
    for scenario, got in zip(chosen, run.samples["student"]):
        assert_agrees(part, scenario, got)


def test_reference_playback_matches_the_contract(assignment, reference_binary, tmp_path):
    """The drawn pose at each frame is the oracle's linear/Euler pose at the contract's time."""
    rubric = assignment.part("playback")
    run = run_playbacks(reference_binary, rubric.playback_scenarios, tmp_path, trusted_runner)
    for scenario, frames in zip(rubric.playback_scenarios, run.frames):
        assert frames is not None and frames.drawn.all()
        times = np.array([k.time for k in scenario.keys])
        queries = []
        for t in scenario.expected_times():
            seg = min(int(np.searchsorted(times, t, side="right")) - 1, len(times) - 2)
            queries.append((seg, (t - times[seg]) / (times[seg + 1] - times[seg])))
        fake = sc.FunctionScenario(scenario.name, "", scenario.keys, tuple(queries))
        pos = oracle("linear", fake)
        rot = compare.as_rotations(oracle("euler", fake))
        assert (compare.position_errors(frames.drawn_pos, pos, 10.0) < 1e-4).all(), scenario.name
        assert (compare.orientation_errors(frames.drawn_rot, rot) < 1e-3).all(), scenario.name
