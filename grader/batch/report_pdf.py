"""The report PDF, the submission's second file (a report of only the changed parts): does
it quote the code of the functions the student changed, as submitted?

Every PDF of the submission is read (the first MAX_PDFS, largest first: a report, an
appendix of scans, an older draft), each by pypdf and compared in a child process of its
own with its own limits (the PDF and the program are untrusted data: a decompression bomb,
a parse that never ends or a text made to make the comparison slow costs that child only).
pypdf opens AES-encrypted PDFs through `cryptography` (its `crypto` extra): a PDF with only
an owner password, which Word's and Acrobat's "restrict editing" make, opens like any other.
The comparison is quoted_code's: code against code, comments and whitespace aside.

The PDFs are judged together: a definition quoted as submitted in any of them is found; one
quoted only with other code differs, and `differences` shows where (the function, the
program's line and the PDF's); `file` names the PDF that holds the code (the one quoting
most), so that a report beside a scanned appendix is judged by the report.

`status` is one of:
- `missing`: no PDF in the submission;
- `unreadable`: no PDF with text (a scan), or none that can be read;
- `matches`: every changed definition is quoted as submitted;
- `differs`: some function is quoted with other code than was submitted;
- `incomplete`: what is quoted matches, but some changed definitions are not quoted;
- `not_compared`: there is a PDF with text but no program to compare it with.
"""

from __future__ import annotations

import json
import re
import resource
import signal
import subprocess
import sys
import time

from ..changes import Definition, changed_definitions
from .quoted_code import MAX_DEFINITIONS, MAX_LINE_CHARS
from .quoted_code import compare as compare_code

MISSING, UNREADABLE, MATCHES, DIFFERS, INCOMPLETE, NOT_COMPARED = (
    "missing", "unreadable", "matches", "differs", "incomplete", "not_compared")
MAX_PDF_BYTES = 16 << 20  # a report of a few pages is far less; intake reads no more
MAX_PDFS = 8  # PDFs of one submission checked (intake keeps the content of fewer: MAX_PDFS_READ)
MAX_TEXT_CHARS = 2_000_000
MIN_TEXT_CHARS = 20  # fewer, and the PDF has no text: a scan or a picture of the pages
CHILD_SECONDS = 30
CHECK_SECONDS = 60  # all of one submission's PDFs: those past it are not read (and said so)
CHILD_MEMORY = 1 << 30
COMPARISON_KEYS = ("functions_found", "functions_differing", "functions_missing")


def pdf_files(files: dict[str, bytes]) -> list[str]:
    """The submission's PDFs, by name (a zip's included), the likeliest report first."""
    pdfs = [n for n in files if n.lower().endswith(".pdf") and "__MACOSX" not in n]
    return sorted(pdfs, key=lambda n: (-len(files[n]) if files[n] else 0, n))


def _child_limits() -> None:
    resource.setrlimit(resource.RLIMIT_CPU, (CHILD_SECONDS, CHILD_SECONDS))
    resource.setrlimit(resource.RLIMIT_AS, (CHILD_MEMORY, CHILD_MEMORY))


def _in_child(request: dict, data: bytes) -> dict | None:
    """What the child answers to ``request`` about the PDF ``data``: {"timed_out": True} if it
    ran out of time, None if it failed otherwise (out of memory, a damaged file)."""
    message = json.dumps(request).encode() + b"\n" + data
    try:
        done = subprocess.run([sys.executable, "-m", "grader.batch.report_pdf"], input=message, capture_output=True,
                              timeout=CHILD_SECONDS * 2, preexec_fn=_child_limits)
    except subprocess.TimeoutExpired:
        return {"timed_out": True}
    if done.returncode in (-signal.SIGXCPU, -signal.SIGKILL):
        return {"timed_out": True}
    if done.returncode != 0:
        return None
    try:
        answer = json.loads(done.stdout[:MAX_TEXT_CHARS * 4].decode("utf-8"))
    except ValueError:
        return None
    return answer if isinstance(answer, dict) else None


def pdf_text(data: bytes) -> str | None:
    """The PDF's text (its pages' in order), or None if it cannot be read."""
    answer = _in_child({"text": True}, data)
    text = answer.get("text") if answer else None
    return text[:MAX_TEXT_CHARS] if isinstance(text, str) else None


class LockedPdf(Exception):
    """The PDF opens only with a password (a user password: not one of restricted editing)."""


def _extract(data: bytes) -> list[str]:
    """In the child: each page's text, through pypdf, no more than MAX_TEXT_CHARS in all."""
    import io
    import logging

    from pypdf import PdfReader

    logging.disable(logging.WARNING)  # pypdf warns about every odd object of a PDF made by hand
    reader = PdfReader(io.BytesIO(data))
    # A PDF "protected" with an owner password only (restricted editing) opens with the empty
    # user password; AES needs the `cryptography` package (pypdf[crypto]).
    if reader.is_encrypted and not reader.decrypt(""):
        raise LockedPdf
    pages, left = [], MAX_TEXT_CHARS
    for page in reader.pages:
        text = (page.extract_text() or "")[:left]
        pages.append(text)
        left -= len(text)
        if left <= 0:
            break
    return pages


def compare(definitions: list[Definition], text: str | list[str]) -> dict:
    """The comparison's fields of `report_pdf` for a PDF's text (one string, or its pages)."""
    return compare_code(definitions, [text] if isinstance(text, str) else text).to_dict()


def _names(value, limit: int = MAX_DEFINITIONS) -> list[str]:
    """A list of names from the child's answer, as strings, bounded."""
    return [str(v)[:MAX_LINE_CHARS] for v in value[:limit]] if isinstance(value, list) else []


def _differences(value) -> list[dict]:
    """The child's differences, each field of the type it should be, bounded."""
    out = []
    for d in value[:MAX_DEFINITIONS] if isinstance(value, list) else []:
        if isinstance(d, dict):
            out.append({"function": str(d.get("function", ""))[:MAX_LINE_CHARS],
                        "submitted_line": str(d.get("submitted_line", ""))[:MAX_LINE_CHARS],
                        "submitted_line_number": d.get("submitted_line_number") if isinstance(
                            d.get("submitted_line_number"), int) else 0,
                        "quoted_line": str(d.get("quoted_line", ""))[:MAX_LINE_CHARS],
                        "quoted_page": d.get("quoted_page") if isinstance(d.get("quoted_page"), int) else 0})
    return out


def _status(differing: list[str], missing: list[str]) -> str:
    """The status of a comparison by what differs and what is not quoted."""
    return DIFFERS if differing else INCOMPLETE if missing else MATCHES


def read_pdf(name: str, data: bytes, source: str | None, template: str) -> dict:
    """One PDF's own check: its `file` and `status` (and `reason` if unreadable); with
    ``source``, its comparison (the fields of COMPARISON_KEYS, `differences`, and
    `definitions`, the changed definitions' names in the file's order)."""
    base = {"file": name}
    if not data:
        return {**base, "status": UNREADABLE, "why": "empty", "reason": "empty (or past the PDFs a submission is read for)"}
    if len(data) > MAX_PDF_BYTES:
        return {**base, "status": UNREADABLE, "why": "too_large", "reason": f"larger than {MAX_PDF_BYTES >> 20} MiB"}
    answer = _in_child({"source": source, "template": template}, data) \
        if data.startswith(b"%PDF") or b"%PDF" in data[:1024] else None
    if answer is not None and answer.get("timed_out"):
        return {**base, "status": UNREADABLE, "why": "too_slow",
                "reason": f"too long to read and compare (over {CHILD_SECONDS} s)"}
    if answer is not None and answer.get("locked"):
        return {**base, "status": UNREADABLE, "why": "locked",
                "reason": "locked with a password (it does not open without one)"}
    if answer is None or not isinstance(answer.get("text_chars"), int):
        return {**base, "status": UNREADABLE, "why": "damaged", "reason": "not a PDF that can be read (damaged)"}
    if answer["text_chars"] < MIN_TEXT_CHARS:
        return {**base, "status": UNREADABLE, "why": "no_text", "reason": "no text in it (a scan or a picture of the pages)"}
    result = answer.get("comparison")
    if source is None or not isinstance(result, dict):
        return {**base, "status": NOT_COMPARED}
    fields = {key: _names(result.get(key)) for key in COMPARISON_KEYS}
    status = _status(fields["functions_differing"], fields["functions_missing"])
    return {**base, "status": status, **fields, "differences": _differences(result.get("differences")),
            "definitions": _names(answer.get("definitions"))}


def check(files: dict[str, bytes], source: str | None, template: str) -> dict:
    """The `report_pdf` object of a participant's result: every PDF read, judged together."""
    pdfs = pdf_files(files)
    if not pdfs:
        return {"status": MISSING}
    readings, deadline = [], time.monotonic() + CHECK_SECONDS
    for name in pdfs[:MAX_PDFS]:  # a submission's PDFs share one time bound, not one each
        readings.append(read_pdf(name, files[name], source, template) if time.monotonic() < deadline else
                        {"file": name, "status": UNREADABLE, "why": "no_time",
                         "reason": f"not read (the PDFs before it took the {CHECK_SECONDS} s a submission has)"})
    readings += [{"file": name, "status": UNREADABLE, "why": "too_many", "reason": f"not read (more than {MAX_PDFS} PDFs)"}
                 for name in pdfs[MAX_PDFS:]]
    compared = [r for r in readings if "definitions" in r]
    with_text = [r for r in readings if r["status"] != UNREADABLE]
    if compared:
        result = _judged_together(compared)
    elif with_text:
        result = {"file": with_text[0]["file"], "status": NOT_COMPARED}
    else:
        result = {key: readings[0][key] for key in ("file", "status", "why", "reason")}
    if len(pdfs) > 1:
        result["also_submitted"] = [n for n in pdfs if n != result["file"]]
        result["pdfs"] = [{key: r[key] for key in ("file", "status", "why", "reason") if key in r} for r in readings]
    return result


def _judged_together(compared: list[dict]) -> dict:
    """The check of PDFs that were each compared: a definition quoted as submitted in any of
    them is found; one quoted with other code in some and as submitted in none differs (the
    difference shown is that of the PDF holding the most code). `file` is the PDF that quotes
    the most changed definitions (the largest of those that quote as many)."""
    def quoting(r: dict) -> int:
        return len(r["functions_found"]) + len(r["functions_differing"])

    ordered = sorted(compared, key=lambda r: -quoting(r))  # stable: the larger PDF first among equals
    found, differing, missing, differences = [], [], [], []
    for name in ordered[0]["definitions"]:
        quoting_with_other = [r for r in ordered if name in r["functions_differing"]]
        if any(name in r["functions_found"] for r in ordered):
            found.append(name)
        elif quoting_with_other:
            differing.append(name)
            first = quoting_with_other[0]
            differences += [{**d, "file": first["file"]} for d in first["differences"] if d["function"] == name][:1]
        else:
            missing.append(name)
    return {"file": ordered[0]["file"], "status": _status(differing, missing), "functions_found": found,
            "functions_differing": differing, "functions_missing": missing, "differences": differences}


def _answer(request: dict, data: bytes) -> dict:
    """In the child: the PDF's text, or how much text it has and its comparison with the
    definitions ``request["source"]`` changed against ``request["template"]``."""
    try:
        pages = _extract(data)
    except LockedPdf:
        return {"locked": True}
    if request.get("text"):
        return {"text": "\n".join(pages)}
    answer = {"text_chars": sum(len(re.sub(r"\s", "", page)) for page in pages)}
    if request.get("source") is not None and answer["text_chars"] >= MIN_TEXT_CHARS:
        definitions = changed_definitions(request["source"], request["template"])
        answer["comparison"] = compare(definitions, pages)
        answer["definitions"] = [d.name for d in definitions[:MAX_DEFINITIONS]]
    return answer


if __name__ == "__main__":
    try:
        header, _, pdf_data = sys.stdin.buffer.read().partition(b"\n")
        print(json.dumps(_answer(json.loads(header), pdf_data), ensure_ascii=False))
    except Exception as e:  # noqa: BLE001 - any failure of a hostile file is "unreadable"
        print(json.dumps({"error": type(e).__name__}))
        sys.exit(1)
