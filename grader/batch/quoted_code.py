"""Whether a report's text quotes a program's definitions as submitted, and where it does
not, the first line where the quote parts from the program.

Both sides are read as C++ by Pygments' C++ lexer: comments (and code under `#if 0`) and
whitespace are left out, and what is compared is the characters the remaining tokens
spell. Not the token sequence itself: a PDF's text extraction drops spaces between words
(`constfloat`) and adds some inside one (`Interpolate PositionHermite`), so where one token
ends is what a PDF cannot tell. What the lexer does tell is which characters are code at
all, and which lie inside a literal (a brace in a string closes nothing). A quote matches
only if it spells exactly the submitted characters: a changed operator or a dropped `* T`
is other code.

The PDF's text is first made source text again (listing_lines): Unicode compatibility
forms folded, the look-alikes a typesetter prints for ASCII undone, listing line numbers
and page numbers dropped.

Bounded for a hostile text: only the parts of the text near a definition's name are
lexed (quoted_code), a name is looked at MAX_NAME_HITS times and MAX_QUOTES of those are
compared, each no longer than twice the submitted body; the caller runs this in a child
with a CPU and memory limit. Lexing is linear, but Pygments takes its time: were the whole
text's bound of 2,000,000 characters near names, 16 s and 220 MiB for one-character
tokens, 4 s for as much C++; a text of anything else costs next to nothing (measured:
0.02 s for 2,000,000 parentheses, lexed whole 16 s).
"""

from __future__ import annotations

import bisect
import re
import unicodedata
from array import array
from dataclasses import dataclass

from pygments.lexers.c_cpp import CppLexer
from pygments.token import Comment, String

from ..changes import Definition

MAX_NAME_HITS = 64  # places a function's name followed by "(" is looked at (calls and prototypes included)
MAX_QUOTES = 8  # of those, the definitions compared (a report quotes a function once or twice)
MAX_DEFINITIONS = 64  # changed definitions looked for (the assignment changes five)
MAX_LINE_CHARS = 200  # of a line shown in a difference
NUMBER_NEIGHBOURS = 4  # lines either side where a listing's next or previous line number is looked for
LOOK_ALIKES = str.maketrans({"\u2212": "-", "\u2013": "-", "\u2014": "-", "\u2217": "*", "\u2018": "'", "\u2019": "'",
                             "\u201c": '"', "\u201d": '"', "\u02c6": "^", "\u02dc": "~", "\u223c": "~", "\u00a0": " ",
                             "\u2032": "'", "\u2010": "-", "\u2011": "-", "\u2423": " "})
LEADING_NUMBER = re.compile(r"[ \t]*(\d{1,4})(?:[ \t]+|$)")
PAGE_NUMBER = re.compile(r"[ \t]*(?:-[ \t]*)?\d{1,4}(?:[ \t]*/[ \t]*\d{1,4})?(?:[ \t]*-)?[ \t]*")  # "3", "- 3 -", "3 / 5"
BRACE = re.compile(r"[{}]")
PARENTHESIS = re.compile(r"[()]")


@dataclass(frozen=True)
class CodeCharacters:
    """Code as the characters of its tokens, comments and whitespace left out: what survives
    a PDF's text extraction, each character with the line it came from."""

    chars: str
    structure: str  # chars with every literal's characters blanked: its braces and parentheses are code
    line_of: array  # the index in lines of each character of chars
    lines: tuple[str, ...]  # the text's lines, as written


def code_characters(text: str, first_line: int = 0, lines: tuple[str, ...] | None = None) -> CodeCharacters:
    """The code characters of a C++ text (a definition, or a part of a PDF's text that
    begins on line ``first_line`` of ``lines``)."""
    chars: list[str] = []
    structure: list[str] = []
    line_of = array("i")
    line = first_line
    # A "//" comment is a comment only up to a newline for the lexer: one more ends the last line.
    for _, kind, value in CppLexer().get_tokens_unprocessed(text + "\n"):
        comment = kind in Comment and kind not in Comment.Preproc and kind not in Comment.PreprocFile
        for k, piece in enumerate(value.split("\n")):
            if k:
                line += 1
            # folded as the PDF's side is (listing_lines): a full-width "：" in a literal reads as ":"
            kept = "" if comment else unicodedata.normalize("NFKC", "".join(piece.split())).translate(LOOK_ALIKES)
            kept = "".join(kept.split())
            if kept:
                chars.append(kept)
                structure.append(" " * len(kept) if kind in String else kept)
                line_of.extend([line] * len(kept))
    return CodeCharacters("".join(chars), "".join(structure), line_of,
                          tuple(text.split("\n")) if lines is None else lines)


def quoted_code(lines: list[str], definitions: list[Definition]) -> CodeCharacters:
    """The code characters of the parts of a PDF's lines where the definitions may be
    quoted: from two lines above each place a definition's name stands (a function's with
    its "("; spaces in it left out, as extraction may add some) to thrice the definition's
    length on, the overlapping parts merged, each lexed by itself and separated by NUL.
    Lexing only these keeps the cost of a text made of anything else near nothing."""
    text = "\n".join(lines)
    squeezed_lines = ["".join(line.split()) for line in lines]
    squeezed = "\n".join(squeezed_lines)
    starts, squeezed_starts = _line_starts(lines), _line_starts(squeezed_lines)
    parts = []
    for d in definitions[:MAX_DEFINITIONS]:
        needle, at = d.name + "(" if d.kind == "function" else d.name, 0
        for _ in range(MAX_NAME_HITS):
            hit = squeezed.find(needle, at)
            if hit < 0:
                break
            at = hit + len(needle)
            line = bisect.bisect_right(squeezed_starts, hit) - 1
            parts.append((starts[max(0, line - 2)], min(len(text), starts[line] + 3 * len(d.text) + 2000)))
    merged: list[list[int]] = []
    for begin, end in sorted(parts):
        if merged and begin <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], end)
        else:
            merged.append([begin, end])
    all_lines = tuple(lines)
    pieces = [code_characters(text[begin:end], bisect.bisect_right(starts, begin) - 1, all_lines)
              for begin, end in merged]
    line_of = array("i")
    for piece in pieces:
        line_of.extend(piece.line_of)
        line_of.append(piece.line_of[-1] if piece.line_of else 0)
    return CodeCharacters("".join(p.chars + "\0" for p in pieces), "".join(p.structure + "\0" for p in pieces),
                          line_of, all_lines)


def _line_starts(lines: list[str]) -> list[int]:
    """Where each line begins in the lines joined by newlines."""
    starts, at = [], 0
    for line in lines:
        starts.append(at)
        at += len(line) + 1
    return starts


def listing_lines(pages: list[str]) -> tuple[list[str], list[int]]:
    """A PDF's lines made source lines again, and the page (from 1) each is on: compatibility
    forms folded (full-width, ligatures), the look-alikes a typesetter prints for ASCII
    undone, a listing's line numbers dropped, and page numbers at a page's top or bottom.

    A leading number is a listing's line number only where a line near it starts with the
    next or the previous number (listings numbers every line, a wrapped line's continuation
    none): a code line that starts with a number (``2 * b;``, a wrapped expression's tail)
    keeps it."""
    lines: list[str] = []
    page_of: list[int] = []
    edges: set[int] = set()
    for number, page in enumerate(pages, 1):
        page_lines = unicodedata.normalize("NFKC", page).translate(LOOK_ALIKES).replace("\0", "").split("\n")
        edges.update({len(lines), len(lines) + 1, len(lines) + len(page_lines) - 2, len(lines) + len(page_lines) - 1})
        lines += page_lines
        page_of += [number] * len(page_lines)
    leading = [LEADING_NUMBER.match(line) for line in lines]
    numbers = [int(m.group(1)) if m else None for m in leading]
    out = []
    for i, line in enumerate(lines):
        m = leading[i]
        if m and _listing_number(numbers, i):
            out.append(line[m.end():])
        elif i in edges and PAGE_NUMBER.fullmatch(line):
            out.append("")
        else:
            out.append(line)
    return out, page_of


def _listing_number(numbers: list[int | None], i: int) -> bool:
    """Whether line i's leading number continues a listing's numbering."""
    n = numbers[i]
    before = numbers[max(0, i - NUMBER_NEIGHBOURS):i]
    after = numbers[i + 1:i + 1 + NUMBER_NEIGHBOURS]
    return n - 1 in before or n + 1 in after


@dataclass(frozen=True)
class Difference:
    """Where a quoted function first parts from the submitted one: the two lines."""

    function: str
    submitted_line: str  # the program's line, as written
    submitted_line_number: int  # in the submitted file, from 1
    quoted_line: str  # the PDF's line, as its text reads (a listing's line number left out)
    quoted_page: int  # from 1

    def to_dict(self) -> dict:
        """The difference in `report_pdf.differences`."""
        return {"function": self.function, "submitted_line": self.submitted_line,
                "submitted_line_number": self.submitted_line_number, "quoted_line": self.quoted_line,
                "quoted_page": self.quoted_page}


@dataclass(frozen=True)
class Comparison:
    """Which changed definitions a text quotes as submitted, which with other code, which not at all."""

    found: tuple[str, ...]
    differing: tuple[str, ...]
    missing: tuple[str, ...]
    differences: tuple[Difference, ...]  # one for each of differing, in its order

    def to_dict(self) -> dict:
        """The comparison's fields of `report_pdf`."""
        return {"functions_found": list(self.found), "functions_differing": list(self.differing),
                "functions_missing": list(self.missing), "differences": [d.to_dict() for d in self.differences]}


def compare(definitions: list[Definition], pages: list[str]) -> Comparison:
    """Which of ``definitions`` the text of ``pages`` quotes as submitted. A definition is
    quoted as submitted if the text spells its code whole, or (a function) if a definition
    of its name there has its body exactly (the parameters' names may differ in a quote)."""
    lines, page_of = listing_lines(pages)
    quoted = quoted_code(lines, definitions)
    found, differing, missing, differences = [], [], [], []
    for d in definitions[:MAX_DEFINITIONS]:
        mine = code_characters(d.text)
        if mine.chars and mine.chars in quoted.chars:
            found.append(d.name)
            continue
        start = mine.structure.find("{")
        if d.kind != "function" or start < 0:
            missing.append(d.name)
            continue
        body = mine.chars[start:]
        quotes = _quoted_bodies(quoted, d.name, 2 * len(body) + 64)
        if any(quoted.chars[b:e] == body for b, e in quotes):
            found.append(d.name)
        elif quotes:
            b, e = max(quotes, key=lambda q: _common_prefix(body, quoted.chars[q[0]:q[1]]))
            differing.append(d.name)
            differences.append(_difference(d, mine, start, quoted, b, e, page_of))
        else:
            missing.append(d.name)
    return Comparison(tuple(found), tuple(differing), tuple(missing), tuple(differences))


def _quoted_bodies(quoted: CodeCharacters, name: str, longest: int) -> list[tuple[int, int]]:
    """Where the text defines a function of this name (the first MAX_QUOTES places): each
    braced body's (start, end) in quoted.chars, cut at ``longest`` if it does not close by
    then. A call or a prototype has a ';' or nothing braced after its parameters."""
    structure, bodies, at = quoted.structure, [], 0
    for _ in range(MAX_NAME_HITS):
        hit = structure.find(name + "(", at)
        if hit < 0 or len(bodies) == MAX_QUOTES:
            break
        at = hit + len(name)
        close = _closing(structure, PARENTHESIS, at, 600)  # the parameter list
        brace = structure.find("{", close, close + 40) if close else -1  # after const, noexcept, ...
        if brace < 0 or ";" in structure[close:brace]:
            continue
        end = _closing(structure, BRACE, brace, longest)
        bodies.append((brace, end or min(len(structure), brace + longest)))
    return bodies


def _closing(structure: str, pair: re.Pattern, start: int, longest: int) -> int | None:
    """The index just past the bracket closing the one at ``start``, if it closes within
    ``longest`` characters."""
    depth = 0
    for m in pair.finditer(structure, start, start + longest):
        depth += 1 if m.group(0) in "({" else -1
        if depth == 0:
            return m.end()
    return None


def _common_prefix(a: str, b: str) -> int:
    """How many characters a and b have in common from the start (by halving: slices compare in C)."""
    low, high = 0, min(len(a), len(b))
    while low < high:
        middle = (low + high + 1) // 2
        if a[:middle] == b[:middle]:
            low = middle
        else:
            high = middle - 1
    return low


def _difference(d: Definition, mine: CodeCharacters, start: int, quoted: CodeCharacters, b: int, e: int,
                page_of: list[int]) -> Difference:
    """The submitted line and the quoted line where the quote's body (b to e) first parts
    from the submitted body (from ``start``). If only one side starts a new line there, the
    difference is at the end of that side's previous line (a dropped ';'), and that line is
    shown."""
    p = _common_prefix(mine.chars[start:], quoted.chars[b:e])
    at_mine = start + min(p, len(mine.chars) - start - 1)
    at_quoted = b + min(p, e - b - 1)
    new_mine = 0 < p < len(mine.chars) - start and mine.line_of[at_mine] != mine.line_of[at_mine - 1]
    new_quoted = 0 < p < e - b and quoted.line_of[at_quoted] != quoted.line_of[at_quoted - 1]
    if new_mine != new_quoted:
        at_mine, at_quoted = (at_mine - 1, at_quoted) if new_mine else (at_mine, at_quoted - 1)
    mine_line, quoted_line = mine.line_of[at_mine], quoted.line_of[at_quoted]
    return Difference(d.name, mine.lines[mine_line].strip()[:MAX_LINE_CHARS], d.line + mine_line,
                      quoted.lines[quoted_line].strip()[:MAX_LINE_CHARS], page_of[quoted_line])
