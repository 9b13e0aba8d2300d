"""What a batch leaves in its output folder: grades.csv, the filled grading
worksheet, feedback.zip for Moodle, a JSON result per participant (and on request
Gradescope's and PrairieLearn's formats)."""

from __future__ import annotations

import csv
import io
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path

from .batch import StoredResult

GRADES_COLUMNS = ("participant_id", "name", "file", "status", "score", "max_score", "notes")
REPORT_NAME = "kfgrade_report.html"


FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")  # what a spreadsheet may run (OWASP, CSV injection)


def spreadsheet_text(text: str) -> str:
    """A cell of a file meant for spreadsheets: text a spreadsheet would take for a formula
    (names and file names come from the download) gets a leading apostrophe, shown as text."""
    return "'" + text if text.startswith(FORMULA_STARTS) else text


def write_grades_csv(results: list[StoredResult], path: Path) -> None:
    """One row per participant, by participant id; no cell a spreadsheet would run."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(GRADES_COLUMNS)
        for r in results:
            writer.writerow([r.participant_id, spreadsheet_text(r.name), spreadsheet_text(r.file or ""), r.status,
                             f"{r.score:g}", f"{r.max_score:g}", spreadsheet_text("; ".join(r.notes))])


def write_results_json(results: list[StoredResult], folder: Path) -> None:
    """results/<participant id>.json: the contract's JSON."""
    folder.mkdir(parents=True, exist_ok=True)
    for r in results:
        (folder / f"{r.participant_id}.json").write_text(json.dumps(r.result, ensure_ascii=False, indent=2) + "\n",
                                                       encoding="utf-8")


def write_feedback_zip(results: list[StoredResult], path: Path) -> None:
    """`Full Name_12345_assignsubmission_file/kfgrade_report.html` for each participant: the
    first part of each path, split on '_', gives Moodle the participant id and the plugin."""
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for r in results:
            info = zipfile.ZipInfo(f"{r.folder}/{REPORT_NAME}", date_time=(2026, 1, 1, 0, 0, 0))
            info.flag_bits |= 0x800  # UTF-8 names (Japanese names stay readable)
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, r.html.encode("utf-8"))


def feedback_comment(r: StoredResult) -> str:
    """The short feedback text for the worksheet's comments column, in the result's language:
    the score, each part's, and what went wrong by its titles (never the codes)."""
    from . import catalogue

    result = r.result
    lang = result.get("lang", "en") if result.get("lang") in catalogue.LANGS else "en"
    parts = [f"{p['title']} {p['score']:g}/{p['max_score']:g}" for p in result["parts"] if p["max_score"]]
    found = []
    for p in result["parts"]:
        for d in p["diagnoses"]:
            title = catalogue.phrase("diagnosis_heading", lang, part=p["title"], title=d.get("title", d["code"]))
            if title not in found:
                found.append(title)
    return catalogue.phrase("feedback_comment", lang, score=r.score, max_score=r.max_score,
                            parts=("、" if lang == "ja" else ", ").join(parts),
                            status="" if r.status == "graded" else catalogue.phrase(
                                "feedback_status", lang, status=catalogue.status_title(r.status, lang)),
                            found="".join(catalogue.phrase("feedback_found", lang, title=f) for f in found),
                            report=REPORT_NAME)


WORKSHEET_SEPARATORS = (",", ";", "\t", ":")  # those Moodle's upload form offers (csv_import_reader)
WORKSHEET_NEEDED = {"Identifier", "Grade", "Maximum Grade", "Last modified (grade)"}


@dataclass(frozen=True)
class Worksheet:
    """A grading worksheet as a person saved it: its rows, and how it was written."""

    rows: list[list[str]]
    encoding: str  # what it was read as: utf-8, utf-16 or cp932
    separator: str
    newline: str


def _decoded(raw: bytes) -> tuple[str, str] | None:
    """(text, encoding): UTF-8 (with or without BOM), UTF-16 (with BOM), else CP932 (Excel on
    Japanese Windows); None if it is none of them."""
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        try:
            return raw.decode("utf-16"), "utf-16"
        except UnicodeDecodeError:
            return None
    for encoding in ("utf-8-sig", "cp932"):
        try:
            return raw.decode(encoding), encoding.replace("-sig", "")
        except UnicodeDecodeError:
            continue
    return None


def read_worksheet(raw: bytes) -> Worksheet | str:
    """The worksheet, or why it cannot be one (a sentence for the summary): any encoding and
    separator Moodle's upload form offers, CRLF or LF; its separator is the one whose header
    has Moodle's columns."""
    decoded = _decoded(raw)
    if decoded is None:
        return "neither UTF-8, UTF-16 nor CP932 text"
    text, encoding = decoded
    newline = "\r\n" if "\r\n" in text else "\n"
    first = text.split("\n", 1)[0]
    for separator in WORKSHEET_SEPARATORS:
        header = next(csv.reader([first], delimiter=separator), [])
        if WORKSHEET_NEEDED <= {h.strip() for h in header}:
            rows = [[cell for cell in row] for row in csv.reader(io.StringIO(text), delimiter=separator)]
            rows[0] = [h.strip() for h in rows[0]]
            return Worksheet(rows, encoding, separator, newline)
    if not text.strip():
        return "empty"
    return "not a Moodle grading worksheet (its first line lacks " + ", ".join(sorted(WORKSHEET_NEEDED)) + ")"


SEPARATOR_NAMES = {",": "comma", ";": "semicolon", "\t": "tab", ":": "colon"}


def fill_worksheet(source: Path, results: list[StoredResult], target: Path) -> list[str]:
    """A copy of Moodle's grading worksheet with Grade and Feedback comments filled.

    Read as it was saved (read_worksheet: any encoding and separator, never a crash: what
    cannot be read is said), written as Moodle reads it best: UTF-8 with a BOM, the same
    columns in the same order and the same separator (the summary says which to choose at
    upload). Everything else is kept, notably `Last modified (grade)`: Moodle skips a row
    whose grade was changed in Moodle after that time (+60 s), which protects a later manual
    grade. The grade is scaled to the row's `Maximum Grade`. Rows that match no submission
    are listed. Returns the lines for the summary.
    """
    sheet = read_worksheet(source.read_bytes())
    if isinstance(sheet, str):
        return [f"{source.name}: {sheet}; not filled"]
    rows, header = sheet.rows, sheet.rows[0]
    col = {name: header.index(name) for name in header}
    by_id = {r.participant_id: r for r in results}
    notes, filled, unmatched = [], 0, []
    for number, row in enumerate(rows[1:], 2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) < len(header):
            notes.append(f"{source.name} line {number}: {len(row)} columns where the header has {len(header)}, "
                         "left as it was")
            continue
        identifier = row[col["Identifier"]]
        pid = identifier.replace("Participant", "").strip()
        r = by_id.get(pid)
        if r is None or (r.status == "rejected" and r.file is None):
            unmatched.append(identifier.strip() or f"line {number}")
            continue  # nothing was submitted to grade: the row stays as it was, for the marker
        try:
            maximum = float(row[col["Maximum Grade"]].replace(",", "."))
        except ValueError:
            notes.append(f"{pid}: no usable Maximum Grade, left as it was")
            continue
        grade = round(r.score / r.max_score * maximum, 2) if r.max_score else 0.0
        row[col["Grade"]] = f"{grade:.2f}"
        if "Feedback comments" in col:
            row[col["Feedback comments"]] = feedback_comment(r)
        if col.get("Grade can be changed") is not None and row[col["Grade can be changed"]].strip().lower() == "no":
            notes.append(f"{pid}: the worksheet says the grade cannot be changed (locked or overridden)")
        filled += 1
    out = io.StringIO()
    csv.writer(out, delimiter=sheet.separator, lineterminator=sheet.newline).writerows(rows)
    target.write_bytes(b"\xef\xbb\xbf" + out.getvalue().encode("utf-8"))
    notes.append(f"{target.name}: read as {sheet.encoding.upper()}, written as UTF-8; upload it with encoding UTF-8 "
                 f"and separator {SEPARATOR_NAMES[sheet.separator]}")
    if unmatched:
        notes.append(f"{len(unmatched)} worksheet row(s) without a graded submission were left as they were: "
                     + ", ".join(unmatched[:20]) + (", ..." if len(unmatched) > 20 else ""))
    return notes


def gradescope_results(result: dict) -> dict:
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
    return {"score": result["score"], "output": output, "output_format": "text", "visibility": "visible",
            "tests": tests}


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
    convert = {"gradescope": gradescope_results, "prairielearn": prairielearn_results}
    for r in results:
        for name in formats:
            (folder / f"{r.participant_id}.{name}.json").write_text(
                json.dumps(convert[name](r.result), ensure_ascii=False, indent=2) + "\n", encoding="utf-8")
