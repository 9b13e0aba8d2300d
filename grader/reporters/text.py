"""A report for a terminal: the headline, a program that stops said first, a score table,
the stubs in one line, then each diagnosis (what, the numbers, the hint on its own line,
the scenarios, the C++ to paste); every line within the terminal's width by display width
(wrapping.py), 80 columns when it cannot be told, down to 40 (a narrow table, code broken
only between tokens)."""

from __future__ import annotations

import re

from .. import catalogue
from ..result import Report, Status
from .words import (compile_error_summary, compiler_errors, diagnosis_words, explained, first_error,
                    first_error_meaning, notices, one_line, partial_credit_applies, printable, quoted,
                    stopped_sentence, stubs_sentence, table_heads)
from .wrapping import NO_BREAK, terminal_width, width, wrap, wrap_code

NARROWEST = 40


def _points(x: float) -> str:
    return f"{x:g}"


def _pad(text: str, columns: int) -> str:
    return text + " " * (columns - width(text))


CODE_LINE = re.compile(r"^\s*\d* \|")  # g++'s quoted source line and the caret line under it
SOURCE_LINE = re.compile(r"^\s*\d+ \|")  # the quoted source line itself
CARET = re.compile(r"^\s* \| *[~^]*\^")


def _cut(line: str, columns: int) -> str:
    while width(line) > columns:
        line = line[:-1]
    return line


def _code_lines(lines: list[str], columns: int, indent: str = "") -> list[str]:
    """Compiler lines: a quoted line of code and its caret and fix-it lines move left together
    until the caret is on screen (… where the line was cut), then are cut at the width; the
    compiler's sentences are wrapped."""
    out, block = [], []

    def flush() -> None:
        caret = next((line.index("^") for line in block if CARET.match(line)), 0)
        bar = block[0].index("|") + 2 if block and "|" in block[0] else 0
        shift = max(0, caret - bar - (columns - len(indent) - bar) * 2 // 3)
        for line in block:
            if shift and len(line) > bar:
                head, rest = line[:bar], line[bar + shift:]
                line = head + ("…" if SOURCE_LINE.match(line) else " ") + rest
            out.append(_cut(indent + line, columns))
        block.clear()

    for line in lines:
        line = line.expandtabs()
        if CODE_LINE.match(line):
            if block and SOURCE_LINE.match(line):
                flush()
            block.append(line)
            continue
        flush()
        out += wrap(line, columns, indent, indent + "  ")
    flush()
    return out


def _right(text: str, columns: int) -> str:
    return " " * (columns - width(text)) + text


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
        rows = [f"      {_pad(head_part, title_columns)}  {_right(head_points, points_columns)}  {head_scenarios}"]
        for mark, title, score, count in zip(marks, titles, points, counts):
            rows.append(f"  {mark}  {_pad(title, title_columns)}  {_right(score, points_columns)}  {count}".rstrip())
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
    meaning = first_error_meaning(first, lang)
    if meaning:
        lines += ["", *wrap(catalogue.phrase("compile_error_meaning", lang) + ("" if lang == "ja" else " ") + meaning,
                            columns)]
    lines += ["", *wrap(catalogue.phrase("compile_error_rest", lang) + ("：" if lang == "ja" else ":"), columns)]
    return lines + _code_lines(compiler_errors(output), columns, "    ")


def render(report: Report, lang: str, columns: int | None = None) -> str:
    """The text report, wrapped to ``columns`` (default: the terminal's; never under 40)."""
    columns = max(NARROWEST, columns or terminal_width())
    status = catalogue.status_title(report.status.value, lang)
    score = (f"{_points(report.score)} / {_points(report.max_score)}" if report.status is Status.GRADED
             else catalogue.phrase("no_score_yet", lang))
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
        for line in quoted(report.program_output.expandtabs())[:40]:
            lines += wrap(line, columns, "  ", "  >")
    return "\n".join(lines) + "\n"
