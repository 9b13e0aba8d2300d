"""A report for a terminal: a score table, then each diagnosis in full."""

from __future__ import annotations

import textwrap
import unicodedata

from .. import catalogue
from ..result import Report, Status
from .words import compiler_errors, message, notices, one_line, printable, quoted


def _points(x: float) -> str:
    return f"{x:g}"


def _width(text: str) -> int:
    """Columns on a terminal: East Asian wide characters take two."""
    return sum(2 if unicodedata.east_asian_width(c) in "WF" else 1 for c in text)


def _pad(text: str, width: int) -> str:
    return text + " " * (width - _width(text))


def render(report: Report, lang: str) -> str:
    """The text report."""
    lines = [f"kfgrade: {one_line(report.file)}  {report.status.value}  {_points(report.score)} / {_points(report.max_score)}",
             *notices(report, lang), ""]
    if report.status is Status.COMPILE_ERROR:
        lines += [catalogue.phrase("compile_error", lang), ""]
        lines += ["    " + line for line in compiler_errors(printable(report.compiler_output))]
        return "\n".join(lines) + "\n"
    if report.status is not Status.GRADED:
        key = "rejected" if report.status is Status.REJECTED else "internal_error"
        return "\n".join(lines + [printable(catalogue.phrase(key, lang, reason=report.reason))]) + "\n"
    width = max(_width(catalogue.part_title(p.id, lang)) for p in report.parts)
    for p in report.parts:
        passed = sum(s.passed for s in p.scenarios)
        counts = catalogue.phrase("scenarios_passed", lang, passed=passed, total=len(p.scenarios)) if p.scenarios else ""
        mark = "ok" if not p.diagnoses else "!!"
        lines.append(f"  {mark} {_pad(catalogue.part_title(p.id, lang), width)}  {_points(p.score):>5} / "
                     f"{_points(p.max_score):<3}  {counts}")
    if any(p.diagnoses and p.max_score for p in report.parts):
        lines += ["", *textwrap.wrap(catalogue.phrase("partial_credit", lang), 100 if lang == "en" else 50)]
    for p in report.parts:
        for d in p.diagnoses:
            lines += ["", f"[{d.code}]"]
            lines += textwrap.wrap(message(d, lang), 100, initial_indent="  ", subsequent_indent="  ")
    if all(not p.diagnoses for p in report.parts):
        lines += ["", catalogue.phrase("all_correct", lang)]
    if report.program_output:
        lines += ["", catalogue.phrase("program_output", lang, size=len(report.program_output.encode())),
                  *("  " + line for line in quoted(report.program_output)[:40])]
    return "\n".join(lines) + "\n"
