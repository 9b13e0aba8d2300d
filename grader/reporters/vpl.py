"""Moodle VPL's evaluation protocol: a comment block with a title per part, then the
grade line, last and alone. Anything the student's code wrote (the compiler's
echo of their source included) is quoted with '>' so that it can never be read
as a grade or a comment marker."""

from __future__ import annotations

from .. import catalogue
from ..result import Report, Status
from .words import compiler_errors, message, notices, quoted


def render(report: Report, lang: str) -> str:
    """The VPL output."""
    lines = ["<|--", *("-" + n for n in notices(report, lang))]
    if report.status is Status.COMPILE_ERROR:
        lines += ["-" + catalogue.phrase("compile_error", lang), *quoted("\n".join(compiler_errors(report.compiler_output)))]
    elif report.status is not Status.GRADED:
        key = "rejected" if report.status is Status.REJECTED else "internal_error"
        lines.append("-" + catalogue.phrase(key, lang, reason=report.reason))
    else:
        for p in report.parts:
            lines.append(f"-{catalogue.part_title(p.id, lang)} ({p.score:g} / {p.max_score:g})")
            for d in p.diagnoses:
                lines.append(f"{d.code}: {message(d, lang)}")
        if report.program_output:
            lines += ["-" + catalogue.phrase("program_output", lang, size=len(report.program_output.encode())),
                      *quoted(report.program_output)]
    lines += ["--|>", f"Grade :=>>{report.score:g}"]
    return "\n".join(lines) + "\n"
