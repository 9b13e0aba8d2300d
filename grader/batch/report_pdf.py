"""The report PDF, the submission's second file (a report of only the changed parts): does
it quote the code of the functions the student changed, as submitted?

The PDF is read by pypdf, and compared, in a child process with its own limits (the PDF
and the program are untrusted data: a decompression bomb, a parse that never ends or a
text made to make the comparison slow costs that child only, and the comparison itself is
bounded: MAX_QUOTES places a function, bodies no longer than the submitted one can match).
The text is normalised (Unicode compatibility forms, the look-alike characters typesetting
makes of ASCII, listing line numbers), and both it and the code are compared without
comments and whitespace (extraction drops and adds spaces); each changed definition is
looked for whole, and a function also by its name, its parameters and its braced body,
compared character by character (SAME_CODE, _likeness).

`status` is one of:
- `missing`: no PDF in the submission;
- `unreadable`: a PDF without text (a scan), or one that cannot be read;
- `matches`: every changed definition is quoted as submitted;
- `differs`: some function is quoted with other code than was submitted;
- `incomplete`: what is quoted matches, but some changed definitions are not quoted;
- `not_compared`: there is a PDF with text but no program to compare it with.
"""

from __future__ import annotations

import itertools
import json
import re
import resource
import signal
import subprocess
import sys
import unicodedata

from diff_match_patch import diff_match_patch

from ..changes import Definition, changed_definitions, without_comments

MAX_PDF_BYTES = 16 << 20  # a report of a few pages is far less; intake reads no more
MAX_TEXT_CHARS = 2_000_000
CHILD_SECONDS = 30
CHILD_MEMORY = 1 << 30
SAME_CODE = 0.9  # the share of characters a quoted body has in common with the submitted one (_likeness)
MAX_QUOTES = 8  # places a function's name is looked at as a quoted definition (a report quotes it once or twice)
MAX_DEFINITIONS = 64  # changed definitions looked for (the assignment changes five)
LIKENESS_SECONDS = 0.05  # the most one body's alignment may take (diff-match-patch's deadline)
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


def compact(code: str) -> str:
    """Code without its comments and without any whitespace: what survives a PDF's text
    extraction, which may drop or add spaces between words but keeps the characters."""
    return re.sub(r"\s+", "", without_comments(code))


def _braced(text: str, start: int, longest: int) -> int | None:
    """The index just past the brace closing the one at start, if it closes within ``longest``
    characters."""
    depth = 0
    for i in range(start, min(len(text), start + longest)):
        depth += {"{": 1, "}": -1}.get(text[i], 0)
        if depth == 0:
            return i + 1
    return None


def _quoted_bodies(pdf: str, name: str, longest: int) -> list[str]:
    """Each place (the first MAX_QUOTES) the PDF's compact text defines a function of this
    name: its braced body, "" where that is longer than ``longest`` (a call or a prototype
    has a ';' or nothing braced after its parameters)."""
    bodies = []
    for m in itertools.islice(re.finditer(re.escape(name) + r"\(", pdf), MAX_QUOTES):
        depth, j = 0, m.end() - 1
        while j < len(pdf) and j < m.end() + 600:  # the parameter list
            depth += {"(": 1, ")": -1}.get(pdf[j], 0)
            j += 1
            if depth == 0:
                break
        brace = pdf.find("{", j, j + 40)  # const, noexcept, ...
        if brace < 0 or ";" in pdf[j:brace]:
            continue
        end = _braced(pdf, brace, longest)
        bodies.append("" if end is None else pdf[brace:end])
    return bodies


def compare(definitions: list[Definition], text: str) -> dict:
    """Which changed definitions the PDF's text quotes as submitted, which it quotes with
    other code, and which it does not quote."""
    pdf = compact(normalised_text(text))
    found, differing, missing = [], [], []
    for d in definitions[:MAX_DEFINITIONS]:
        mine = compact(d.text)
        if mine and mine in pdf:
            found.append(d.name)
            continue
        body = mine[mine.find("{"):] if "{" in mine else mine
        # A body more than 2/SAME_CODE - 1 times as long as the submitted one cannot reach SAME_CODE.
        longest = int(len(body) * (2 / SAME_CODE - 1)) + 2
        bodies = _quoted_bodies(pdf, d.name, longest) if d.kind == "function" else []
        best = max((_likeness(body, b) for b in bodies), default=None)
        if best is not None and best >= SAME_CODE:
            found.append(d.name)
        elif best is not None:
            differing.append(d.name)
        else:
            missing.append(d.name)
    return {"functions_found": found, "functions_differing": differing, "functions_missing": missing}


def _likeness(mine: str, quoted: str) -> float:
    """The share of the two texts' characters that an alignment matches (difflib's ratio,
    2M / (len + len)), aligned by diff-match-patch within LIKENESS_SECONDS: a huge body's
    alignment is coarser, never slow (difflib's took minutes on a 4,000-line function)."""
    if not quoted or 2 * min(len(mine), len(quoted)) / (len(mine) + len(quoted)) < SAME_CODE:
        return 0.0
    dmp = diff_match_patch()
    dmp.Diff_Timeout = LIKENESS_SECONDS
    matched = sum(len(text) for op, text in dmp.diff_main(mine, quoted, False) if op == 0)
    return 2 * matched / (len(mine) + len(quoted))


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
    answer = _in_child({"source": source, "template": template}, data) \
        if data.startswith(b"%PDF") or b"%PDF" in data[:1024] else None
    if answer is not None and answer.get("timed_out"):
        return {**base, "status": "unreadable", "reason": f"too long to read and compare (over {CHILD_SECONDS} s)"}
    if answer is None or not isinstance(answer.get("text_chars"), int):
        return {**base, "status": "unreadable", "reason": "not a PDF that can be read (damaged, or locked)"}
    if answer["text_chars"] < 20:
        return {**base, "status": "unreadable", "reason": "no text in it (a scan or a picture of the pages)"}
    result = answer.get("comparison")
    if source is None or not isinstance(result, dict):
        return {**base, "status": "not_compared"}
    result = {key: [str(name) for name in result.get(key, [])][:100]
              for key in ("functions_found", "functions_differing", "functions_missing")}
    if result["functions_differing"]:
        status = "differs"
    elif result["functions_missing"]:
        status = "incomplete"
    else:
        status = "matches"
    return {**base, "status": status, **result}


def _answer(request: dict, data: bytes) -> dict:
    """In the child: the PDF's text, or how much text it has and its comparison with the
    definitions ``request["source"]`` changed against ``request["template"]``."""
    text = _extract(data)[:MAX_TEXT_CHARS]
    if request.get("text"):
        return {"text": text}
    answer = {"text_chars": len(re.sub(r"\s", "", text))}
    if request.get("source") is not None and answer["text_chars"] >= 20:
        answer["comparison"] = compare(changed_definitions(request["source"], request["template"]), text)
    return answer


if __name__ == "__main__":
    try:
        header, _, pdf_data = sys.stdin.buffer.read().partition(b"\n")
        print(json.dumps(_answer(json.loads(header), pdf_data), ensure_ascii=False))
    except Exception as e:  # noqa: BLE001 - any failure of a hostile file is "unreadable"
        print(json.dumps({"error": type(e).__name__}))
        sys.exit(1)
