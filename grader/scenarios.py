"""Scenarios: the keyframe sets and sample times a submission is run on.

Fixed, public scenarios come from assignments/scenarios.toml; a seeded random set
is generated at grading time, so that no submission can hard-code answers.
Key values are rounded to float32 here, once, so that the student's code and the
reference see exactly the same numbers.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import geometry

PLAYBACK_MAX_STEP = 0.1  # seconds: the clamp of CONTRACT.md


@dataclass(frozen=True)
class Key:
    """One keyframe, as float32-exact Python floats."""

    time: float
    pos: tuple[float, float, float]
    ori: tuple[float, ...]  # nine numbers, GLM column-major

    @property
    def matrix(self) -> np.ndarray:
        """The orientation as a [row, col] matrix."""
        return geometry.from_glm(self.ori)


def keys_extent(keys: tuple[Key, ...]) -> float:
    """The scale that position errors are measured against: the keys' extent, at least 1."""
    pos = np.array([k.pos for k in keys])
    return max(1.0, float(np.linalg.norm(pos.max(axis=0) - pos.min(axis=0))))


@dataclass(frozen=True)
class FunctionScenario:
    """A keyframe set and the (segment, s) pairs at which a function is called."""

    name: str
    about: str
    keys: tuple[Key, ...]
    queries: tuple[tuple[int, float], ...]
    public: bool = True

    @property
    def size(self) -> float:
        """The scale that position errors are measured against (keys_extent)."""
        return keys_extent(self.keys)


@dataclass(frozen=True)
class PlaybackScenario:
    """A clock schedule that drives the program's idle and display callbacks."""

    name: str
    about: str
    keys: tuple[Key, ...]
    start_ms: int
    clock_ms: tuple[int, ...]

    @property
    def size(self) -> float:
        """The scale that position errors are measured against (keys_extent)."""
        return keys_extent(self.keys)

    def expected_times(self) -> list[float]:
        """The animation time at each frame: elapsed clock time, clamped, looped."""
        end = self.keys[-1].time
        t, previous, times = 0.0, self.start_ms, []
        for ms in self.clock_ms:
            t += min((ms - previous) / 1000.0, PLAYBACK_MAX_STEP)
            previous = ms
            if t >= end:
                t = math.fmod(t, end)
            times.append(t)
        return times

    def start_offsets(self) -> tuple[float, ...]:
        """The animation-time offsets a correct program may have, by where it took its first
        clock reading: at start-up (none), or at the first idle call, when its first step is
        0 and it runs that clamped step behind for ever. Playback is judged by how the time
        advances, not by where it started."""
        first = min(self.raw_steps()[0], PLAYBACK_MAX_STEP) if self.clock_ms else 0.0
        return (0.0,) if first <= 0 else (0.0, -first)

    def raw_steps(self) -> list[float]:
        """The clock's step before each frame, in seconds, unclamped."""
        previous, steps = self.start_ms, []
        for ms in self.clock_ms:
            steps.append((ms - previous) / 1000.0)
            previous = ms
        return steps


def f32(x: float) -> float:
    """x rounded to the nearest float32."""
    return float(np.float32(x))


def make_key(time: float, pos, matrix: np.ndarray) -> Key:
    """A Key from float64 values."""
    return Key(f32(time), tuple(f32(v) for v in pos), tuple(f32(v) for v in geometry.to_glm(matrix)))


def _orientation(spec: dict, previous: np.ndarray) -> np.ndarray:
    if "euler" in spec:
        return geometry.euler_to_matrix(*(math.radians(a) for a in spec["euler"]))
    if "axis" in spec:
        return geometry.axis_angle(spec["axis"], spec["angle"])
    if "then" in spec:
        m = previous
        for *axis, angle in spec["then"]:
            m = m @ geometry.axis_angle(axis, angle)
        return m
    return np.eye(3)


def _keys(specs: list[dict]) -> tuple[Key, ...]:
    keys, previous = [], np.eye(3)
    for spec in specs:
        previous = _orientation(spec, previous)
        keys.append(make_key(spec["t"], spec.get("pos", (0.0, 0.0, 0.0)), previous))
    return tuple(keys)


def every_segment(nkeys: int, s_values) -> tuple[tuple[int, float], ...]:
    """Queries at each s of each segment."""
    return tuple((seg, f32(s)) for seg in range(nkeys - 1) for s in s_values)


@dataclass(frozen=True)
class ScenarioBook:
    """All the fixed scenarios of an assignment, by name."""

    functions: dict[str, FunctionScenario]
    playbacks: dict[str, PlaybackScenario]


def load_scenarios(path: Path) -> ScenarioBook:
    """Read a scenarios TOML file (see assignments/scenarios.toml)."""
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    functions = {}
    for name, spec in data.get("function", {}).items():
        keys = _keys(spec["keys"])
        functions[name] = FunctionScenario(name, spec.get("about", ""), keys, every_segment(len(keys), spec["s"]))
    playbacks = {}
    playback_keys = _keys(data["playback_keys"]["keys"]) if "playback_keys" in data else ()
    for name, spec in data.get("playback", {}).items():
        clock, ms = [], spec["start_ms"]
        for step, count in spec["frames"]:
            for _ in range(count):
                ms += step
                clock.append(ms)
        playbacks[name] = PlaybackScenario(name, spec.get("about", ""), playback_keys, spec["start_ms"], tuple(clock))
    return ScenarioBook(functions, playbacks)


# ---- random scenarios ---------------------------------------------------------------


def _random_times(rng: np.random.Generator, n: int) -> list[float]:
    steps = rng.uniform(0.3, 1.6, size=n - 1)
    return [0.0] + list(np.cumsum(steps))


def random_position_scenario(rng: np.random.Generator, name: str) -> FunctionScenario:
    """Six keys at uneven times and random places."""
    n = 6
    times = _random_times(rng, n)
    pos = rng.uniform(-5.0, 5.0, size=(n, 3))
    keys = tuple(make_key(t, p, np.eye(3)) for t, p in zip(times, pos))
    s_values = [0.0, float(rng.uniform(0.05, 0.45)), float(rng.uniform(0.55, 0.95)), 1.0]
    return FunctionScenario(name, "random keys at uneven times", keys, every_segment(n, s_values), public=False)


def _random_turns(rng: np.random.Generator, name: str, about: str, low_deg: float, high_deg: float) -> FunctionScenario:
    """Five keys, each a random turn of low_deg to high_deg from the one before, at uneven times."""
    n, m = 5, geometry.axis_angle(rng.normal(size=3), float(rng.uniform(0, 180)))
    mats = [m]
    for _ in range(n - 1):
        m = m @ geometry.axis_angle(rng.normal(size=3), float(rng.uniform(low_deg, high_deg)))
        mats.append(m)
    times = _random_times(rng, n)
    keys = tuple(make_key(t, (0, 0, 0), r) for t, r in zip(times, mats))
    s_values = [0.0, float(rng.uniform(0.1, 0.45)), float(rng.uniform(0.55, 0.9)), 1.0]
    return FunctionScenario(name, about, keys, every_segment(n, s_values), public=False)


def random_orientation_scenario(rng: np.random.Generator, name: str) -> FunctionScenario:
    """Five keys, each a big random turn (60 to 165 degrees) from the one before."""
    return _random_turns(rng, name, "random big turns", 60, 165)


def random_tiny_turn_scenario(rng: np.random.Generator, name: str) -> FunctionScenario:
    """Five keys, each a small random turn (0.5 to 14 degrees) from the one before: where a slerp
    that gives up below some angle holds still."""
    return _random_turns(rng, name, "random small turns", 0.5, 14)


def random_euler_scenario(rng: np.random.Generator, name: str) -> FunctionScenario:
    """Five keys of random Euler angles, yaw steps up to 170 degrees either way (no 180 tie)."""
    n = 5
    yaw = float(rng.uniform(-180, 180))
    mats = []
    for i in range(n):
        if i:
            yaw = (yaw + float(rng.choice([-1, 1]) * rng.uniform(20, 170)) + 180) % 360 - 180
        mats.append(geometry.euler_to_matrix(math.radians(yaw), math.radians(float(rng.uniform(-60, 60))),
                                             math.radians(float(rng.uniform(-60, 60)))))
    times = _random_times(rng, n)
    keys = tuple(make_key(t, (0, 0, 0), r) for t, r in zip(times, mats))
    s_values = [0.0, float(rng.uniform(0.1, 0.45)), float(rng.uniform(0.55, 0.9)), 1.0]
    return FunctionScenario(name, "random Euler angles", keys, every_segment(n, s_values), public=False)


RANDOM_KINDS = {
    "random_positions": random_position_scenario,
    "random_turns": random_orientation_scenario,
    "random_euler": random_euler_scenario,
    "random_tiny_turns": random_tiny_turn_scenario,  # last: the kinds before keep their seeds
}


def random_scenario(kind: str, seed: int) -> FunctionScenario:
    """The random scenario of ``kind`` for ``seed``: the same seed, the same scenario."""
    index = list(RANDOM_KINDS).index(kind)
    rng = np.random.default_rng([seed, index])
    return RANDOM_KINDS[kind](rng, kind)
