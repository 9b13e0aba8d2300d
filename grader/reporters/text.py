"""A report for a terminal: the headline, a program that stops said first, a score table,
the stubs in one line, then each diagnosis (what, the numbers, the hint on its own line,
the scenarios, the C++ to paste); every line within the terminal's width by display width
(wrapping.py), 80 columns when it cannot be told, down to 40 (a narrow table, code broken
only between tokens)."""

from __future__ import annotations

import re

from .. import catalogue
from ..result import Report, Status
from ..catalogue_gcc import explanations
from .words import (compile_error_summary, compiler_errors, diagnosis_words, explained, first_error, notices,
                    one_line, partial_credit_applies, printable, quoted, stopped_sentence, stubs_sentence,
                    table_heads)
from .wrapping import NO_BREAK, terminal_width, width, wrap, wrap_code

NARROWEST = 40


def _points(x: float) -> str:
    return f"{x:g}"


def _pad(text: str, columns: int) -> str:
    return text + " " * (columns - width(text))


CODE_LINE = re.compile(r"^\s*\d* \|")  # g++'s quoted source line and the caret line under it


def _code_lines(lines: list[str], columns: int, indent: str = "") -> list[str]:
    """Compiler lines: a quoted line of code (and its carets) is cut at the width, so that the
    carets stay under what they point at; the compiler's sentences are wrapped."""
    out = []
    for line in lines:
        if CODE_LINE.match(line):
            line = indent + line
            while width(line) > columns:
                line = line[:-1]
            out.append(line)
        else:
            out += wrap(line, columns, indent, indent + "  ")
    return out


def _table(report: Report, lang: str, columns: int) -> list[str]:
    """The parts, a row each: a mark (ok, or !! where something is wrong), title, points,
    scenarios passed; where that is wider than the terminal, two lines a part."""
    titles = [catalogue.part_title(p.id, lang) for p in report.parts]
    head_part, head_points, head_scenarios = table_heads(lang)
    title_columns = max(width(t) for t in [*titles, head_part])
    points = [f"{_points(p.score)} / {_points(p.max_score)}" for p in report.parts]
    points_columns = max(width(x) for x in [*points, head_points])
    marks = ["ok" if not p.diagnoses and p.score == p.max_score else "!!" for p in report.parts]
    counts = [f"{sum(s.passed for s in p.scenarios)} / {len(p.scenarios)}" if p.scenarios else "" for p in report.parts]
    if 6 + title_columns + 2 + points_columns + 2 + max(width(head_scenarios), 7) <= columns:
        rows = [f"      {_pad(head_part, title_columns)}  {head_points:>{points_columns}}  {head_scenarios}"]
        for mark, title, score, count in zip(marks, titles, points, counts):
            rows.append(f"  {mark}  {_pad(title, title_columns)}  {score:>{points_columns}}  {count}".rstrip())
        return rows
    rows = []
    for mark, title, score, count in zip(marks, titles, points, counts):
        rows += wrap(f"{mark}  {title}", columns, "", "    ")
        rows += wrap(f"{head_points} {score.replace(' ', NO_BREAK)}"
                     + (f"  {head_scenarios} {count.replace(' ', NO_BREAK)}" if count else ""), columns, "    ")
    return rows


def _compile_error(report: Report, lang: str, columns: int) -> list[str]:
    """The first error, its line of code with gcc's caret and fix-it lines, what it usually
    means, then the compiler's other errors."""
    output = printable(report.compiler_output)
    lines = wrap(compile_error_summary(output, lang), columns)
    first = first_error(output)
    if first and first.quoted:
        lines += _code_lines(list(first.quoted), columns, "  ")
    for sentence in explanations(output, lang)[:1]:
        lines += ["", *wrap(sentence, columns)]
    lines += ["", *wrap(catalogue.phrase("compile_error_rest", lang) + ("：" if lang == "ja" else ":"), columns)]
    return lines + _code_lines(compiler_errors(output), columns, "    ")


def render(report: Report, lang: str, columns: int | None = None) -> str:
    """The text report, wrapped to ``columns`` (default: the terminal's; never under 40)."""
    columns = max(NARROWEST, columns or terminal_width())
    status = catalogue.status_title(report.status.value, lang)
    score = (catalogue.phrase("no_score_yet", lang) if report.status is Status.COMPILE_ERROR
             else f"{_points(report.score)} / {_points(report.max_score)}")
    lines = wrap(f"kfgrade: {one_line(report.file)}  {status}  {score.replace(' ', NO_BREAK)}", columns,
                 subsequent_indent="  ")
    for notice in notices(report, lang):
        lines += wrap(notice, columns)
    stopped = stopped_sentence(report, lang)
    if stopped:
        lines += wrap("!! " + stopped, columns, "", "   ")
    lines.append("")
    if report.status is Status.COMPILE_ERROR:
        return "\n".join(lines + _compile_error(report, lang, columns)) + "\n"
    if report.status is not Status.GRADED:
        key = "rejected" if report.status is Status.REJECTED else "internal_error"
        return "\n".join(lines + wrap(printable(catalogue.phrase(key, lang, reason=report.reason)), columns)) + "\n"
    lines += _table(report, lang, columns)
    stubs = stubs_sentence(report, lang)
    if stubs:
        lines += ["", *wrap(stubs, columns)]
    if partial_credit_applies(report):
        lines += ["", *wrap(catalogue.phrase("partial_credit", lang), columns)]
    for part, d in explained(report):
        words = diagnosis_words(part, d, lang)
        lines += ["", *wrap(f"* {words.heading}  [{d.code}]", columns, "", "  ")]
        for sentence in (words.what, *words.numbers):
            lines += wrap(sentence, columns, "  ")
        if words.hint:
            lines += wrap("> " + words.hint, columns, "  ", "    ")
        if words.scenarios:
            lines += wrap(words.scenarios, columns, "  ")
        if words.reproduce:
            lines += ["", *wrap(catalogue.phrase("reproduce", lang), columns, "  ")]
            for code in words.reproduce:
                lines += wrap_code(code, columns, "    ")
    if all(not p.diagnoses for p in report.parts):
        lines += ["", catalogue.phrase("all_correct", lang)]
    if report.program_output:
        lines += ["", *wrap(catalogue.phrase("program_output", lang, size=len(report.program_output.encode())), columns)]
        for line in quoted(report.program_output)[:40]:
            lines += wrap(line, columns, "  ", "  >")
    return "\n".join(lines) + "\n"
