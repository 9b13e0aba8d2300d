"""The report PDF, the submission's second file (a report of only the changed parts): does
it quote the code of the functions the student changed, as submitted?

The PDF's text is read by pypdf in a child process with its own limits (a PDF is
untrusted data: a decompression bomb or a parse that never ends costs that child only).
The text is normalised (Unicode compatibility forms, the look-alike characters typesetting
makes of ASCII, listing line numbers) and tokenised like the source; each changed
definition is then looked for in it, a function by its name, its parameter list and its
braced body, compared token by token.

`status` is one of:
- `missing`: no PDF in the submission;
- `unreadable`: a PDF without text (a scan), or one that cannot be read;
- `matches`: every changed definition is quoted as submitted;
- `differs`: some function is quoted with other code than was submitted;
- `incomplete`: what is quoted matches, but some changed definitions are not quoted;
- `not_compared`: there is a PDF with text but no program to compare it with.
"""

from __future__ import annotations

import difflib
import json
import re
import resource
import subprocess
import sys
import unicodedata
from pathlib import PurePosixPath

from ..changes import Definition, changed_definitions, tokens

MAX_PDF_BYTES = 16 << 20  # a report of a few pages is far less; intake reads no more
MAX_TEXT_CHARS = 2_000_000
CHILD_SECONDS = 30
CHILD_MEMORY = 1 << 30
SAME_CODE = 0.9  # SequenceMatcher ratio of a quoted body to the submitted one (extraction noise aside)
LOOK_ALIKES = str.maketrans({"\u2212": "-", "\u2013": "-", "\u2014": "-", "\u2217": "*", "\u2018": "'", "\u2019": "'",
                             "\u201c": '"', "\u201d": '"', "\u02c6": "^", "\u02dc": "~", "\u223c": "~", "\u00a0": " ",
                             "\u2032": "'", "\u2010": "-", "\u2011": "-", "\u2423": " "})
LINE_NUMBER = re.compile(r"^[ \t]*\d{1,4}(?:[ \t]+|$)", re.M)


def pdf_files(files: dict[str, bytes]) -> list[str]:
    """The submission's PDFs, by name (a zip's included), the likeliest report first."""
    pdfs = [n for n in files if n.lower().endswith(".pdf") and "__MACOSX" not in n]
    return sorted(pdfs, key=lambda n: (-len(files[n]) if files[n] else 0, n))


def _child_limits() -> None:
    resource.setrlimit(resource.RLIMIT_CPU, (CHILD_SECONDS, CHILD_SECONDS))
    resource.setrlimit(resource.RLIMIT_AS, (CHILD_MEMORY, CHILD_MEMORY))


def pdf_text(data: bytes) -> str | None:
    """The PDF's text (its pages' in order), or None if it cannot be read."""
    try:
        done = subprocess.run([sys.executable, "-m", "grader.batch.report_pdf"], input=data, capture_output=True,
                              timeout=CHILD_SECONDS * 2, preexec_fn=_child_limits)
    except subprocess.TimeoutExpired:
        return None
    if done.returncode != 0:
        return None
    try:
        return json.loads(done.stdout[:MAX_TEXT_CHARS * 4].decode("utf-8"))["text"][:MAX_TEXT_CHARS]
    except (ValueError, KeyError, TypeError):
        return None


def _extract(data: bytes) -> str:
    """In the child: every page's text, through pypdf."""
    import io
    import logging

    from pypdf import PdfReader

    logging.disable(logging.WARNING)  # pypdf warns about every odd object of a PDF made by hand
    reader = PdfReader(io.BytesIO(data))
    if reader.is_encrypted:
        reader.decrypt("")  # a PDF "protected" without a password opens; one with a password raises
    return "\n".join(page.extract_text() or "" for page in reader.pages)


def normalised_text(text: str) -> str:
    """PDF text as source text: compatibility forms folded (full-width, ligatures), the
    look-alikes a typesetter makes of ASCII undone, listing line numbers dropped."""
    text = unicodedata.normalize("NFKC", text).translate(LOOK_ALIKES)
    return LINE_NUMBER.sub("", text)


def _quoted_bodies(pdf: tuple[str, ...], name: str) -> list[tuple[str, ...]]:
    """Each place the PDF's tokens define a function of this name: its braced body."""
    bodies = []
    for i, token in enumerate(pdf):
        if token != name or i + 1 >= len(pdf) or pdf[i + 1] != "(":
            continue
        depth, j = 0, i + 1
        while j < len(pdf) and j < i + 200:  # the parameter list
            depth += {"(": 1, ")": -1}.get(pdf[j], 0)
            j += 1
            if depth == 0:
                break
        while j < len(pdf) and pdf[j] not in ("{", ";", "}") and j < i + 220:  # const, noexcept, ...
            j += 1
        if j >= len(pdf) or pdf[j] != "{":
            continue  # a call or a prototype, not a definition
        depth, k = 0, j
        while k < len(pdf):
            depth += {"{": 1, "}": -1}.get(pdf[k], 0)
            k += 1
            if depth == 0:
                break
        bodies.append(pdf[j:k])
    return bodies


def _contains(haystack: tuple[str, ...], needle: tuple[str, ...]) -> bool:
    if not needle:
        return False
    first = needle[0]
    return any(haystack[i:i + len(needle)] == needle for i, t in enumerate(haystack) if t == first)


def compare(definitions: list[Definition], text: str) -> dict:
    """Which changed definitions the PDF's text quotes as submitted, which it quotes with
    other code, and which it does not quote."""
    pdf = tokens(normalised_text(text))
    found, differing, missing = [], [], []
    for d in definitions:
        if _contains(pdf, d.tokens):
            found.append(d.name)
            continue
        bodies = _quoted_bodies(pdf, d.name) if d.kind == "function" else []
        best = max((difflib.SequenceMatcher(None, d.body, b, autojunk=False).ratio() for b in bodies), default=None)
        if best is not None and best >= SAME_CODE:
            found.append(d.name)
        elif best is not None:
            differing.append(d.name)
        else:
            missing.append(d.name)
    return {"functions_found": found, "functions_differing": differing, "functions_missing": missing}


def check(files: dict[str, bytes], source: str | None, template: str) -> dict:
    """The `report_pdf` object of a participant's result."""
    pdfs = pdf_files(files)
    if not pdfs:
        return {"status": "missing"}
    name = pdfs[0]
    base = {"file": name}
    if len(pdfs) > 1:
        base["also_submitted"] = pdfs[1:]
    data = files[name]
    if len(data) > MAX_PDF_BYTES:
        return {**base, "status": "unreadable", "reason": f"larger than {MAX_PDF_BYTES >> 20} MiB"}
    text = pdf_text(data) if data.startswith(b"%PDF") or b"%PDF" in data[:1024] else None
    if text is None:
        return {**base, "status": "unreadable", "reason": "not a PDF that can be read (damaged, or locked)"}
    if len(re.sub(r"\s", "", text)) < 20:
        return {**base, "status": "unreadable", "reason": "no text in it (a scan or a picture of the pages)"}
    if source is None:
        return {**base, "status": "not_compared"}
    result = compare(changed_definitions(source, template), text)
    if result["functions_differing"]:
        status = "differs"
    elif result["functions_missing"]:
        status = "incomplete"
    else:
        status = "matches"
    return {**base, "status": status, **result}


def shown_name(name: str) -> str:
    """The PDF's file name, without the folders of a zip."""
    return PurePosixPath(name).name


if __name__ == "__main__":
    try:
        print(json.dumps({"text": _extract(sys.stdin.buffer.read())}, ensure_ascii=False))
    except Exception as e:  # noqa: BLE001 - any failure of a hostile file is "unreadable"
        print(json.dumps({"error": type(e).__name__}))
        sys.exit(1)
