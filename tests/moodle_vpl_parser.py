"""How Moodle reads an evaluation's output: mod_vpl's own code, ported line for line.

From jcrodriguez-dis/moodle-mod_vpl at da0f80a2 (the version FORMATS.md measured):
  - vpl_submission.class.php: find_proposedgrade, find_proposedcomment, result_to_html
    (which lines are titles, which are preformatted);
  - locallib.php: vpl_detect_newline.
And the parser before commit ccb4e484 ("Fixes the regexp to process evaluation
output", 2023), still on older Moodle sites: find_proposedcomment_before_ccb4e484.

PHP's preg with /m and Python's re with re.M agree on what these patterns use: '^'
and '$' at '\\n' only, '.' anything but '\\n'. Offsets are in characters here, bytes in
PHP: the same text is used throughout, so they point at the same places.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

GRADETAG = "Grade :=>>"
COMMENTTAG = "Comment :=>>"
BEGINCOMMENTTAG = "<|--"
ENDCOMMENTTAG = "--|>"


def vpl_detect_newline(data: str) -> str:
    """locallib.php vpl_detect_newline: "\\r\\n" if the text has one anywhere, else "\\n", else "\\r"."""
    if "\r\n" in data:
        return "\r\n"
    if "\n" in data:
        return "\n"
    if "\r" in data:
        return "\r"
    return "\n"


def php_trim(text: str) -> str:
    """PHP's trim(): " \\t\\n\\r\\0\\x0B" from both ends."""
    return text.strip(" \t\n\r\0\x0b")


def find_proposedgrade(text: str) -> str:
    """vpl_submission::find_proposedgrade: the last 'Grade :=>>' line at column 0, trimmed."""
    grademark, offset = "", 0
    pattern = re.compile(r"^Grade :=>>(.*)$", re.M)
    while (m := pattern.search(text, offset)) is not None:
        grademark = php_trim(m.group(1))
        offset = m.start(1)  # past the tag: '^' cannot match there again
    return grademark


def find_proposedcomment(text: str) -> str:
    """vpl_submission::find_proposedcomment at da0f80a2."""
    usecrnl = vpl_detect_newline(text) == "\r\n"
    if usecrnl:
        start = re.compile(r"^[ \t]*(Comment :=>>([^\r\n]*)|<\|--)[ \t]*\r?$", re.M)
        end = re.compile(r"^[ \t]*--\|>[ \t]*\r?$", re.M)
    else:
        start = re.compile(r"^[ \t]*(Comment :=>>(.*)|<\|--)[ \t]*$", re.M)
        end = re.compile(r"^[ \t]*--\|>[ \t]*$", re.M)
    comments, offset = "", 0
    while (m := start.search(text, offset)) is not None:
        if m.group(1) == BEGINCOMMENTTAG:
            posstart = m.start(0) + len(m.group(0)) + 1
            e = end.search(text, posstart)
            if e is None:
                comments += text[posstart:]
                break
            block = text[posstart:e.start(0)]
            if usecrnl:
                block = block.replace("\r\n", "\n")
            comments += block
            offset = e.start(0) + len(e.group(0)) + 1
        else:
            comments += m.group(2) + "\n"
            offset = m.start(0) + len(m.group(0)) + 1
    return comments


def find_proposedcomment_before_ccb4e484(text: str) -> str:
    """vpl_submission::find_proposedcomment before ccb4e484 (PHP_EOL "\\n": a Linux server)."""
    start = re.compile(r"^(Comment :=>>(.*)|" + re.escape(BEGINCOMMENTTAG) + r")$", re.M)
    end = re.compile(r"^" + re.escape(ENDCOMMENTTAG) + r"$", re.M)
    comments, offset = "", 0
    while (m := start.search(text, offset)) is not None:
        if m.group(1) == BEGINCOMMENTTAG:
            posstart = m.start(1) + len(BEGINCOMMENTTAG) + 1
            e = end.search(text, posstart)
            if e is None:
                comments += text[posstart:]
                break
            comments += text[posstart:e.start(0)]
            offset = e.start(0) + len(ENDCOMMENTTAG) + 1
        else:
            found = m.group(2) + "\n"
            comments += found
            offset = m.start(1) + len(COMMENTTAG) + len(found)
    return comments


@dataclass(frozen=True)
class Shown:
    """What result_to_html makes of the comments: titles, preformatted text, plain lines."""

    titles: list[str]
    preformatted: list[str]
    plain: list[str]


def result_to_html(text: str) -> Shown:
    """vpl_submission::result_to_html's reading of each line (without the HTML)."""
    titles, pre, plain = [], [], []
    for line in text.split(vpl_detect_newline(text)):
        clean = php_trim(line)
        if len(line) > 1 and line[0] == "-":
            title = php_trim(line[1:])
            if title.endswith(")") and "(" in title:
                grade = php_trim(title[title.rindex("(") + 1: -1])
                try:
                    if float(grade) < 0:
                        title = title[: title.rindex("(")]
                except ValueError:
                    pass
            titles.append(title)
        elif clean.startswith(">"):
            pre.append(line[line.index(">") + 1:])
        elif clean:
            plain.append(line)
    return Shown(titles, pre, plain)


@dataclass(frozen=True)
class MoodleReading:
    """One evaluation's output as a Moodle site reads it."""

    grade: str
    comments: str
    shown: Shown


def read_like_moodle(execution: str, older: bool = False) -> MoodleReading:
    """The grade and comments Moodle takes from vpl_execution's output (``older``: the parser
    before ccb4e484)."""
    comments = (find_proposedcomment_before_ccb4e484 if older else find_proposedcomment)(execution)
    return MoodleReading(find_proposedgrade(execution), comments, result_to_html(comments))


# ---- amd/src/vplutil.js (da0f80a2): processResult's genFileLinks, the FILE:LINE links -----

def vpl_file_reg(filename: str) -> re.Pattern:
    """vplutil.js: escReg(t) escapes the first special character only (JavaScript's replace
    without /g), then "(^| |/)" + name + "( on line | line |:|\\()(\\d+)(:|,)?(\\d+)?(\\))?", /m."""
    escaped = re.sub(r"[-\[\]{}()*+?.,\\^$|#\s]", lambda m: "\\" + m[0], filename, count=1)
    return re.compile(r"(^| |/)" + escaped + r"( on line | line |:|\()(\d+)(:|,)?(\d+)?(\))?", re.M)


def file_links(comment_lines: list[str], filenames: list[str]) -> list[tuple[str, int]]:
    """Each (file, line) genFileLinks would link (and annotate in the editor) in the lines of a
    comment: the text after a case's '>' or a comment line, as processResult hands them over."""
    links = []
    for line in comment_lines:
        for name in filenames:
            links += [(name, int(m[3])) for m in vpl_file_reg(name).finditer(line)]
    return links
