"""Diagnoses that point at the line of thinking that went wrong: where the wrong values
are is said when it is a clue (broken copy tried: pattern() returning None leaves only
"Wrong values" and these fail)."""

from __future__ import annotations

import re

import pytest

from corpus_entries import CORPUS_DIR, CorpusEntry


@pytest.mark.parametrize("name, code, en, ja", [
    ("hermite_wrong_tangents_times_t_squared", "hermite.wrong", "Scenarios whose segments all last 1 s pass",
     "どの区間も 1 秒のシナリオは正しく"),
    ("hermite_wrong_last_tangent_zero", "hermite.wrong", "Only the last segment is wrong", "最後の区間だけが誤りです"),
])
def test_where_the_wrong_values_are_is_said(name, code, en, ja, grade_json):
    source = CorpusEntry(name, CORPUS_DIR / f"{name}.cpp").source()
    for lang, words in (("en", en), ("ja", ja)):
        result = grade_json(source, lang)
        messages = [d["message"] for p in result["parts"] for d in p["diagnoses"] if d["code"] == code]
        assert messages and words in messages[0], messages


def test_no_clue_is_made_up(grade_json):
    """A Bézier without its thirds fails everywhere alike: it is named, with no pattern sentence."""
    source = CorpusEntry("bezier_no_third", CORPUS_DIR / "bezier_no_third.cpp").source()
    messages = [d["message"] for p in grade_json(source)["parts"] for d in p["diagnoses"]]
    assert messages and not any("segment is wrong" in m or "pass and" in m for m in messages)


def test_the_known_mistake_factor_is_the_rubric_s(tmp_path, toolchain, sandbox):
    """"Behaves like a mutant" is within the rubric's same_mistake_factor times the tolerance
    (it was a 10 written in compare.py): at a factor far too small, the mutant no longer names
    the scenarios where its floats differ from the submission's at all."""
    import shutil

    from grader.pipeline import grade_submission
    from grader.rubric import ASSIGNMENTS_DIR, load_assignment

    shutil.copy(ASSIGNMENTS_DIR / "scenarios.toml", tmp_path / "scenarios.toml")
    text = (ASSIGNMENTS_DIR / "report.toml").read_text(encoding="utf-8")
    (tmp_path / "report.toml").write_text(text.replace("same_mistake_factor = 10", "same_mistake_factor = 1e-30"),
                                          encoding="utf-8")
    source = CorpusEntry("bezier_no_third", CORPUS_DIR / "bezier_no_third.cpp").source().encode()
    codes = {}
    for rubric in (ASSIGNMENTS_DIR / "report.toml", tmp_path / "report.toml"):
        report = grade_submission(source, assignment=load_assignment(rubric), toolchain=toolchain, sandbox=sandbox)
        codes[rubric.parent.name] = [d.code for p in report.parts for d in p.diagnoses]
    assert codes["assignments"] == ["bezier.no_third"]
    assert "bezier.wrong" in codes[tmp_path.name], "where the floats differ at all, the mutant no longer explains"


def test_reading_the_global_keyframes_is_said_with_what_else_is_wrong(grade_json):
    """A Hermite whose tangent helper reads the global keyframes: named, and told that with the
    right keys it would be right; with a second mistake (the end tangent halved) as well, told
    that something else is wrong too, and that mistake is diagnosed on the values the function
    gives with the right keys (broken copy tried: without with_keys_in_global the second
    diagnosis is missing)."""
    source = CorpusEntry("hermite_reads_global_keyframes", CORPUS_DIR / "hermite_reads_global_keyframes.cpp").source()
    only = grade_json(source)
    [hermite] = [p for p in only["parts"] if p["id"] == "hermite"]
    assert [d["code"] for d in hermite["diagnoses"]] == ["hermite.reads_global_keyframes"]
    assert "using keys is the whole fix" in hermite["diagnoses"][0]["message"]
    both = grade_json(source.replace("Tangent(seg + 1) * T;", "Tangent(seg + 1) * T * 0.5f;"), "ja")
    [hermite] = [p for p in both["parts"] if p["id"] == "hermite"]
    codes = [d["code"] for d in hermite["diagnoses"]]
    assert codes[0] == "hermite.reads_global_keyframes" and len(codes) == 2, codes
    assert "ほかにも誤りがあります" in hermite["diagnoses"][0]["message"]


def corpus_result(name: str, grade_json, lang: str = "en") -> dict:
    return grade_json(CorpusEntry(name, CORPUS_DIR / f"{name}.cpp").source(), lang)


def messages_of(result: dict, code: str) -> list[str]:
    return [d["message"] for p in result["parts"] for d in p["diagnoses"] if d["code"] == code]


def test_a_slerp_that_holds_still_on_small_turns_is_told_so_with_the_numbers(grade_json):
    """The slerp that returns the first key above a dot of 0.99 (broken copy tried: without
    explain_holds_still it is slerp.wrong, and these fail)."""
    for lang, words in (("en", "on a 12.0° turn it is 3.0°, 6.0°, 9.0° off at s = 0.25, 0.50, 0.75"),
                        ("ja", "12.0° の回転で、s = 0.25, 0.50, 0.75 のとき 3.0°, 6.0°, 9.0° ずれています")):
        result = corpus_result("slerp_holds_still_small_turns", grade_json, lang)
        slerp = next(p for p in result["parts"] if p["id"] == "slerp")
        assert [d["code"] for d in slerp["diagnoses"]] == ["slerp.holds_still"]
        assert 0 < slerp["score"] < slerp["max_score"]
        failed = {s["name"] for s in slerp["scenarios"] if not s["passed"]}
        assert failed == {"tiny_turns", "random_tiny_turns"}  # the turns of 44.9° and more all pass
        assert words in messages_of(result, "slerp.holds_still")[0]


def test_the_sign_typo_yaw_is_the_yaw_wrap_with_how_far_it_turns(grade_json):
    """-310° becomes -670°: the yaw wrap, said with how far it turns."""
    result = corpus_result("euler_yaw_wrap_sign_typo", grade_json)
    assert [d["code"] for p in result["parts"] for d in p["diagnoses"]] == ["euler.yaw_wrap"]
    message = messages_of(result, "euler.yaw_wrap")[0]
    assert "going up across +180°" in message
    assert re.search(r"In scenario '\w+', from yaw [\d.-]+° to [\d.-]+° it turns -6[0-9]{2}\.\d°; the short way is \+\d+\.\d°", message), message


def test_a_yaw_mistake_no_mutant_makes_is_named_by_what_it_does(grade_json):
    """The mirror typo (the first branch adds 2π: +310° becomes +670°) is no mutant of the
    reference: only the behaviour names it (broken copy tried: without explain_yaw_long_way it
    is euler.wrong, "compare your formula with the slides")."""
    source = CorpusEntry("x", CORPUS_DIR / "euler_yaw_wrap_sign_typo.cpp").source()
    typo = ("    if (dyaw > glm::pi<float>()) dyaw -= 2 * glm::pi<float>();\n"
            "    else if (dyaw < -glm::pi<float>()) dyaw -= 2 * glm::pi<float>();\n")
    assert typo in source
    mirror = source.replace(typo, "    if (dyaw > glm::pi<float>()) dyaw += 2 * glm::pi<float>();\n"
                                  "    else if (dyaw < -glm::pi<float>()) dyaw += 2 * glm::pi<float>();\n")
    result = grade_json(mirror)
    assert [d["code"] for p in result["parts"] for d in p["diagnoses"]] == ["euler.yaw_wrap"]
    message = messages_of(result, "euler.yaw_wrap")[0]
    assert "going down across -180°" in message
    assert re.search(r"In scenario '\w+', from yaw [\d.-]+° to [\d.-]+° it turns \+6[0-9]{2}\.\d°; the short way is -\d+\.\d°", message), message


def test_an_animation_that_never_moves_is_frozen_not_per_frame(grade_json):
    for lang, words in (("en", "the animation time stays at 0.000 s"), ("ja", "アニメーションの時刻が 0.000 秒のまま")):
        result = corpus_result("playback_frozen_integer_milliseconds", grade_json, lang)
        assert [d["code"] for p in result["parts"] for d in p["diagnoses"]] == ["playback.frozen"]
        message = messages_of(result, "playback.frozen")[0]
        assert words in message and "1000.0" in message


def test_a_clamp_in_the_wrong_unit_says_the_step_the_program_takes(grade_json):
    result = corpus_result("playback_wrong_clamp_in_milliseconds", grade_json)
    assert [d["code"] for p in result["parts"] for d in p["diagnoses"]] == ["playback.wrong_clamp"]
    assert "clamped to 0.0001 s, not 0.1 s" in messages_of(result, "playback.wrong_clamp")[0]


def test_a_fixed_step_a_frame_is_still_per_frame(grade_json):
    """The clamp law needs a step that followed the clock below the clamp: a fixed 1/60 s is
    per_frame, never a clamp of 1/60 s."""
    result = corpus_result("playback_per_frame", grade_json)
    assert [d["code"] for p in result["parts"] for d in p["diagnoses"]] == ["playback.per_frame"]


def test_a_program_that_freezes_is_capped_and_says_why(grade_json):
    """Every function right, Idle never returns: the course's rubric caps the total at 50
    (broken copy tried: without score_cap the score is 100 and these fail)."""
    for lang, words in (("en", "So the score is capped at 50 of 100"), ("ja", "得点は 100 点中 50 点までになります")):
        result = corpus_result("playback_timeout_idle_never_returns", grade_json, lang)
        assert result["score"] == 50 and result["max_score"] == 100
        assert sum(p["score"] for p in result["parts"]) == 100
        assert result["score_cap"] == {"part": "playback", "cap": 50.0, "parts_score": 100.0}
        assert result["warning"].startswith(("Your program freezes when run", "このプログラムは実行すると止まります"))
        assert words in result["warning"]


def test_a_program_that_runs_has_no_cap(grade_json):
    result = corpus_result("playback_per_frame", grade_json)
    assert "score_cap" not in result and result["score"] == 100


def test_the_cap_is_the_rubric_s(tmp_path, toolchain, sandbox):
    """Without score_cap_when_program_stops the same program scores 100; a negative cap is refused."""
    import shutil

    from grader.pipeline import grade_submission
    from grader.rubric import ASSIGNMENTS_DIR, RubricError, load_assignment

    shutil.copy(ASSIGNMENTS_DIR / "scenarios.toml", tmp_path / "scenarios.toml")
    text = (ASSIGNMENTS_DIR / "report.toml").read_text(encoding="utf-8")
    assert "score_cap_when_program_stops = 50" in text
    (tmp_path / "report.toml").write_text(text.replace("score_cap_when_program_stops = 50", ""), encoding="utf-8")
    source = CorpusEntry("x", CORPUS_DIR / "playback_timeout_idle_never_returns.cpp").source().encode()
    report = grade_submission(source, assignment=load_assignment(tmp_path / "report.toml"), toolchain=toolchain,
                              sandbox=sandbox)
    assert report.score == 100 and report.score_cap is None
    (tmp_path / "bad.toml").write_text(text.replace("score_cap_when_program_stops = 50",
                                                    "score_cap_when_program_stops = -1"), encoding="utf-8")
    with pytest.raises(RubricError, match="score_cap_when_program_stops"):
        load_assignment(tmp_path / "bad.toml")
