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


def _pieces(text: str) -> list[str]:
    """The pieces a line may break between, each with the spaces before it."""
    pieces = []
    for token in re.findall(r"\s*\S+", text):
        word = token.lstrip()
        phrases = _JAPANESE.parse(word) if _WIDE.search(word) else [word]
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
    return lines


def phrases_html(text: str) -> str:
    """``text`` as HTML (escaped) where a line may break only between Japanese phrases and
    between words: each break point a <wbr>, for a heading styled word-break: keep-all."""
    import html

    return "<wbr>".join(html.escape(piece) for piece in _pieces(text))
