"""The coverage table and `kfgrade assignment check`: every assignment that comes with
kfgrade reaches every regime where a mistake can hide, catches every mutant in its own
part and names it; a scenario set cut short, or a wrong model answer, fails the check."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from conftest import kfgrade
from grader.coverage import load_regimes, coverage, REGIME_TESTS
from grader.rubric import ASSIGNMENTS_DIR, assignment_names, load_assignment

PROJECT = Path(__file__).parent.parent
REFERENCE = PROJECT / "reference" / "keyframe_sample.cpp"


def cut_assignment(tmp_path: Path, part: str, scenarios: list[str]) -> Path:
    """report.toml with one part's scenarios replaced, written where it can still find scenarios.toml."""
    text = (ASSIGNMENTS_DIR / "report.toml").read_text(encoding="utf-8")
    text = text.replace('scenarios = "scenarios.toml"', f'scenarios = "{ASSIGNMENTS_DIR / "scenarios.toml"}"')
    text, count = re.subn(rf'(id = "{part}"\nmax_score = \d+\nscenarios = )\[[^\]]*\]',
                          lambda m: m.group(1) + repr(scenarios).replace("'", '"'), text)
    assert count == 1
    path = tmp_path / "cut.toml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("name", assignment_names())
def test_every_regime_of_every_part_is_reached(name):
    table = coverage(load_assignment(name))
    assert table, name
    uncovered = [f"{pc.part}/{r.id}" for pc in table for r in pc.uncovered]
    assert uncovered == []


def test_every_regime_names_a_test_and_a_part():
    regimes = load_regimes()
    assert {r.test for r in regimes} <= set(REGIME_TESTS)
    parts = {p for r in regimes for p in r.parts}
    assert parts == {"linear", "hermite", "bezier", "bspline", "slerp", "euler", "playback"}


def test_the_regime_tests_look_at_the_scenarios(tmp_path):
    """Each regime found where it is and not where it is not (the tests read keys, not names)."""
    report = load_assignment()
    found = {(pc.part, r.id): set(names) for pc in coverage(report) for r, names in pc.regimes}
    assert found[("slerp", "tiny_turns")] == {"tiny_turns", "random_tiny_turns"}  # small_turns' are 45-59°
    assert "yaw_cross_up" in found[("euler", "yaw_crosses_up")]
    assert "yaw_cross_up" not in found[("euler", "yaw_crosses_down")]
    assert found[("euler", "yaw_crosses_there_and_back")] >= {"yaw_cross_both"}
    assert "yaw_through_zero" not in found[("euler", "yaw_crosses_up")]  # 20° to -20° as the angles read
    assert found[("playback", "idle_faster_than_clock")] == {"fast_idle"}
    assert found[("playback", "late_start")] == {"late_start"}
    assert found[("hermite", "two_keys")] == {"two_keys"}


def test_a_part_cut_to_one_easy_scenario_leaves_its_regimes_uncovered(tmp_path):
    cut = load_assignment(cut_assignment(tmp_path, "slerp", ["small_turns"]))
    slerp = next(pc for pc in coverage(cut) if pc.part == "slerp")
    assert {r.id for r in slerp.uncovered} == {"tiny_turns", "very_small_turns", "turns_near_half", "negative_dot",
                                              "half_turn_key", "identical_keys"}


@pytest.mark.slow
@pytest.mark.parametrize("name", assignment_names())
def test_the_assignments_that_come_with_kfgrade_pass_the_check(name):
    result = kfgrade("assignment", "check", name)
    assert result.status == 0, result.stdout + result.stderr
    out = result.stdout
    assert "The reference: every scenario passes, no diagnosis" in out
    assert "Mutation table" in out and "Tolerance margins" in out and "Coverage" in out
    assert "SURVIVES" not in out and "UNNAMED" not in out and "NONE:" not in out
    assignment = load_assignment(name)
    mutants = (PROJECT / "reference" / "mutants.cpp").read_text(encoding="utf-8")
    for part in assignment.parts:
        if not part.function_scenarios:
            continue
        for kind in re.findall(rf'\{{"{part.id}", "([^"]+)"', mutants):  # every registered mutant has its row
            assert re.search(rf"^  {part.id} +{re.escape(kind)} +\d+ / \d+ .*\b{part.id}\.{kind.split('~')[0]}\b",
                             out, re.M), kind


@pytest.mark.slow
def test_the_course_check_grades_playback_mutants_too():
    out = kfgrade("assignment", "check", "report").stdout
    for kind in ("not_clamped", "wrong_clamp", "per_frame", "frozen", "whole_seconds", "no_loop", "transposed"):
        assert re.search(rf"^  playback +{kind} +[1-9]\d* / 7 .*playback\.{kind}\b", out, re.M), kind


@pytest.mark.slow
def test_a_slerp_cut_to_one_easy_scenario_fails_and_names_what_gets_through(tmp_path):
    result = kfgrade("assignment", "check", cut_assignment(tmp_path, "slerp", ["small_turns"]))
    assert result.status == 1
    last = result.stdout.strip().splitlines()[-4:]
    survivors = next(line for line in last if "survive" in line)
    for mutant in ("slerp/long_path", "slerp/conjugate_instead_of_negated~short_way", "slerp/holds_still"):
        assert mutant in survivors
    assert "slerp/nlerp" not in survivors  # small turns are enough to see nlerp
    uncovered = next(line for line in last if "regimes no scenario reaches" in line)
    assert "slerp/tiny_turns" in uncovered and "slerp/negative_dot" in uncovered
    assert "FAILS the check" in last[-1]


@pytest.mark.slow
def test_a_wrong_model_answer_fails_the_check(tmp_path):
    """A model answer without the negation on a negative dot product is no reference: graded
    against itself it would pass, so it is proved against the oracle (broken copy tried:
    without oracle_problems, "The reference: every scenario passes" and this fails)."""
    answer = REFERENCE.read_text(encoding="utf-8")
    negation = "    if (cos_theta < 0.0f) {\n        q1 = -q1;\n        cos_theta = -cos_theta;\n    }\n"
    assert negation in answer
    wrong = tmp_path / "keyframe_sample.cpp"
    wrong.write_text(answer.replace(negation, ""), encoding="utf-8")
    result = kfgrade("assignment", "check", "drill_conjugate", "--reference", wrong)
    assert result.status == 1
    assert "The reference: WRONG" in result.stdout
    assert re.search(r"^  slerp/(negative_dot|big_turns) at segment \d, s = [\d.]+: off by .*: not the contract's "
                     r"mathematics$", result.stdout, re.M), result.stdout
    assert "the reference does not pass its own assignment" in result.stdout


def test_a_check_of_no_file_is_a_usage_error(tmp_path):
    result = kfgrade("assignment", "check", tmp_path / "none.toml")
    assert result.status == 2 and "no assignment file" in result.stderr and "report" in result.stderr
