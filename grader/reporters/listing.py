"""`kfgrade changes`: the definitions a student changed or added against the template, each
as a listing ready for the report (変更箇所のみを抜き出したレポート), in the file's order,
captioned with its name and its lines: LaTeX (a fragment to \\input), Markdown or text."""

from __future__ import annotations

import re

from .. import catalogue
from ..changes import Change, Definition
from .listing_tex import AS_TYPED_DEFINITION, KANA_DEFINITION, LETTER_DEFINITION, STYLE, STYLE_DEFINITION, listing

FORMATS = ("latex", "markdown", "text")
LATEX_SPECIAL = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "_": r"\_", "^": r"\^{}", "#": r"\#",
                 "&": r"\&", "$": r"\$", "%": r"\%", "~": r"\~{}"}


def latex_text(text: str) -> str:
    """Text set as itself in LaTeX (a caption, a file name)."""
    return "".join(LATEX_SPECIAL.get(c, c) for c in text)


def _caption(change: Change, lang: str) -> str:
    d = change.definition
    last = d.line + d.text.count("\n")
    return catalogue.changes_word("added" if change.added else "changed", lang, name=d.name, first=d.line, last=last)


def _quoted(d: Definition) -> str:
    """A definition's code, its own comment that stands apart first."""
    return f"{d.comment}\n{d.text}" if d.comment else d.text


def _label(name: str) -> str:
    return "lst:" + re.sub(r"[^A-Za-z0-9]+", "-", name).strip("-")


def render(found: list[Change], fmt: str, lang: str, file_name: str) -> str:
    """The listing of the changes, in the format asked for."""
    return {"latex": _latex, "markdown": _markdown, "text": _text}[fmt](found, lang, file_name)


def _latex(found: list[Change], lang: str, file_name: str) -> str:
    words = catalogue.changes_word
    lines = [f"% {words('heading', lang, file=file_name)}",
             f"% {words('latex_preamble', lang)}", AS_TYPED_DEFINITION, LETTER_DEFINITION,
             KANA_DEFINITION, STYLE_DEFINITION]
    if not found:
        return "\n".join(lines + [latex_text(words("nothing", lang))]) + "\n"
    for change in found:
        first, body = listing(change.definition)
        lines += ["", f"\\begin{{lstlisting}}[style={STYLE},caption={{{latex_text(_caption(change, lang))}}},"
                      f"label={{{_label(change.definition.name)}}},firstnumber={first}]", body, "\\end{lstlisting}"]
    return "\n".join(lines) + "\n"


def _fence(code: str) -> str:
    """A Markdown code fence longer than any run of backticks in the code."""
    longest = max((len(run) for run in re.findall(r"`+", code)), default=0)
    return "`" * max(3, longest + 1)


def _markdown(found: list[Change], lang: str, file_name: str) -> str:
    words = catalogue.changes_word
    lines = [f"# {words('heading', lang, file=file_name)}", ""]
    if not found:
        return "\n".join(lines + [words("nothing", lang)]) + "\n"
    lines += [words("count", lang, count=len(found)), ""]
    for change in found:
        code = _quoted(change.definition)
        fence = _fence(code)
        lines += [f"## {_caption(change, lang)}", "", f"{fence}cpp", code, fence, ""]
    return "\n".join(lines)


def _text(found: list[Change], lang: str, file_name: str) -> str:
    words = catalogue.changes_word
    lines = [words("heading", lang, file=file_name), ""]
    if not found:
        return "\n".join(lines + [words("nothing", lang)]) + "\n"
    lines += [words("count", lang, count=len(found)), ""]
    for change in found:
        lines += [f"== {_caption(change, lang)} ==", _quoted(change.definition), ""]
    return "\n".join(lines)
