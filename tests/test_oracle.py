"""The reference proved against an independent oracle (scipy), on every scenario
of the assignment and on random scenarios of several seeds."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import BSpline, CubicHermiteSpline
from scipy.spatial.transform import Rotation, Slerp

from grader import compare, scenarios as sc
from grader.reference_runs import ReferenceRuns
from grader.rubric import FUNCTION_PARTS, PartRubric, load_assignment
from grader.run import run_playbacks, trusted_runner

POSITION_TOL = 2e-5  # relative: float32 against float64
ANGLE_TOL = 2e-4  # radians


def velocities(times, pos):
    n = len(times)
    return np.array([(pos[min(i + 1, n - 1)] - pos[max(i - 1, 0)]) / (times[min(i + 1, n - 1)] - times[max(i - 1, 0)])
                     for i in range(n)])


def oracle(part: str, scenario: sc.FunctionScenario) -> np.ndarray:
    times = np.array([k.time for k in scenario.keys])
    pos = np.array([k.pos for k in scenario.keys])
    mats = [k.matrix for k in scenario.keys]
    rows = []
    for seg, s in scenario.queries:
        t = times[seg] + s * (times[seg + 1] - times[seg])
        if part == "linear":
            rows.append([np.interp(t, times, pos[:, d]) for d in range(3)])
        elif part in ("hermite", "bezier"):  # the same curve, the lecture's point
            rows.append(CubicHermiteSpline(times, pos, velocities(times, pos))(t))
        elif part == "bspline":
            control = np.vstack([pos[:1], pos, pos[-1:]])  # c_{-1} .. c_n, clamped
            spline = BSpline(np.arange(len(control) + 4, dtype=float), control, 3)
            rows.append(spline(seg + 3 + s))
        elif part == "slerp":
            r = Slerp([0.0, 1.0], Rotation.from_matrix([mats[seg], mats[seg + 1]]))(s)
            rows.append(r.as_matrix().T.reshape(9))
        else:
            a = Rotation.from_matrix(mats[seg]).as_euler("YXZ")
            b = Rotation.from_matrix(mats[seg + 1]).as_euler("YXZ")
            d = b - a
            d[0] = (d[0] + math.pi) % (2 * math.pi) - math.pi
            if d[0] == -math.pi:
                d[0] = math.pi
            rows.append(Rotation.from_euler("YXZ", a + s * d).as_matrix().T.reshape(9))
    return np.array(rows)


def well_posed_euler(m: np.ndarray) -> bool:
    """Away from gimbal lock and from roll = 180, where a float's last bit flips the angles."""
    yaw, pitch, roll = Rotation.from_matrix(m).as_euler("YXZ")
    return abs(pitch) < math.radians(80) and abs(roll) < math.radians(170)


def assert_agrees(part: str, scenario: sc.FunctionScenario, got: np.ndarray) -> None:
    expected = oracle(part, scenario)
    errors = compare.sample_errors(part, got, expected, scenario.size)
    limit = POSITION_TOL if part in ("linear", "hermite", "bezier", "bspline") else ANGLE_TOL
    worst = int(np.argmax(errors))
    assert errors.max() <= limit, f"{part}/{scenario.name} query {scenario.queries[worst]}: {errors[worst]:.3g}"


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
