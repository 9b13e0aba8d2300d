"""What a batch leaves in its output folder: grades.csv, the filled grading
worksheet, feedback.zip for Moodle, a JSON result per participant (and on request
Gradescope's and PrairieLearn's formats)."""

from __future__ import annotations

import csv
import json
import zipfile
from pathlib import Path

from .. import catalogue
from .intake import DEFAULT_TEAM_ID
from .store import StoredResult

GRADES_COLUMNS = ("participant_id", "name", "file", "status", "score", "max_score", "notes")
REPORT_NAME = "kfgrade_report.html"


FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")  # what a spreadsheet may run (OWASP, CSV injection)


def spreadsheet_text(text: str) -> str:
    """A cell of a file meant for spreadsheets: text a spreadsheet would take for a formula
    (names and file names come from the download) gets a leading apostrophe, shown as text."""
    return "'" + text if text.startswith(FORMULA_STARTS) else text


def write_grades_csv(results: list[StoredResult], path: Path, lang: str = "en") -> None:
    """One row per participant, by participant id; no cell a spreadsheet would run. A result
    that is no grade has no score, and its notes end with why it was not graded."""
    separator = catalogue.phrase("list_separator", lang)
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(GRADES_COLUMNS)
        for r in results:
            notes = list(r.notes)
            if not r.is_a_grade and r.result.get("reason") and r.result["reason"] not in notes:
                notes.append(str(r.result["reason"]))
            writer.writerow([r.participant_id, spreadsheet_text(r.name), spreadsheet_text(r.file or ""), r.status,
                             f"{r.score:g}" if r.is_a_grade else "", f"{r.max_score:g}",
                             spreadsheet_text(separator.join(notes))])


def write_results_json(results: list[StoredResult], folder: Path) -> None:
    """results/<participant id>.json: the contract's JSON."""
    folder.mkdir(parents=True, exist_ok=True)
    for r in results:
        (folder / f"{r.participant_id}.json").write_text(json.dumps(r.result, ensure_ascii=False, indent=2) + "\n",
                                                       encoding="utf-8")


def write_reports(results: list[StoredResult], folder: Path) -> dict[str, str]:
    """reports/<participant id>.html, each student's report beside the summary; returns the
    links to them, relative to the output folder."""
    folder.mkdir(parents=True, exist_ok=True)
    links = {}
    for r in results:
        (folder / f"{r.participant_id}.html").write_text(r.html, encoding="utf-8")
        links[r.participant_id] = f"{folder.name}/{r.participant_id}.html"
    return links


def write_feedback_zip(results: list[StoredResult], path: Path, lang: str = "en") -> list[str]:
    """`Full Name_12345_assignsubmission_file/kfgrade_report.html` for each participant: the
    first part of each path, split on '_', gives Moodle the participant id (a team's: the
    group id, and every member gets the file) and the plugin. The default team is left out:
    its folder has no id, and Moodle's importer skips students in no group. Returns the
    lines for the summary (in ``lang``)."""
    left_out = []
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for r in results:
            if r.team and r.participant_id == DEFAULT_TEAM_ID:
                left_out.append(r.name)
                continue
            info = zipfile.ZipInfo(f"{r.folder}/{REPORT_NAME}", date_time=(2026, 1, 1, 0, 0, 0))
            info.flag_bits |= 0x800  # UTF-8 names (Japanese names stay readable)
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, r.html.encode("utf-8"))
    return [catalogue.batch_word("zip_no_group", lang, name=name) for name in left_out]


def gradescope_results(result: dict, seconds: float | None = None) -> dict:
    """Gradescope's results.json for one result (gradescope-utils' JSON runner's rules): a
    test that lost any points, or of a file that was not graded, is `failed`; a part of no
    points is `failed` only where it was diagnosed. A compile error's output carries the
    compiler's words."""
    graded = result["status"] == "graded"

    def status(p: dict) -> str:
        return "passed" if graded and p["score"] >= p["max_score"] and not p["diagnoses"] else "failed"

    tests = [{"name": p["title"], "number": str(i + 1), "score": p["score"], "max_score": p["max_score"],
              "status": status(p), "visibility": "visible",
              "output": "\n".join(d["message"] for d in p["diagnoses"]), "tags": [p["id"]]}
             for i, p in enumerate(result["parts"])]
    output = result.get("message", result["status"])
    if result.get("compiler_output"):
        output += "\n\n" + result["compiler_output"]
    out = {"score": result["score"], "output": output, "output_format": "text", "visibility": "visible",
           "tests": tests}
    if seconds:
        out["execution_time"] = round(seconds, 2)  # seconds, as the autograder's own runs report it
    return out


def prairielearn_results(result: dict) -> dict:
    """PrairieLearn's external grader result for one result (score in 0..1): a file that could
    not be graded (a compile error, a rejected file, the grader's own failure) is
    `gradable: false`, which uses none of the student's attempts."""
    tests = [{"name": p["title"], "description": p["id"], "points": p["score"], "max_points": p["max_score"],
              "message": "\n".join(d["message"] for d in p["diagnoses"]), "output": ""} for p in result["parts"]]
    score = result["score"] / result["max_score"] if result["max_score"] else 0.0
    return {"gradable": result["status"] == "graded", "score": round(score, 4),
            "message": result.get("message", ""), "output": result.get("compiler_output", ""), "tests": tests}


def write_formats(results: list[StoredResult], folder: Path, formats: tuple[str, ...]) -> None:
    """results/<id>.gradescope.json and results/<id>.prairielearn.json, as asked for."""
    convert = {"gradescope": lambda r: gradescope_results(r.result, r.seconds),
               "prairielearn": lambda r: prairielearn_results(r.result)}
    for r in results:
        for name in formats:
            (folder / f"{r.participant_id}.{name}.json").write_text(
                json.dumps(convert[name](r), ensure_ascii=False, indent=2) + "\n", encoding="utf-8")
