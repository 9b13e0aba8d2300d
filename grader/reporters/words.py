"""Diagnoses in words: the one place that turns a Diagnosis's facts into sentences."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from .. import catalogue, geometry
from ..catalogue_gcc import explain
from ..diagnose_playback import program_stops
from ..result import Diagnosis, Location, Report, Sample, Status, ValueKind
from ..sandbox import SandboxMode


def show_value(sample: Sample, lang: str) -> str:
    """A position as (x, y, z), a rotation as an angle about an axis, a time in seconds."""
    v = sample.values
    if any(not math.isfinite(x) for x in v):
        return "(" + ", ".join(f"{x:.4g}" for x in v[:3]) + (", ..." if len(v) > 3 else "") + ")"
    if sample.kind is ValueKind.POSITION:
        return f"({v[0]:.4f}, {v[1]:.4f}, {v[2]:.4f})"
    if sample.kind is ValueKind.TIME:
        return f"t = {v[0]:.3f} s"
    # rounded as shown, + 0.0: never "-0.0°"
    yaw, pitch, roll = (round(math.degrees(a), 1) + 0.0 for a in geometry.matrix_to_euler(np.array(v).reshape(3, 3)))
    return catalogue.phrase("rotation", lang, yaw=yaw, pitch=pitch, roll=roll)


def angle_apart(location: Location) -> float | None:
    """Degrees between the expected and the got rotation (None for positions, or a matrix
    that is no number)."""
    if location.expected.kind is not ValueKind.ROTATION or not all(
            math.isfinite(x) for x in (*location.expected.values, *location.got.values)):
        return None
    a, b = (np.array(s.values).reshape(3, 3) for s in (location.expected, location.got))
    return float(np.degrees(geometry.rotation_angle_between(a[None], b[None])[0]))


def where(location: Location, lang: str) -> str:
    """The sentence that says where, what was expected and what came."""
    expected, got = show_value(location.expected, lang), show_value(location.got, lang)
    if location.frame is not None:
        text = catalogue.phrase("where_frame", lang, scenario=location.scenario, frame=location.frame,
                                clock_ms=location.clock_ms, expected=expected, got=got)
    else:
        text = catalogue.phrase("where", lang, scenario=location.scenario, seg=location.seg, s=location.s,
                                expected=expected, got=got)
    apart = angle_apart(location)
    if apart is not None:
        text += ("" if lang == "ja" else " ") + catalogue.phrase("angle_off", lang, angle=apart)
    if location.model_error is not None and location.model_error > 0:
        text += ("" if lang == "ja" else " ") + catalogue.phrase("model_error", lang, model_error=location.model_error)
    return text


def value_lines(d: Diagnosis, lang: str) -> list[str]:
    """Expected and got, one a line, for a preformatted block."""
    if d.location is None:
        return []
    labels = ("expected: ", "got:      ") if lang == "en" else ("期待値：", "実際　：")
    return [labels[0] + show_value(d.location.expected, lang), labels[1] + show_value(d.location.got, lang)]


def stopped_function(facts: dict, lang: str) -> str:
    """The program's function a playback stopped in, as a student knows it: 'Idle (the function
    given to glutIdleFunc)', 'main', or 'one of its functions' where the harness could not tell."""
    callback, name, registration = (str(facts.get(k) or "") for k in ("stuck_in", "function", "registration"))
    if callback == "main":
        return catalogue.phrase("function_main", lang)
    if registration and name:
        return catalogue.phrase("function_named", lang, function=name, registration=registration)
    if registration:
        return catalogue.phrase("function_unnamed", lang, registration=registration)
    return catalogue.phrase("function_unknown", lang)


def stopped_program(report: Report) -> Diagnosis | None:
    """The diagnosis that says the program a student runs freezes or crashes (its playback did
    not come through), whatever it costs: every surface says it first."""
    if report.status is not Status.GRADED:
        return None
    return next((d for p in report.parts for d in p.diagnoses if program_stops(d)), None)


def stopped_sentence(report: Report, lang: str) -> str:
    """'Your program freezes when run: Idle (...) never returns.', and the rubric's cap on the
    score when one applies; '' when it runs."""
    d = stopped_program(report)
    if d is None:
        return cap_sentence(report, lang)  # a cap of a function part's crash
    facts = dict(d.facts)
    if d.kind == "clock_wait":
        key = "program_waits_for_clock"
    elif d.kind == "timeout":
        key = "program_freezes_main" if facts.get("stuck_in") == "main" else "program_freezes"
    else:
        key = "program_crashes" if str(facts.get("detail", "")).startswith("signal") else "program_ends"
    sentence = catalogue.phrase(key, lang, function=stopped_function(facts, lang))
    return sentence + cap_sentence(report, lang, " " if lang == "en" else "")


def cap_sentence(report: Report, lang: str, before: str = "") -> str:
    """'So the score is capped at 50 of 100 ...' (after ``before``), or '' when no cap applies."""
    cap = report.score_cap
    if not report.capped or report.status is not Status.GRADED:
        return ""
    return before + catalogue.phrase("score_capped", lang, cap=cap.cap, max_score=report.max_score,
                                     uncapped=report.parts_score)


def _facts(d: Diagnosis, lang: str) -> dict:
    facts = dict(d.facts)
    if "stuck_in" in facts:
        facts["function"] = stopped_function(facts, lang)
    if "detail" in facts:
        facts["detail"] = catalogue.failure_text(str(facts["detail"]), lang)
    if "direction" in facts:
        facts["direction"] = catalogue.phrase(f"direction_{facts['direction']}", lang)
    if d.code == "euler.yaw_wrap":
        facts["turns"] = catalogue.phrase("yaw_turns", lang, **facts) if "yaw_turned" in facts else ""
    if "with_keys" in facts:
        facts["with_keys"] = catalogue.phrase(f"with_keys_{facts['with_keys']}", lang)
    return facts


def compiler_errors(output: str, limit: int = 40) -> list[str]:
    """The compiler's errors with the source lines it quotes, without the notes that follow
    (GLM's candidate lists run to hundreds of lines); everything if nothing looks like one."""
    lines, keep = [], False
    for line in output.rstrip().splitlines():
        if any(mark in line for mark in (": error:", ": fatal error:", "undefined reference", ": In function", ": In member")):
            keep = True
        elif ": note:" in line or ": warning:" in line or line.startswith("In file included"):
            keep = False
        if keep:
            lines.append(line)
    lines = lines or output.rstrip().splitlines()
    return lines[:limit] + (["..."] if len(lines) > limit else [])


GCC_ERROR = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+):(?:\d+:)? (?:fatal )?error: (?P<message>.*)$", re.M)
LINKER_ERROR = re.compile(r"^.*undefined reference to .*$", re.M)


@dataclass(frozen=True)
class FirstError:
    """The compiler's first error, as a student reads it first: where, what, and the line of code."""

    line: int | None  # None: a linker's error, which has no line
    message: str
    code: str  # the source line as the compiler quoted it, or ""
    quoted: tuple[str, ...] = ()  # that line as g++ quoted it, with its caret and fix-it lines under it


GCC_QUOTED = re.compile(r"^ *\d* \|.*$")


STUDENT_LINE = re.compile(r"^(?P<file>[^/:\n]+\.(?:cpp|cc|cxx|C)):(?P<line>\d+):\d+:\s+required from here", re.M)


def _quoted_after(output: str, start: int) -> tuple[str, ...]:
    """The lines g++ quotes after a message: the source line, its caret and fix-it lines."""
    quoted: list[str] = []
    for text in output[start:].lstrip("\n").splitlines()[:8]:
        if not GCC_QUOTED.match(text) or (quoted and re.match(r"^ *\d+ \|", text)):
            break  # a quote ends at the next message, or at another source line (a note's)
        quoted.append(text.rstrip())
    return tuple(quoted)


def first_error(output: str) -> FirstError | None:
    """The first error in the compiler's output (g++'s 'FILE:LINE:COL: error: ...', or the
    linker's 'undefined reference'), with the line of code g++ quotes after it and its caret
    line and fix-it suggestion. An error inside a header (std::sort on keyframes: in
    predefined_ops.h) is placed where the student's file asked for it ('required from here')."""
    match = GCC_ERROR.search(output)
    if match:
        line = int(match["line"])
        if "/" in match["file"] and (student := STUDENT_LINE.search(output)):
            return FirstError(int(student["line"]), match["message"].strip(), "")  # g++ quotes the header's line
        quoted_code = re.compile(rf"^\s*{line} \| (.*)$", re.M).search(output, match.end())
        return FirstError(line, match["message"].strip(), quoted_code[1].rstrip() if quoted_code else "",
                          _quoted_after(output, match.end()))
    match = LINKER_ERROR.search(output)
    if match:
        return FirstError(None, match[0].split(": ", 1)[-1].strip() if ": " in match[0] else match[0].strip(), "")
    return None


def first_error_meaning(first: FirstError | None, lang: str) -> str:
    """What the compiler's first error (first_error) usually means (catalogue_gcc), or ''."""
    return explain(first.message, lang) if first else ""


def compile_error_summary(output: str, lang: str) -> str:
    """One sentence of the first error: 'Line 52: expected ...' (or the compiler's words as they are)."""
    first = first_error(output)
    if first is None:
        return catalogue.phrase("compile_error", lang)
    where = catalogue.phrase("compile_error_line", lang, line=first.line) if first.line else ""
    return catalogue.phrase("compile_error_first", lang, where=where, message=first.message)


def status_message(report: Report, lang: str, with_stop: bool = True) -> str:
    """What the grading came to, in one or two sentences, the same on every surface (the JSON
    result's ``message``, the page's banner, beside the score): the parts that lost points, the
    compiler's first error, or why the file was not graded; first, unless ``with_stop`` is
    false (a banner that shows it on a line of its own), a program that stops when run."""
    if report.status is Status.COMPILE_ERROR:
        return compile_error_summary(printable(report.compiler_output), lang)
    if report.status is Status.REJECTED:
        return catalogue.phrase("rejected", lang, reason=report.reason)
    if report.status is Status.INTERNAL_ERROR:
        return catalogue.phrase("internal_error", lang, reason=report.reason)
    stopped, stubs = stopped_sentence(report, lang), stubs_sentence(report, lang)
    shown_stop = stopped if with_stop else ""
    stub_ids = set(stub_parts(report))
    separator = "、" if lang == "ja" else ", "
    lost = [catalogue.part_title(p.id, lang) for p in report.parts if p.score < p.max_score and p.id not in stub_ids]
    noted = [catalogue.part_title(p.id, lang) for p in report.parts if p.diagnoses and p.id not in stub_ids]
    if lost:
        said = catalogue.phrase("graded_lost", lang, parts=separator.join(lost))
    elif noted and not stopped:
        said = catalogue.phrase("graded_notes", lang, parts=separator.join(noted))
    else:
        said = "" if stopped or stubs else catalogue.phrase("all_correct", lang)
    return ("" if lang == "ja" else " ").join(x for x in (shown_stop, stubs, said) if x)


def table_heads(lang: str) -> tuple[str, str, str]:
    """The score table's column heads: part, points, scenarios passed."""
    return tuple(catalogue.phrase(f"table_{name}", lang) for name in ("part", "points", "passed"))


def diagnosis_heading(part: str, code: str, lang: str) -> str:
    """A diagnosis's heading: the part's title and the diagnosis's ('Bézier ...: Control points ...')."""
    return catalogue.phrase("diagnosis_heading", lang, part=catalogue.part_title(part, lang),
                            title=catalogue.title(code, lang))


@dataclass(frozen=True)
class DiagnosisWords:
    """A diagnosis as every surface lays it out: the heading, what is wrong in one sentence, the
    numbers that show it, the hint on a line of its own, then the details (the scenarios it
    was seen in, the C++ that shows the same numbers)."""

    heading: str
    what: str
    numbers: tuple[str, ...]
    hint: str  # "Hint: ..." or ""
    scenarios: str  # "Scenarios affected: ..." or ""
    reproduce: tuple[str, ...]  # lines of C++, or none


def diagnosis_words(part: str, d: Diagnosis, lang: str) -> DiagnosisWords:
    """The words of one diagnosis (message() joins them into the contract's one paragraph)."""
    facts = _facts(d, lang)
    numbers = [where(d.location, lang)] if d.location is not None else []
    pattern = facts.get("pattern")
    if pattern in catalogue.PATTERNS:
        numbers.append(catalogue.pattern_text(pattern, lang))
    hint = catalogue.hint(d.code, lang, **facts)
    return DiagnosisWords(
        diagnosis_heading(part, d.code, lang), catalogue.what(d.code, lang, **facts), tuple(numbers),
        catalogue.phrase("hint", lang, hint=hint) if hint else "",
        catalogue.phrase("scenarios", lang, scenarios=", ".join(d.scenarios)) if len(d.scenarios) > 1 else "",
        tuple(reproduction(part, d.location, lang)) if d.location else ())


def stub_parts(report: Report) -> list[str]:
    """The parts still the template's stub (PartResult.is_stub), in the report's order."""
    return [p.id for p in report.parts if p.is_stub]


def stubs_sentence(report: Report, lang: str) -> str:
    """'4 parts are still the template's: ...', or ''."""
    stubs = stub_parts(report)
    if not stubs:
        return ""
    separator = "、" if lang == "ja" else ", "
    return catalogue.phrase("still_the_template", lang, count=len(stubs),
                            parts=separator.join(catalogue.part_title(p, lang) for p in stubs))


def explained(report: Report) -> list[tuple[str, Diagnosis]]:
    """The diagnoses each surface shows in full: all but the stubs'."""
    stubs = set(stub_parts(report))
    return [(p.id, d) for p in report.parts if p.id not in stubs for d in p.diagnoses]


def partial_credit_applies(report: Report) -> bool:
    """Whether a part got some of its points but not all (the note on how points are shared)."""
    return report.status is Status.GRADED and any(0 < p.score < p.max_score for p in report.parts)


def message_parts(d: Diagnosis, lang: str) -> list[str]:
    """The sentences of a diagnosis, a group each: what, where (and where the wrong values are,
    when that is a clue), which scenarios, the hint."""
    words = diagnosis_words(d.part, d, lang)
    return [x for x in (words.what, *words.numbers, words.scenarios, words.hint) if x]


def message(d: Diagnosis, lang: str) -> str:
    """The whole message of a diagnosis, in one paragraph."""
    return ("" if lang == "ja" else " ").join(message_parts(d, lang))


def notices(report: Report, lang: str) -> list[str]:
    """Lines every report starts with: an unsafe sandbox is never silent."""
    return [catalogue.phrase("unsafe_sandbox", lang)] if report.sandbox == SandboxMode.RLIMITS_ONLY.value else []


# C0 and C1 control characters (terminal escapes: ESC, CSI), DEL, and Unicode's line and
# paragraph separators, which some readers take for line ends
CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u2028\u2029]")


def printable(text: str) -> str:
    """Text from a run (or a file name) without control characters: each becomes '?';
    line ends (\\n) and tabs stay. '\\r' goes too: a reader that splits on CRLF when it
    finds one must see the same lines as one that splits on LF."""
    return CONTROL.sub("?", text)


def one_line(text: str) -> str:
    """printable(), on one line: line ends and tabs become spaces."""
    return printable(text).replace("\n", " ").replace("\t", " ")


SENTENCE_ENDS = ("。", "．", ". ", "；", "; ")
PHRASE_ENDS = ("、", "，", ", ", " ")


def shortened(text: str, limit: int) -> str:
    """``text`` in at most about ``limit`` characters, never cut inside a word: whole sentences
    where one ends in the second half of the limit, else up to a phrase's end (a comma, a
    space), with "…" where something was left out."""
    if len(text) <= limit:
        return text
    head = text[:limit]
    for ends in (SENTENCE_ENDS, PHRASE_ENDS):
        cut = max(head.rfind(end) + len(end.rstrip()) for end in ends)
        if cut > limit // 2:
            return head[:cut].rstrip(" ,、，;；") + "…"
    return head + "…"


def quoted(text: str) -> list[str]:
    """Student-controlled text, each line behind '>' and without NULs or other control characters."""
    return [">" + line for line in printable(text).rstrip().split("\n")] if text.strip() else []


POSITION_FUNCTIONS = {"linear": "InterpolatePositionLinear", "hermite": "InterpolatePositionHermite",
                      "bezier": "InterpolatePositionBezier", "bspline": "InterpolatePositionBSpline"}
ORIENTATION_FUNCTIONS = {"euler": "InterpolateOrientationEuler", "slerp": "InterpolateOrientationSlerp"}


def _number(x: float) -> str:
    text = f"{x + 0.0:.6g}"  # + 0.0: no "-0"
    return text if any(c in text for c in ".e") else text + ".0"


def reproduction(part: str, location: Location, lang: str) -> list[str]:
    """Lines of C++ a student pastes into their own main to see the same numbers: the scenario's
    keys (orientations as yaw, pitch, roll in degrees), the call at (seg, s), and a printf with
    the expected values beside it. Empty where there is nothing to call (playback)."""
    function = POSITION_FUNCTIONS.get(part) or ORIENTATION_FUNCTIONS.get(part)
    if not function or not location.keys or location.seg is None:
        return []
    lines = ["auto key = [](float t, float x, float y, float z, float yaw, float pitch,",
             "              float roll) {",
             "    glm::mat3 m = ConvEulerToMat(glm::radians(yaw), glm::radians(pitch),",
             "                                 glm::radians(roll));",
             "    return Keyframe{t, glm::vec3(x, y, z), m};",
             "};",
             f"std::vector<Keyframe> keys = {{  // {location.scenario}"]
    for k in location.keys:
        angles = (math.degrees(a) for a in geometry.matrix_to_euler(k.matrix))
        lines.append("    key(" + ", ".join(_number(x) for x in (k.time, *k.pos, *angles)) + "),")
    lines.append("};")
    expected = catalogue.phrase("reproduce_expected", lang)
    colon = catalogue.phrase("colon", lang)
    s = _number(location.s) + "f"
    if part in POSITION_FUNCTIONS:
        e = location.expected.values
        lines += [f"glm::vec3 p = {function}(keys, {location.seg}, {s});",
                  'printf("%f %f %f\\n", p.x, p.y, p.z);',
                  f"// {expected}{colon}{e[0]:.6f} {e[1]:.6f} {e[2]:.6f}"]
    else:
        yaw, pitch, roll = (math.degrees(a) for a in geometry.matrix_to_euler(np.array(location.expected.values).reshape(3, 3)))
        lines += [f"glm::mat3 m = {function}(keys, {location.seg}, {s});",
                  "float yaw, pitch, roll;",
                  "ConvMatToEuler(m, yaw, pitch, roll);",
                  'printf("%f %f %f\\n", glm::degrees(yaw), glm::degrees(pitch),',
                  "       glm::degrees(roll));",
                  f"// {expected}{colon}{yaw:.6f} {pitch:.6f} {roll:.6f}"]
    return lines
