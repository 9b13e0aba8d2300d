"""The JSON result of CONTRACT.md (schema_version 1), with optional fields added."""

from __future__ import annotations

import json

from .. import catalogue
from ..result import Report
from .words import message, status_message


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
                "diagnoses": [{"code": d.code, "title": catalogue.title(d.code, lang), "message": message(d, lang),
                               "scenarios": list(d.scenarios)} for d in p.diagnoses],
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
