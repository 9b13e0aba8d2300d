"""The JSON result of CONTRACT.md (schema_version 1), with optional fields added."""

from __future__ import annotations

import json

from .. import catalogue
from ..result import Diagnosis, Report
from .words import message, reproduction, status_message


def diagnosis(part: str, d: Diagnosis, lang: str) -> dict:
    """A diagnosis: the contract's code and message, its title, its scenarios, and, where it
    was seen in a function's sample, the C++ that shows the same numbers (``reproduce``)."""
    out = {"code": d.code, "title": catalogue.title(d.code, lang), "message": message(d, lang),
           "scenarios": list(d.scenarios)}
    code = reproduction(part, d.location, lang) if d.location else []
    if code:
        out["reproduce"] = "\n".join(code)
    return out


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
    if report.program_output:
        out["program_output"] = report.program_output
    return out


def render(report: Report, lang: str) -> str:
    """The JSON text, one object, stable key order."""
    return json.dumps(to_dict(report, lang), ensure_ascii=False, indent=2) + "\n"
