"""A report for a terminal: a score table, then each diagnosis in full, every line within
the terminal's width by display width (wrapping.py), 80 columns when it cannot be told."""

from __future__ import annotations

import re

from .. import catalogue
from ..result import Report, Status
from .words import (compile_error_summary, compiler_errors, diagnosis_heading, first_error, message_parts, notices,
                    one_line, printable, quoted, reproduction, table_heads)
from .wrapping import terminal_width, width, wrap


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


def _table(report: Report, lang: str) -> list[str]:
    """The parts, a row each: a mark (ok, or !! where something is wrong), title, points, scenarios."""
    titles = [catalogue.part_title(p.id, lang) for p in report.parts]
    head_part, head_points, head_scenarios = table_heads(lang)
    title_columns = max(width(t) for t in [*titles, head_part])
    points = [f"{_points(p.score)} / {_points(p.max_score)}" for p in report.parts]
    points_columns = max(width(x) for x in [*points, head_points])
    rows = [f"      {_pad(head_part, title_columns)}  {head_points:>{points_columns}}  {head_scenarios}"]
    for p, title, score in zip(report.parts, titles, points):
        passed = sum(s.passed for s in p.scenarios)
        mark = "ok" if not p.diagnoses and p.score == p.max_score else "!!"
        counts = f"{passed} / {len(p.scenarios)}" if p.scenarios else ""
        rows.append(f"  {mark}  {_pad(title, title_columns)}  {score:>{points_columns}}  {counts}".rstrip())
    return rows


def render(report: Report, lang: str, columns: int | None = None) -> str:
    """The text report, wrapped to ``columns`` (default: the terminal's)."""
    columns = columns or terminal_width()
    status = catalogue.status_title(report.status.value, lang)
    lines = wrap(f"kfgrade: {one_line(report.file)}  {status}  {_points(report.score)} / {_points(report.max_score)}",
                 columns, subsequent_indent="  ")
    for notice in notices(report, lang):
        lines += wrap(notice, columns)
    lines.append("")
    if report.status is Status.COMPILE_ERROR:
        output = printable(report.compiler_output)
        lines += wrap(compile_error_summary(output, lang), columns)
        first = first_error(output)
        if first and first.code:
            lines += _code_lines([f"{first.line:>5} | {first.code}"], columns)
        lines += ["", *wrap(catalogue.phrase("compile_error_rest", lang) + ("：" if lang == "ja" else ":"), columns)]
        lines += _code_lines(compiler_errors(output), columns, "    ")
        return "\n".join(lines) + "\n"
    if report.status is not Status.GRADED:
        key = "rejected" if report.status is Status.REJECTED else "internal_error"
        return "\n".join(lines + wrap(printable(catalogue.phrase(key, lang, reason=report.reason)), columns)) + "\n"
    lines += _table(report, lang)
    if any(p.diagnoses and p.max_score for p in report.parts):
        lines += ["", *wrap(catalogue.phrase("partial_credit", lang), columns)]
    for p in report.parts:
        for d in p.diagnoses:
            heading = f"* {diagnosis_heading(p.id, d.code, lang)}  [{d.code}]"
            lines += ["", *wrap(heading, columns, "", "  ")]
            for part in message_parts(d, lang):
                lines += wrap(part, columns, "  ")
            code = reproduction(p.id, d.location, lang) if d.location else []
            if code:
                lines += ["", *wrap(catalogue.phrase("reproduce", lang), columns, "  "), *("    " + c for c in code)]
    if all(not p.diagnoses for p in report.parts):
        lines += ["", catalogue.phrase("all_correct", lang)]
    if report.program_output:
        lines += ["", *wrap(catalogue.phrase("program_output", lang, size=len(report.program_output.encode())), columns)]
        for line in quoted(report.program_output)[:40]:
            lines += wrap(line, columns, "  ", "  >")
    return "\n".join(lines) + "\n"
