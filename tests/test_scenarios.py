"""The scenarios have the properties they exist for."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader import geometry
from grader.rubric import load_assignment
from grader.scenarios import random_scenario


def test_fixed_scenarios_have_their_edge_cases(assignment):
    slerp = {s.name: s for s in assignment.part("slerp").function_scenarios}
    hermite = {s.name: s for s in assignment.part("hermite").function_scenarios}
    euler = {s.name: s for s in assignment.part("euler").function_scenarios}

    def turns(s):
        return [math.degrees(geometry.rotation_angle_between(a.matrix, b.matrix)) for a, b in zip(s.keys, s.keys[1:])]

    def dots(s):
        return [geometry.quat_cast(a.matrix) @ geometry.quat_cast(b.matrix) for a, b in zip(s.keys, s.keys[1:])]

    times = [k.time for k in hermite["nonuniform_times"].keys]
    assert len(set(np.round(np.diff(times), 6))) > 1
    assert min(turns(slerp["big_turns"])) >= 120
    assert min(dots(slerp["negative_dot"])) < 0
    assert min(turns(slerp["held_pose"])) < 1e-6
    assert any(abs(geometry.rotation_angle_between(k.matrix, np.eye(3)) - math.pi) < 1e-6
               for k in slerp["half_turn"].keys)
    assert max(turns(slerp["half_turn"])) < 175  # no 180-degree tie between keys
    for name, crossing in (("yaw_cross_up", -1), ("yaw_cross_down", 1)):
        yaws = [geometry.matrix_to_euler(k.matrix)[0] for k in euler[name].keys]
        steps = np.diff(yaws)
        assert any(np.sign(d) == crossing and abs(d) > math.pi + 0.2 for d in steps), name
    for scenario in list(slerp.values()) + list(hermite.values()):
        queried = {s for _, s in scenario.queries}
        assert {0.0, 1.0} <= queried, scenario.name
        assert {seg for seg, _ in scenario.queries} == set(range(len(scenario.keys) - 1))


def test_random_scenarios_follow_the_seed():
    a, b, c = random_scenario("random_turns", 5), random_scenario("random_turns", 5), random_scenario("random_turns", 6)
    assert a == b and a != c
    assert not a.public
    assert load_assignment(seed=3).part("hermite").function_scenarios[-1] == random_scenario("random_positions", 3)


def test_playback_scenarios_exercise_clamp_and_loop(assignment):
    playback = {s.name: s for s in assignment.part("playback").playback_scenarios}
    assert max(playback["stall"].raw_steps()) > 0.1
    loop = playback["loop"].expected_times()
    assert any(b < a for a, b in zip(loop, loop[1:]))
    end = playback["loop"].keys[-1].time
    steps = np.diff(np.array(playback["loop"].clock_ms)) / 1000
    assert sum(steps) > end
    # no frame lands within 2 ms of the loop point, where float rounding would decide
    for s in playback.values():
        assert all(min(t, end - t) > 0.002 or t < 0.002 for t in s.expected_times()[1:] if t > 0.01), s.name


def test_a_part_without_scenarios_is_refused(tmp_path):
    """A slip in a rubric (scenarios = []) once handed out the part's points for nothing."""
    import shutil

    from grader.rubric import ASSIGNMENTS_DIR, RubricError, load_assignment

    shutil.copy(ASSIGNMENTS_DIR / "scenarios.toml", tmp_path / "scenarios.toml")
    text = (ASSIGNMENTS_DIR / "report.toml").read_text(encoding="utf-8")
    start = text.index('id = "hermite"')
    end = text.index("\n", text.index("scenarios", start))
    broken = text[:start] + text[start:end].split("scenarios")[0] + "scenarios = []" + text[end:]
    (tmp_path / "report.toml").write_text(broken, encoding="utf-8")
    with pytest.raises(RubricError, match="'hermite' has no scenarios"):
        load_assignment(tmp_path / "report.toml")
