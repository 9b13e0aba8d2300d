"""Feedback a student reads in one glance, on every surface but the page (tests/test_feedback_page.py):
a program that freezes is never shown as success and its first lines name the function, the
untouched template is one line, the terminal fits 40 columns, VPL's total comes first, and a
compile error keeps gcc's caret with a Japanese explanation. Each test was run against a broken
copy of what it guards (named in its docstring)."""

from __future__ import annotations

import json
import re

import pytest
from wcwidth import wcswidth

from conftest import PROJECT
from corpus_entries import CORPUS_DIR, REFERENCE, CorpusEntry
from cpp_source import replace_functions
from grader.batch.worksheet import feedback_comment
from grader.pipeline import grade_submission
from grader.reporters import html_report, json_report, text, vpl
from grader.result import Status

TEMPLATE = PROJECT / "student_template" / "keyframe_sample.cpp"


def idle_that_never_returns() -> bytes:
    """The model answer whose Idle spins for ever: every function right, the program frozen."""
    source = REFERENCE.read_text(encoding="utf-8")
    assert "void Idle() {\n" in source
    return source.replace("void Idle() {\n", "void Idle() {\n    for (volatile int spin = 0;; spin = spin + 1) {}\n",
                          1).encode()


def display_that_crashes() -> bytes:
    source = REFERENCE.read_text(encoding="utf-8")
    return source.replace("void Display() {\n", "void Display() {\n    { volatile int* p = nullptr; *p = 1; }\n",
                          1).encode()


@pytest.fixture(scope="module")
def graded(assignment, toolchain, sandbox):
    cache = {}

    def grade(name: str, data: bytes):
        if name not in cache:
            cache[name] = grade_submission(data, assignment=assignment, toolchain=toolchain, sandbox=sandbox)
        return cache[name]
    return grade


@pytest.mark.parametrize("lang", ["en", "ja"])
def test_a_frozen_idle_is_said_first_everywhere_and_never_as_success(graded, lang):
    """Broken copies tried: without the harness's progress record the sentence names no function
    ('one of its functions'), and without stopped_sentence the banner of 100 / 100 is 'full'.
    Every function is right, but the course's rubric caps a program that freezes at 50, and
    each surface says so with the freezing (without cap_sentence the cap is said nowhere)."""
    report = graded("idle", idle_that_never_returns())
    assert report.status is Status.GRADED and report.parts_score == report.max_score, "playback has no points"
    assert report.score == 50 and report.score_cap is not None
    capped = "100 点中 50 点まで" if lang == "ja" else "capped at 50 of 100"
    freezes = "実行すると止まります" if lang == "ja" else "freezes when run"
    named = "Idle（glutIdleFunc に登録した関数）" if lang == "ja" else "Idle (the function given to glutIdleFunc)"
    terminal = text.render(report, lang, 80).splitlines()
    assert freezes in " ".join(terminal[:3]) and named in " ".join(terminal[:4]), terminal[:4]
    assert capped in "".join(line.strip() for line in terminal[:6]), terminal[:6]
    comments = vpl.render(report, lang).splitlines()
    assert freezes in comments[2] and named in comments[2] and capped in comments[2], comments[:3]
    assert comments[-1] == "Grade :=>>50"
    result = json_report.to_dict(report, lang)
    assert result["message"].startswith(result["warning"]) and named in result["warning"]
    assert capped in result["warning"] and result["score"] == 50
    page = html_report.render(report, lang)
    banner = re.search(r'<div class="banner ([^"]*)"[^>]*>(.*?)</div>', page)
    assert "stopped" in banner[1] and "full" not in banner[1], banner[1]
    assert freezes in banner[2] and capped in banner[2]

    class Stored:
        status, score, max_score = "graded", report.score, report.max_score
    Stored.result = json.loads(json_report.render(report, lang))
    assert feedback_comment(Stored).startswith(result["warning"]), "the batch's comment says it first"


def test_a_crash_in_display_names_display(graded):
    report = graded("display", display_that_crashes())
    sentence = " ".join(line.strip() for line in text.render(report, "en", 120).splitlines()[1:2])
    assert "crashes when run, in Display (the function given to glutDisplayFunc)" in sentence, sentence


@pytest.mark.parametrize("lang", ["en", "ja"])
def test_the_untouched_template_is_said_in_one_line(graded, lang):
    """At most 25 lines at 80 columns, no snippet, the stubs named once (broken copy tried: every
    stub's diagnosis in full, as before, is about 100 lines)."""
    report = graded("template", TEMPLATE.read_bytes())
    lines = text.render(report, lang, 80).splitlines()
    assert len(lines) <= 25, "\n".join(lines)
    whole = "\n".join(lines)
    assert "auto key =" not in whole and "not_implemented" not in whole
    assert ("4つの課題がまだテンプレートのままです" if lang == "ja" else "Still the template's stub") in whole
    comments = vpl.render(report, lang)
    assert "auto key" not in comments and comments.count("not_implemented") == 0

    class Stored:
        status, score, max_score = "graded", report.score, report.max_score
    Stored.result = json.loads(json_report.render(report, lang))
    said = feedback_comment(Stored)
    stub = "未実装" if lang == "ja" else "Not implemented yet"
    assert said.count(stub) == (1 if lang == "ja" else 0), said  # the stubs once, not a title a stub


@pytest.mark.parametrize("lang", ["en", "ja"])
@pytest.mark.parametrize("columns", [40, 43, 57, 80])
def test_the_terminal_report_fits_any_width_from_40_columns(graded, lang, columns):
    """Broken copies tried: the wide table at 40 columns is 64 wide; the snippet unbroken is 66."""
    mistakes = (PROJECT / "examples" / "student_bezier_and_slerp_mistakes.cpp").read_bytes()
    for name, data in (("mistakes", mistakes), ("idle", idle_that_never_returns()), ("template", TEMPLATE.read_bytes())):
        out = text.render(graded(name, data), lang, columns)
        wide = [line for line in out.splitlines() if wcswidth(line) > columns]
        assert wide == [], f"{name}: {wide}"
        assert not re.search(r"\d\n\s*/ \d|/\n\s*\d", out), "never a break inside 'N / M'"
        assert not re.search(r"dot\n", out)


def test_snippets_broken_at_40_columns_still_compile(graded, toolchain, tmp_path):
    """A snippet line broken for the width ends in a backslash, which C++ splices back: pasted
    as shown, it compiles (with g++ -fsyntax-only, inside a main of the student's template)."""
    report = graded("mistakes", (PROJECT / "examples" / "student_bezier_and_slerp_mistakes.cpp").read_bytes())
    out = text.render(report, "ja", 40).splitlines()
    start = next(i for i, line in enumerate(out) if "auto key = [](" in line)
    end = next(i for i in range(start, len(out)) if out[i].lstrip().startswith("// "))
    while out[end].endswith("\\"):
        end += 1
    snippet = "\n".join(line[4:] for line in out[start:end + 1])
    assert "\\\n" in snippet, "the snippet was broken at 40 columns"
    source = TEMPLATE.read_text(encoding="utf-8")
    main = re.search(r"int main\([^)]*\) \{\n", source)
    program = tmp_path / "keyframe_sample.cpp"
    program.write_text(source[:main.end()] + snippet + "\n" + source[main.end():], encoding="utf-8")
    import subprocess
    include = PROJECT / "student_template"
    done = subprocess.run(["g++", "-std=c++17", "-fsyntax-only", "-I", str(include), "-include", "cstdio",
                           str(program)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]


@pytest.mark.parametrize("lang", ["en", "ja"])
def test_a_compile_error_keeps_gccs_caret_and_says_what_it_means(graded, lang):
    """The missing ';' of the corpus: gcc's caret line under the quoted line, a sentence in the
    student's language on what it means, and no '0 / 100' (broken copy tried: the first error
    without its caret lines, as before, fails the caret assertion)."""
    source = replace_functions(REFERENCE.read_text(encoding="utf-8"),
                               (CORPUS_DIR / "compile_error_missing_semicolon.cpp").read_text(encoding="utf-8"))
    report = graded("compile_error", source.encode())
    assert report.status is Status.COMPILE_ERROR
    out = text.render(report, lang, 80)
    head = out.split("\n\n")[1]
    assert re.search(r"^\s+\d+ \| .*return keys\[seg\]\.pos.*\n\s+\| *\^", head, re.M), head
    meaning = "「;」がありません" if lang == "ja" else "A ';' is missing"
    assert meaning in re.sub(r"\s*\n\s*", "" if lang == "ja" else " ", out)
    assert "0 / 100" not in out.splitlines()[0] and ("まだ得点はありません" if lang == "ja" else "no score yet") in out
    result = json_report.to_dict(report, lang)
    assert "^" in result["compile_error"]["quoted"] and meaning in result["compile_error"]["meaning"]
    comments = vpl.render(report, lang)
    assert meaning in comments and re.search(r"^>\s+\| *\^", comments, re.M)


def test_the_diagnosis_keeps_its_pieces_apart(graded):
    """what / numbers / hint are separate in the JSON result (the page lays them out), and the
    message of the contract is still their sum."""
    report = graded("mistakes", (PROJECT / "examples" / "student_bezier_and_slerp_mistakes.cpp").read_bytes())
    for part in json_report.to_dict(report, "ja")["parts"]:
        for d in part["diagnoses"]:
            assert d["hint"].startswith("ヒント：") and d["hint"] in d["message"] and d["what"] in d["message"]
            assert all(n in d["message"] for n in d["numbers"])


def test_no_angle_prints_as_minus_zero(graded):
    report = graded("slerp", CorpusEntry("slerp_long_path", CORPUS_DIR / "slerp_long_path.cpp").source().encode())
    for lang in ("en", "ja"):
        assert "-0.0°" not in text.render(report, lang, 80) and "-0.0°" not in vpl.render(report, lang)


def test_a_path_that_holds_each_key_is_drawn_broken_not_as_lines_between_keys():
    """A function that stays at keys[seg] within each segment: its chart and its 3D path break
    at every inner key; a smooth path (the reference's linear one) never breaks (broken copy
    tried: samples joined across segments, as before, draw the stub as the linear path)."""
    import numpy as np

    from grader.motion import MOTION_SAMPLES
    from grader.reporters.plots import chart_points, jumps_at_keys
    from grader.scenarios import Key

    keys = [Key(float(t), (float(t), float(t % 2), 0.0), (1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0)) for t in range(5)]
    times = [seg + i / MOTION_SAMPLES for seg in range(4) for i in range(MOTION_SAMPLES)] + [4.0]
    held = np.array([keys[min(int(t), 3)].pos if t < 4 else keys[4].pos for t in times])
    smooth = np.array([[t, 1 - abs((t % 2) - 1), 0.0] for t in times])
    assert jumps_at_keys(held, times, keys) == [MOTION_SAMPLES * k for k in (1, 2, 3)]
    assert jumps_at_keys(smooth, times, keys) == []
    jumps = set(jumps_at_keys(held, times, keys))
    assert chart_points(held[:, 0], held[:, 1], jumps).count(None) == 3, "the chart's line breaks at each"
    assert chart_points(smooth[:, 0], smooth[:, 1], set()).count(None) == 0


def _model_answer_with(*changes: tuple[str, str]) -> bytes:
    source = REFERENCE.read_text(encoding="utf-8")
    for old, new in changes:
        assert old in source, old
        source = source.replace(old, new, 1)
    return source.encode()


IDLE, DISPLAY, KEYBOARD = "void Idle() {\n", "void Display() {\n", "void Keyboard(unsigned char key, int, int) {\n"
SPIN = "    for (volatile int spin = 0;; spin = spin + 1) {}\n"


@pytest.mark.parametrize("name, changes, code, said, capped", [
    # "keyboard" is eight letters: the record holds it whole (broken copy: an 8-byte record said "one of its functions")
    ("hang_keyboard", ((KEYBOARD, KEYBOARD + SPIN),), "playback.timeout",
     "freezes when run: Keyboard (the function given to glutKeyboardFunc) does not return", True),
    ("hang_main", (("    glutMainLoop();", SPIN + "    glutMainLoop();"),), "playback.timeout",
     "freezes when run: main does not reach glutMainLoop", True),
    ("exit_in_idle", ((IDLE, IDLE + "    std::exit(1);\n"),), "playback.crashed",
     "ends when run, in Idle (the function given to glutIdleFunc)", True),
    # plays to the last key, then closes itself: no loop, but no crash either
    ("exit_0_at_the_end", ((IDLE, IDLE + "    if (animation_time > 4.4f) std::exit(0);\n"),), "playback.crashed",
     "ends when run, in Idle (the function given to glutIdleFunc)", False),
    # a frame limiter: on a PC it waits a few ms a frame; the simulated clock moves only between frames
    ("frame_limiter", ((IDLE, IDLE + "    while (GetElapsedSeconds() - previous_time < 1.0 / 60.0) {}\n"),),
     "playback.clock_wait", "Idle (the function given to glutIdleFunc) waits for the clock inside one call", False),
])
def test_how_a_program_stops_is_said_as_it_is(graded, name, changes, code, said, capped):
    """The course's cap applies to a program that freezes or crashes, not to a frame limiter that
    only this grader's clock cannot play, nor to one that closes itself after playing (broken
    copy tried: the cap on every stopping diagnosis caps the last two)."""
    report = graded(name, _model_answer_with(*changes))
    playback = next(p for p in report.parts if p.id == "playback")
    assert code in [d.code for d in playback.diagnoses], [d.code for d in playback.diagnoses]
    head = " ".join(line.strip() for line in text.render(report, "en", 200).splitlines()[:2])
    assert said in head, head
    assert report.capped == capped and report.score == (50 if capped else 100)
    assert ("capped at 50" in " ".join(line.strip() for line in text.render(report, "en", 200).splitlines()[:4])) == capped


def test_a_slow_display_is_slow_not_frozen(graded):
    """A Display of some 50 ms a frame plays, slowly: frames went by before the time ran out, so
    it is too_slow, and no surface says the program freezes."""
    report = graded("slow_display", _model_answer_with(
        (DISPLAY, DISPLAY + "    { volatile double a = 0; for (long i = 0; i < 40000000L; ++i) a = a + i * 1e-9; }\n")))
    codes = [d.code for p in report.parts for d in p.diagnoses]
    assert "playback.too_slow" in codes and "playback.timeout" not in codes, codes
    assert "freezes" not in text.render(report, "en", 80) and json_report.to_dict(report, "en").get("warning") is None


def test_each_failed_scenario_names_its_own_function(graded):
    """A frame limiter that waits in Idle where the clock steps are short, and a Display that
    crashes after 5 s: each scenario's diagnosis names its own function (broken copy: the
    part's first function for all blamed the crash on Idle)."""
    report = graded("two_failures", _model_answer_with(
        (IDLE, IDLE + "    while (GetElapsedSeconds() - previous_time < 1.0 / 60.0) {}\n"),
        (DISPLAY, DISPLAY + "    if (GetElapsedSeconds() > 5.0) { volatile int* p = nullptr; *p = 1; }\n")))
    playback = next(p for p in report.parts if p.id == "playback")
    by_code = {d.code: dict(d.facts) for d in playback.diagnoses}
    if "playback.crashed" in by_code:
        assert by_code["playback.crashed"]["stuck_in"] == "display", by_code
    assert by_code.get("playback.clock_wait", {}).get("stuck_in") == "idle", by_code


def test_an_error_inside_a_header_is_placed_on_the_students_line(graded):
    """std::sort over keyframes: g++'s first error is in predefined_ops.h; the report names the
    student's line ('required from here'), never the header's line number."""
    source = REFERENCE.read_text(encoding="utf-8")
    marker = "void InitKeyframes() {\n"
    assert marker in source
    source = source.replace(marker, marker + "    std::sort(keyframes.begin(), keyframes.end());\n", 1)
    source = "#include <algorithm>\n" + source
    report = graded("sort_keys", source.encode())
    line = next(i for i, t in enumerate(source.splitlines(), 1) if "std::sort(keyframes" in t)
    result = json_report.to_dict(report, "en")
    assert result["compile_error"]["line"] == line and "__it1" not in result["compile_error"]["quoted"]
    assert f"Line {line}:" in result["message"]


@pytest.mark.parametrize("columns", range(40, 61))
def test_no_japanese_line_starts_with_a_colon_or_a_comma(graded, columns):
    for name, data in (("template", TEMPLATE.read_bytes()), ("idle", idle_that_never_returns())):
        for line in text.render(graded(name, data), "ja", columns).splitlines():
            assert not line.strip().startswith(("：", "、", "。", "）")), (columns, line)


def test_a_program_that_freezes_after_a_while_is_frozen_not_slow(graded):
    """Idle that spins once the animation has run a second: frames went by, but the call it
    froze in had run for seconds when the time ran out (broken copy: frames alone made it
    too_slow, and no surface said it freezes)."""
    report = graded("hang_late", _model_answer_with(
        (IDLE, IDLE + "    if (GetElapsedSeconds() > 1.5) for (volatile int spin = 0;; spin = spin + 1) {}\n")))
    codes = [d.code for p in report.parts for d in p.diagnoses]
    assert "playback.timeout" in codes and "playback.too_slow" not in codes, codes
    assert "freezes when run: Idle" in text.render(report, "en", 200).splitlines()[1]


def test_the_function_named_is_the_one_registered_outside_comments():
    """A registration in a comment names nothing; a lambda has no name to give; two different
    functions for one callback name neither (broken copy: the comment's Idle was named)."""
    from grader.diagnose_playback import registered_functions

    names = registered_functions("// glutIdleFunc(Idle);\nglutIdleFunc([] { Spin(); });\n"
                                 "glutDisplayFunc(Display); /* glutDisplayFunc(Old); */\nglutTimerFunc(16, &Tick, 0);\n"
                                 "glutReshapeFunc(A);\nglutReshapeFunc(B);\n")
    assert names == {"main": "main", "display": "Display", "timer": "Tick"}
