"""The JSON result of CONTRACT.md (schema_version 1), with optional fields added."""

from __future__ import annotations

import json

from .. import catalogue
from ..result import Diagnosis, Report, Status
from .words import (diagnosis_words, first_error, first_error_meaning, message, printable, status_message,
                    stopped_sentence, stub_parts, stubs_sentence)


def diagnosis(part: str, d: Diagnosis, lang: str) -> dict:
    """A diagnosis: the contract's code and message, its title, its scenarios, the message's
    pieces as every surface lays them out (``what``, ``numbers``, ``hint``, ``scenarios_text``),
    and, where it was seen in a function's sample, the C++ that shows the same numbers
    (``reproduce``)."""
    words = diagnosis_words(part, d, lang)
    out = {"code": d.code, "title": catalogue.title(d.code, lang), "message": message(d, lang),
           "scenarios": list(d.scenarios), "heading": words.heading, "what": words.what,
           "numbers": list(words.numbers), "hint": words.hint, "scenarios_text": words.scenarios}
    if words.reproduce:
        out["reproduce"] = "\n".join(words.reproduce)
    return out


def compile_error(report: Report, lang: str) -> dict | None:
    """The compiler's first error as a student reads it: its line, gcc's message, the quoted
    line with gcc's caret and fix-it lines, and what it usually means (or "")."""
    output = printable(report.compiler_output)
    first = first_error(output)
    if first is None:
        return None
    return {"line": first.line, "message": first.message, "quoted": "\n".join(first.quoted),
            "meaning": first_error_meaning(first, lang)}


def to_dict(report: Report, lang: str) -> dict:
    """The contract's object for a report."""
    out = {
        "schema_version": 1,
        "status": report.status.value,
        "score": report.score,
        "max_score": report.max_score,
        "parts": [
            {
                "id": p.id,
                "title": catalogue.part_title(p.id, lang),
                "score": p.score,
                "max_score": p.max_score,
                "diagnoses": [diagnosis(p.id, d, lang) for d in p.diagnoses],
                "scenarios": [{"name": s.name, "passed": s.passed, "public": s.public} for s in p.scenarios],
            }
            for p in report.parts
        ],
        "file": report.file,
        "lang": lang,
        "sandbox": report.sandbox,
    }
    out["status_title"] = catalogue.status_title(report.status.value, lang)
    out["message"] = status_message(report, lang)
    if report.reason:
        out["reason"] = report.reason
    if report.compiler_output:
        out["compiler_output"] = report.compiler_output
    if report.status is Status.COMPILE_ERROR and (first := compile_error(report, lang)):
        out["compile_error"] = first
    # said once for the whole file, first: the program that stops when run, the stubs
    if (stopped := stopped_sentence(report, lang)):
        out["warning"] = stopped
    if report.status is Status.GRADED and report.capped:
        out["score_cap"] = {"part": report.score_cap.part, "cap": report.score_cap.cap,
                            "parts_score": report.parts_score}
    if (stubs := stub_parts(report)):
        out["stub_parts"] = stubs
        out["stubs_message"] = stubs_sentence(report, lang)
    if report.program_output:
        out["program_output"] = report.program_output
    return out


def render(report: Report, lang: str) -> str:
    """The JSON text, one object, stable key order."""
    return json.dumps(to_dict(report, lang), ensure_ascii=False, indent=2) + "\n"
