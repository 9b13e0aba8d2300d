"""Lines for a terminal, wrapped by display width (a CJK character takes two columns,
wcwidth), breaking Japanese between phrases (BudouX) and other text between words."""

from __future__ import annotations

import re
import shutil

import budoux
from wcwidth import wcswidth

_JAPANESE = budoux.load_default_japanese_parser()
_WIDE = re.compile(r"[\u3000-\u30ff\u3400-\u9fff\uf900-\ufaff\uff00-\uffef]")


def terminal_width() -> int:
    """The columns to fill: $COLUMNS, else the terminal's, else 80."""
    return shutil.get_terminal_size((80, 24)).columns


def width(text: str) -> int:
    """Columns on a terminal (a character it cannot tell counts one)."""
    return sum(max(wcswidth(c), 1) for c in text) if wcswidth(text) < 0 else wcswidth(text)


NO_BREAK = "\u00a0"
# What a line must not break inside: "87.5 / 100", "s = 0.5", "p0 + m0/3", "dot(q0, q1)", "(1.0, 2.0, 3.0)"
_OPERAND = r"[A-Za-z0-9_.()/^{}\[\]:-]+"
_TOGETHER = re.compile(rf"{_OPERAND}(?: (?:[-+*/=<>]|==|<=|>=|!=) {_OPERAND})+"
                       r"|\b[A-Za-z_:][A-Za-z0-9_:]{0,23} ?\([^()\n]{0,24}\)|\([-+\d., e]{1,48}\)|\d+ (?:行目|秒|点|件|名)")


def keep_together(text: str) -> str:
    """text with the spaces inside short expressions (at most 40 characters) made unbreakable
    (wrap() keeps them on one line)."""
    return _TOGETHER.sub(lambda m: m[0].replace(" ", NO_BREAK) if len(m[0]) <= 40 else m[0], text)


# What a Japanese line must not start with (kinsoku): closing brackets and punctuation
_NO_LINE_START = "：、。，．）」』】〕・ー！？:;,.)]}"


def _joined_inside_ascii(phrases: list[str]) -> list[str]:
    """BudouX's phrases, joined again where it split between two characters of other text
    ("dot" | "(q0,"), and before punctuation no line may start with ("（未実装）" | "：…"):
    a line breaks next to Japanese, or at a space."""
    out: list[str] = []
    for phrase in phrases:
        if out and ((not _WIDE.match(phrase[0]) and not _WIDE.match(out[-1][-1])) or phrase[0] in _NO_LINE_START):
            out[-1] += phrase
        else:
            out.append(phrase)
    return out


def _pieces(text: str) -> list[str]:
    """The pieces a line may break between, each with the spaces before it."""
    pieces = []
    for token in re.findall(r"[ \t\n]*[^ \t\n]+", keep_together(text)):
        word = token.lstrip()
        phrases = _joined_inside_ascii(_JAPANESE.parse(word)) if _WIDE.search(word) else [word]
        pieces += [token[: len(token) - len(word)] + phrases[0], *phrases[1:]]
    return pieces


def _hard_break(piece: str, room: int) -> tuple[str, str]:
    """The longest head of piece that fits room columns (at least one character), and the rest."""
    used = 0
    for i, c in enumerate(piece):
        used += width(c)
        if used > room and i > 0:
            return piece[:i], piece[i:]
    return piece, ""


def wrap(text: str, columns: int, indent: str = "", subsequent_indent: str | None = None) -> list[str]:
    """text as lines of at most ``columns`` display columns (with their indents)."""
    rest_indent = indent if subsequent_indent is None else subsequent_indent
    lines: list[str] = []
    line, prefix = "", indent
    for piece in _pieces(text):
        if line and width(prefix + line + piece) > columns:
            lines.append(prefix + line)
            line, prefix, piece = "", rest_indent, piece.lstrip()
        elif not line:
            piece = piece.lstrip()
        line += piece
        while width(prefix + line) > columns and len(line) > 1:
            head, line = _hard_break(line, columns - width(prefix))
            lines.append(prefix + head)
            prefix = rest_indent
    if line or not lines:
        lines.append(prefix + line)
    return [x.replace(NO_BREAK, " ") for x in lines]


def _break_points(line: str) -> list[int]:
    """Where a line of C++ may be broken: after a space outside a string or character literal."""
    points, quote, escaped = [], "", False
    for i, c in enumerate(line):
        if quote:
            escaped, quote = (not escaped and c == "\\"), ("" if c == quote and not escaped else quote)
        elif c in "\"'":
            quote = c
        elif c in " (," and line[:i].strip() and line[i + 1:i + 2] != " ":
            points.append(i + 1)
    return points


def wrap_code(line: str, columns: int, indent: str = "") -> list[str]:
    """A line of C++ within ``columns``, never broken inside a token: where it must break, at a
    space outside a literal, each line but the last ending in a backslash (which C++ splices
    back, so that the pasted lines still compile), the rest indented under the line."""
    out, rest, lead = [], line, len(line) - len(line.lstrip(" "))
    while width(indent + rest) > columns:
        room = columns - width(indent) - 2  # " \"
        fits = [p for p in _break_points(rest) if width(rest[:p]) <= room + 1]
        if not fits and len(rest) - len(rest.lstrip(" ")) > 8:
            rest = " " * 8 + rest.lstrip(" ")  # alignment gives way to the width
            continue
        if not fits:
            break  # one token longer than the line: left whole, wider than the terminal
        out.append(indent + rest[:fits[-1]] + "\\")
        rest = " " * min(lead + 4, 8) + rest[fits[-1]:].lstrip(" ")
    return out + [indent + rest]


def phrases_html(text: str) -> str:
    """``text`` as HTML (escaped) where a line may break only between Japanese phrases and
    between words: each break point a <wbr>, for a heading styled word-break: keep-all."""
    import html

    return "<wbr>".join(html.escape(piece) for piece in _pieces(text))
