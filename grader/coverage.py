"""Which regimes an assignment's scenarios reach: the coverage table.

assignments/coverage.toml lists, for each part, the regimes where a mistake can hide
(tiny turns for slerp, yaw at ±180 for Euler, a stall for playback, ...), each with a
test in REGIME_TESTS that looks at one scenario and says whether it is in that regime.
The table maps every regime of a part to the part's scenarios that reach it; a regime
that none reaches is a place where a mistake would go unseen.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from . import geometry
from .rubric import ASSIGNMENTS_DIR, Assignment
from .scenarios import PLAYBACK_MAX_STEP, FunctionScenario, PlaybackScenario

COVERAGE_FILE = ASSIGNMENTS_DIR / "coverage.toml"


@dataclass(frozen=True)
class Regime:
    """A place where a mistake can hide, and the test that finds a scenario in it."""

    id: str
    parts: tuple[str, ...]
    about: str
    test: str
    params: tuple[tuple[str, object], ...]

    def reached_by(self, scenario: FunctionScenario | PlaybackScenario) -> bool:
        """Whether the scenario is in this regime."""
        return bool(REGIME_TESTS[self.test](scenario, **dict(self.params)))


@dataclass(frozen=True)
class PartCoverage:
    """One part's regimes, each with the scenarios that reach it."""

    part: str
    regimes: tuple[tuple[Regime, tuple[str, ...]], ...]

    @property
    def uncovered(self) -> list[Regime]:
        """The regimes no scenario of the part reaches."""
        return [regime for regime, names in self.regimes if not names]


class CoverageError(ValueError):
    """The coverage file is not valid."""


def load_regimes(path: Path = COVERAGE_FILE) -> tuple[Regime, ...]:
    """The regimes of a coverage file."""
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    regimes = []
    for spec in data.get("regime", []):
        spec = dict(spec)
        ident, parts, about, test = (spec.pop(k) for k in ("id", "parts", "about", "test"))
        if test not in REGIME_TESTS:
            raise CoverageError(f"{path}: regime {ident!r} names unknown test {test!r}")
        regimes.append(Regime(ident, tuple(parts), about, test, tuple(sorted(spec.items()))))
    return tuple(regimes)


def coverage(assignment: Assignment, regimes: tuple[Regime, ...] | None = None) -> list[PartCoverage]:
    """For every part with scenarios, its regimes and the scenarios that reach each."""
    regimes = load_regimes() if regimes is None else regimes
    table = []
    for part in assignment.parts:
        scenarios = part.function_scenarios + part.playback_scenarios
        if not scenarios:
            continue
        rows = tuple((r, tuple(sc.name for sc in scenarios if r.reached_by(sc))) for r in regimes if part.id in r.parts)
        table.append(PartCoverage(part.id, rows))
    return table


# ---- the tests: scenario (+ the regime's parameters) -> in the regime?


def _durations(sc: FunctionScenario) -> list[float]:
    return [b.time - a.time for a, b in zip(sc.keys, sc.keys[1:])]


def _queried_inside(sc: FunctionScenario, seg: int) -> bool:
    return any(q_seg == seg and 0 < s < 1 for q_seg, s in sc.queries)


def uneven_times(sc: FunctionScenario) -> bool:
    """The segments do not all last the same time."""
    return len({round(d, 6) for d in _durations(sc)}) > 1


def key_count(sc: FunctionScenario, keys: int) -> bool:
    """Exactly this many keys."""
    return len(sc.keys) == keys


def end_segments(sc: FunctionScenario) -> bool:
    """Four keys or more (first and last segment differ, with one between), sampled inside both ends."""
    n = len(sc.keys)
    return n >= 4 and _queried_inside(sc, 0) and _queried_inside(sc, n - 2)


def repeated_positions(sc: FunctionScenario) -> bool:
    """Two consecutive keys at the same place."""
    return any(a.pos == b.pos for a, b in zip(sc.keys, sc.keys[1:]))


def _turns_deg(sc: FunctionScenario) -> list[float]:
    return [math.degrees(float(geometry.rotation_angle_between(a.matrix, b.matrix)))
            for a, b in zip(sc.keys, sc.keys[1:])]


def turn_between_keys(sc: FunctionScenario, above_deg: float, below_deg: float) -> bool:
    """A segment, sampled inside, whose keys are turned from each other by more than above_deg
    and less than below_deg."""
    return any(above_deg < turn < below_deg and _queried_inside(sc, seg) for seg, turn in enumerate(_turns_deg(sc)))


def negative_dot(sc: FunctionScenario) -> bool:
    """A segment whose keys' quaternions (as quat_cast gives them) have a negative dot product."""
    return any(float(geometry.quat_cast(a.matrix) @ geometry.quat_cast(b.matrix)) < 0
               for a, b in zip(sc.keys, sc.keys[1:]))


def half_turn_key(sc: FunctionScenario) -> bool:
    """A key rotated 175 degrees or more (its quaternion's w near 0)."""
    return any(abs(float(geometry.quat_cast(k.matrix)[0])) < math.cos(math.radians(87.5)) for k in sc.keys)


def _yaws_deg(sc: FunctionScenario) -> list[float]:
    return [math.degrees(geometry.matrix_to_euler(k.matrix)[0]) for k in sc.keys]


def yaw_at_half_turn(sc: FunctionScenario) -> bool:
    """A key at yaw ±180 degrees (to within 0.01)."""
    return any(abs(y) > 179.99 for y in _yaws_deg(sc))


def yaw_step(sc: FunctionScenario, crossing: str, above_deg: float = 0.0) -> bool:
    """Yaw steps between keys as the angles read: 'up' (short way across +180: the step reads
    less than -180), 'down' (more than +180), 'both' (each in one scenario), 'none' (a step of
    more than above_deg that needs no wrap)."""
    yaws = _yaws_deg(sc)
    steps = [b - a for a, b in zip(yaws, yaws[1:])]
    up, down = any(d < -180 for d in steps), any(d > 180 for d in steps)
    if crossing == "up":
        return up
    if crossing == "down":
        return down
    if crossing == "both":
        return up and down
    return any(above_deg < abs(d) < 180 for d in steps)


def steep_pitch(sc: FunctionScenario, above_deg: float) -> bool:
    """A key whose pitch is beyond ±above_deg."""
    return any(abs(math.degrees(geometry.matrix_to_euler(k.matrix)[1])) > above_deg for k in sc.keys)


def clock_steps(sc: PlaybackScenario, above_s: float, below_s: float, count: int = 1, uneven: bool = False) -> bool:
    """At least ``count`` clock steps in a row (one, by default) in (above_s, below_s]; with
    ``uneven``, such steps of at least two sizes."""
    steps = np.array(sc.raw_steps()) if sc.clock_ms else np.zeros(0)
    inside = (steps > above_s) & (steps <= below_s)
    if uneven and len({round(float(x), 6) for x in steps[inside]}) < 2:
        return False
    run = longest = 0
    for flag in inside:
        run = run + 1 if flag else 0
        longest = max(longest, run)
    return longest >= count


def loops(sc: PlaybackScenario) -> bool:
    """The animation time runs past the last key and starts over."""
    times = np.array(sc.expected_times())
    return bool((np.diff(times) < 0).any())


def late_start(sc: PlaybackScenario) -> bool:
    """The clock is past 1 s when main runs, and the first frame is more than a clamp later."""
    return sc.start_ms >= 1000 and bool(sc.clock_ms) and sc.raw_steps()[0] > PLAYBACK_MAX_STEP


REGIME_TESTS: dict[str, Callable[..., bool]] = {
    f.__name__: f for f in (uneven_times, key_count, end_segments, repeated_positions, turn_between_keys,
                            negative_dot, half_turn_key, yaw_at_half_turn, yaw_step, steep_pitch, clock_steps,
                            loops, late_start)
}
