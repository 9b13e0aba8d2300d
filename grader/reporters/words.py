"""Diagnoses in words: the one place that turns a Diagnosis's facts into sentences."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from .. import catalogue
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
    m = np.array(v).reshape(3, 3)
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(m) - 1) / 2))))
    axis = np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    if np.linalg.norm(axis) < 1e-9:
        w, vecs = np.linalg.eigh((m + m.T) / 2)  # 0 or 180 degrees: the axis is the eigenvector of 1
        axis = vecs[:, int(np.argmax(w))]
    axis = axis / (np.linalg.norm(axis) or 1.0)
    return catalogue.phrase("rotation", lang, angle=angle, x=axis[0], y=axis[1], z=axis[2])


def where(location: Location, lang: str) -> str:
    """The sentence that says where, what was expected and what came."""
    expected, got = show_value(location.expected, lang), show_value(location.got, lang)
    if location.frame is not None:
        text = catalogue.phrase("where_frame", lang, scenario=location.scenario, frame=location.frame,
                                clock_ms=location.clock_ms, expected=expected, got=got)
    else:
        text = catalogue.phrase("where", lang, scenario=location.scenario, seg=location.seg, s=location.s,
                                expected=expected, got=got)
    if location.model_error is not None and location.model_error > 0:
        text += ("" if lang == "ja" else " ") + catalogue.phrase("model_error", lang, model_error=location.model_error)
    return text


def value_lines(d: Diagnosis, lang: str) -> list[str]:
    """Expected and got, one a line, for a preformatted block."""
    if d.location is None:
        return []
    labels = ("expected", "got     ") if lang == "en" else ("期待値", "実際   ")
    return [f"{labels[0]}: {show_value(d.location.expected, lang)}", f"{labels[1]}: {show_value(d.location.got, lang)}"]


def _facts(d: Diagnosis, lang: str) -> dict:
    facts = dict(d.facts)
    if "detail" in facts:
        facts["detail"] = catalogue.failure_text(str(facts["detail"]), lang)
    if "direction" in facts:
        facts["direction"] = catalogue.phrase(f"direction_{facts['direction']}", lang)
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


def first_error(output: str) -> FirstError | None:
    """The first error in the compiler's output (g++'s 'FILE:LINE:COL: error: ...', or the
    linker's 'undefined reference'), with the line of code g++ quotes after it."""
    match = GCC_ERROR.search(output)
    if match:
        line = int(match["line"])
        quoted_code = re.compile(rf"^\s*{line} \| (.*)$", re.M).search(output, match.end())
        return FirstError(line, match["message"].strip(), quoted_code[1].rstrip() if quoted_code else "")
    match = LINKER_ERROR.search(output)
    if match:
        return FirstError(None, match[0].split(": ", 1)[-1].strip() if ": " in match[0] else match[0].strip(), "")
    return None


def compile_error_summary(output: str, lang: str) -> str:
    """One sentence of the first error: 'Line 52: expected ...' (or the compiler's words as they are)."""
    first = first_error(output)
    if first is None:
        return catalogue.phrase("compile_error", lang)
    where = catalogue.phrase("compile_error_line", lang, line=first.line) if first.line else ""
    return catalogue.phrase("compile_error_first", lang, where=where, message=first.message)


def status_message(report: Report, lang: str) -> str:
    """What the grading came to, in one or two sentences, the same on every surface (the JSON
    result's ``message``, the page's banner, beside the score): the parts that lost points, the
    compiler's first error, or why the file was not graded."""
    if report.status is Status.COMPILE_ERROR:
        return compile_error_summary(printable(report.compiler_output), lang)
    if report.status is Status.REJECTED:
        return catalogue.phrase("rejected", lang, reason=report.reason)
    if report.status is Status.INTERNAL_ERROR:
        return catalogue.phrase("internal_error", lang, reason=report.reason)
    separator = "、" if lang == "ja" else ", "
    lost = [catalogue.part_title(p.id, lang) for p in report.parts if p.score < p.max_score]
    noted = [catalogue.part_title(p.id, lang) for p in report.parts if p.diagnoses]
    if lost:
        return catalogue.phrase("graded_lost", lang, parts=separator.join(lost))
    if noted:
        return catalogue.phrase("graded_notes", lang, parts=separator.join(noted))
    return catalogue.phrase("all_correct", lang)


def message_parts(d: Diagnosis, lang: str) -> list[str]:
    """The sentences of a diagnosis, a group each: what, where, which scenarios, where the
    wrong values are (when that is a clue), the hint."""
    parts = [catalogue.what(d.code, lang, **_facts(d, lang))]
    if d.location is not None:
        parts.append(where(d.location, lang))
    if len(d.scenarios) > 1:
        parts.append(catalogue.phrase("scenarios", lang, scenarios=", ".join(d.scenarios)))
    pattern = dict(d.facts).get("pattern")
    if pattern in catalogue.PATTERNS:
        parts.append(catalogue.pattern_text(pattern, lang))
    hint = catalogue.hint(d.code, lang)
    if hint:
        parts.append(catalogue.phrase("hint", lang, hint=hint))
    return parts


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


def quoted(text: str) -> list[str]:
    """Student-controlled text, each line behind '>' and without NULs or other control characters."""
    return [">" + line for line in printable(text).rstrip().split("\n")] if text.strip() else []
