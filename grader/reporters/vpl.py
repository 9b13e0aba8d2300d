"""Moodle VPL's evaluation protocol: a comment block with a title per part, then the
grade line, last and alone. Anything the student's code wrote (the compiler's
echo of their source included) is quoted with '>' so that it can never be read
as a grade or a comment marker. Every other line is the grader's own words, which
may still hold facts from outside (a submitted file's name): each is put on one
line without control characters, and one that would read as a marker, a title or a
grade is quoted too. The output has no '\r' at all, so that Moodle's parsers, which
split on CRLF wherever the text has one, read the lines this module wrote."""

from __future__ import annotations

import re

from .. import catalogue
from ..result import PartResult, Report, Status
from .words import (compiler_errors, diagnosis_words, explained, first_error, first_error_meaning, notices,
                    one_line, partial_credit_applies, quoted, stopped_program, stopped_sentence, stubs_sentence,
                    value_lines)

MARKER = re.compile(r"^[ \t]*(-|>|<\|--|--\|>|Comment :=>>|Grade :=>>)")
SIMPLE_NAME = re.compile(r"[\w.-]{1,100}\.(cpp|cc|cxx|C)")


def _own(text: str) -> str:
    """A plain comment line of the grader's words: one line, and never a marker."""
    line = one_line(text)
    return ">" + line if MARKER.match(line) else line


def as_submitted(compiler_output: str, file_name: str) -> str:
    """The compiler's words with the file under the name it was submitted as (the build calls it
    keyframe_sample.cpp), so that VPL, which links only the names of the submitted files, links
    each FILE:LINE to the line in its editor."""
    if not SIMPLE_NAME.fullmatch(file_name):
        return compiler_output
    return re.sub(r"(?m)^keyframe_sample\.cpp([:(])", lambda m: file_name + m[1], compiler_output)


def _title(text: str) -> str:
    return "-" + one_line(text)


def scaled(report: Report, grade_range: tuple[float, float] | None) -> float:
    """The score in VPL's grade range (VPL_GRADEMIN..VPL_GRADEMAX), or as it is."""
    if grade_range is None or report.max_score <= 0:
        return report.score
    low, high = grade_range
    return round(low + (high - low) * report.score / report.max_score, 2)


def _part_title(p: PartResult, lang: str) -> str:
    """A part's title, marked where it lost points (a collapsed list shows where they went)."""
    mark = "✓" if p.score >= p.max_score and not p.diagnoses else "✗"
    return _title(f"{mark} {catalogue.part_title(p.id, lang)} ({p.score:g} / {p.max_score:g})")


def _total(report: Report, lang: str, grade_range: tuple[float, float] | None) -> str:
    """The first title: the total, and the activity's grade where it is scaled; a program that
    stops when run says so here too (the collapsed list shows only titles)."""
    if grade_range is None:
        total = catalogue.phrase("vpl_total_title", lang, score=report.score, max_score=report.max_score)
    else:
        total = catalogue.phrase("vpl_total", lang, score=report.score, max_score=report.max_score,
                                 grade=scaled(report, grade_range), grade_max=grade_range[1])
    return _title(total + (catalogue.phrase("vpl_total_stopped", lang) if stopped_program(report) else ""))


def render(report: Report, lang: str, grade_range: tuple[float, float] | None = None, with_grade: bool = True) -> str:
    """The VPL output; the grade is scaled into ``grade_range`` when given, and left out
    where it would be wrong (the grader could not grade). A graded file's first title is the
    total, then what holds for the whole file (a program that stops, the stubs, how points
    are shared), then a title a part, marked where it lost points."""
    lines = ["<|--"]
    if report.status is Status.COMPILE_ERROR:
        lines += [_title(n) for n in notices(report, lang)]
        # A title is the grader's words only: the compiler's echo of the student's code is quoted.
        output = as_submitted(report.compiler_output, report.file)
        first = first_error(output)
        if first and first.line:  # FILE:LINE as VPL links it to its editor (vplutil.js genFileLinks)
            lines.append(_title(catalogue.phrase("compile_error_at", lang, line=first.line)))
            lines += quoted(f"{report.file}:{first.line}: {first.message}\n" + "\n".join(first.quoted))
        else:
            lines.append(_title(catalogue.phrase("compile_error", lang)))
        meaning = first_error_meaning(first, lang)
        if meaning:
            lines.append(_own(catalogue.phrase("compile_error_meaning", lang) + ("" if lang == "ja" else " ") + meaning))
        lines += [_title(catalogue.phrase("compile_error_rest", lang)), *quoted("\n".join(compiler_errors(output)))]
    elif report.status is Status.REJECTED:
        lines += [_title(n) for n in notices(report, lang)]
        lines.append(_title(catalogue.phrase("rejected", lang, reason=report.reason)))
    elif report.status is Status.INTERNAL_ERROR:
        lines += [_title(n) for n in notices(report, lang)]
        lines.append(_title(report.reason))
    else:
        lines.append(_total(report, lang, grade_range))
        lines += [_title(n) for n in notices(report, lang)]  # an unsafe sandbox: a title of its own
        for sentence in (stopped_sentence(report, lang), stubs_sentence(report, lang)):
            if sentence:
                lines.append(_own(sentence))
        if partial_credit_applies(report):
            lines.append(_own(catalogue.phrase("partial_credit", lang)))
        shown = explained(report)
        for p in report.parts:
            lines.append(_part_title(p, lang))
            for part, d in shown:
                if part != p.id:
                    continue
                words = diagnosis_words(part, d, lang)
                lines.append(_own(catalogue.phrase("vpl_diagnosis", lang, title=catalogue.title(d.code, lang),
                                                   code=d.code, message=words.what)))
                lines += [_own(sentence) for sentence in words.numbers]
                lines += quoted("\n".join(value_lines(d, lang)))
                lines += [_own(sentence) for sentence in (words.hint, words.scenarios) if sentence]
        if report.program_output:
            lines += [_title(catalogue.phrase("program_output", lang, size=len(report.program_output.encode()))),
                      *quoted(report.program_output)]
    lines.append("--|>")
    if with_grade:
        lines.append(f"Grade :=>>{scaled(report, grade_range):g}")
    return "\n".join(lines) + "\n"
