"""An independent implementation of the contract's mathematics (CONTRACT.md §1), by scipy:
the model answer is proved against it (tests/test_oracle.py, `kfgrade assignment check`).

Hermite and Bézier are scipy's cubic Hermite spline with the contract's tangents, the
B-spline scipy's BSpline on the clamped control points, slerp scipy's Slerp, Euler scipy's
"YXZ" angles with the yaw difference wrapped into (-pi, pi].
"""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import BSpline, CubicHermiteSpline
from scipy.spatial.transform import Rotation, Slerp

from . import compare, scenarios as sc
from .rubric import POSITION_PARTS

POSITION_TOL = 2e-5  # relative: float32 against float64
ANGLE_TOL = 2e-4  # radians


def velocities(times, pos):
    """The contract's tangents: central differences over the real times, one-sided at the ends."""
    n = len(times)
    return np.array([(pos[min(i + 1, n - 1)] - pos[max(i - 1, 0)]) / (times[min(i + 1, n - 1)] - times[max(i - 1, 0)])
                     for i in range(n)])


def oracle(part: str, scenario: sc.FunctionScenario) -> np.ndarray:
    """The contract's values of a function part at the scenario's queries (rows as the harness gives them)."""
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


def disagreement(part: str, scenario: sc.FunctionScenario, got: np.ndarray) -> str:
    """'' when samples agree with the oracle (float32 against float64), else where and by how much."""
    expected = oracle(part, scenario)
    errors = compare.sample_errors(part, got, expected, scenario.size)
    limit = POSITION_TOL if part in POSITION_PARTS else ANGLE_TOL
    worst = int(np.argmax(errors))
    if errors[worst] <= limit:
        return ""
    seg, s = scenario.queries[worst]
    return f"{part}/{scenario.name} at segment {seg}, s = {s:g}: off by {errors[worst]:.3g} (limit {limit:g})"
