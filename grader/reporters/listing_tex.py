r"""A definition's code as the body of an `lstlisting` that upLaTeX and LuaLaTeX both set as typed.

listings gathers letters into words before it sets them; under upLaTeX a Japanese
character does not wait with them (the cause jlisting.sty patches, which Debian's TeX Live
lacks), so it comes out ahead of the letters before it: a comment `(-180°, 180°]` printed
as `° (-180, ° 180]`, and the `s` of `u = 1 - s（` after 係数は. So everything that is not
plain ASCII code goes through listings' escape to LaTeX (`escapechar`), where both engines
set it as text: every comment, every string and character literal, and any other run of
characters that are not printable ASCII. Inside an escape:

- each ASCII character LaTeX treats specially is `{\char N}`: the typewriter font's own
  glyph at its ASCII place, which OT1 (upLaTeX's default), T1 and TU (LuaLaTeX) share;
- `'` and `` ` `` are the upright quotes (textcomp's, in the kernel), not OT1's curly ones;
- a space is `\ `, so that runs of spaces keep their width;
- two equal characters that T1's fonts would join (`--`, `,,`, `<<`, `>>`) get `{}` between;
- an escape begins with `{}`: LuaTeX-ja's reader of escaped text (lltjp-listings
  2022-05-22) stops with "Undefined control sequence" on one that begins with two equal
  characters (`//`) or with a Japanese one;
- a character in MISREAD (drawn right, read back from the PDF as another one or as none)
  is `\kfgradeAsTyped`, an ActualText that makes the PDF's text the typed character;
- a letter in OT1_LACKS is `\kfgradeLetter`, which upLaTeX draws from its Japanese font,
  and a half-width kana `\kfgradeKana`, which LuaTeX-ja sets as a Japanese character.

The fragment needs nothing but `\usepackage{listings}`: the three commands and the style
are defined at its top, and the style, applied to its own listings only, leaves the
report's other listings as they were.
"""

from __future__ import annotations

import re
import unicodedata

from ..changes import COMMENT_OR_LITERAL, Definition

STYLE = "kfgradechanges"
ESCAPE = "`"  # no C++ token: outside comments and literals (escaped whole) only in a broken file, and escaped there too
STYLE_DEFINITION = (
    r"\lstdefinestyle{" + STYLE + r"}{language=C++,basicstyle=\ttfamily\small,numbers=left,numberstyle=\tiny,"
    r"breaklines=true,columns=fullflexible,keepspaces=true,frame=single,showstringspaces=false,"
    r"extendedchars=false,escapechar=" + ESCAPE + "}")
# The PDF's text of the character #2 is #1 (UTF-16 hex): LuaTeX's literal, or dvipdfmx's.
AS_TYPED_DEFINITION = (r"\providecommand\kfgradeAsTyped[2]{\ifdefined\pdfextension"
                       r"\pdfextension literal direct{/Span<</ActualText<FEFF#1>>>BDC}#2"
                       r"\pdfextension literal direct{EMC}"
                       r"\else\special{pdf:literal direct /Span<</ActualText<FEFF#1>>>BDC}#2"
                       r"\special{pdf:literal direct EMC}\fi}")
# upLaTeX (\enablecjktoken is upTeX's) draws the letter #2 (U+#1) with \kchar, from its Japanese font.
LETTER_DEFINITION = r'\providecommand\kfgradeLetter[2]{\ifdefined\enablecjktoken\kchar"#1\else#2\fi}'
# LuaTeX-ja (\ltjjachar) sets the half-width kana #2 (U+#1) as a Japanese character.
KANA_DEFINITION = r'\providecommand\kfgradeKana[2]{\ifdefined\ltjjachar\ltjjachar"#1\relax\else#2\fi}'
SPECIAL = set("\\{}$&#^_%~")
QUOTES = {"'": r"\textquotesingle{}", "`": r"\textasciigrave{}"}  # upright, as typed (OT1's tt curls them)
LIGATURES = set("-,<>")  # doubled, T1's typewriter fonts join them (– „ « »)
# The characters that are drawn but read back from the PDF as another character or as
# none: the full-width minus U+FF0D as the minus U+2212 and U+FF5E as U+301C (Adobe-Japan1
# fonts give both one glyph), the quotes “” as nothing under upLaTeX (a glyph of no code
# point), OT1's â as a and a spacing ˆ (no combining accent). Measured by
# bench/listing_characters.py --bare (Debian 12: TeX Live 2022, dvipdfmx, LuaTeX-ja with
# HaranoAji, poppler 22.12): each character Adobe-Japan1 has but the ideographs, set in a
# listing by both engines and read back with pdftotext.
MISREAD = frozenset(
    c for first, last in (
        (0x00C2, 0x00C3), (0x00CA, 0x00CA), (0x00CE, 0x00CE), (0x00D1, 0x00D1), (0x00D4, 0x00D5),
        (0x00DB, 0x00DB), (0x00E2, 0x00E3), (0x00EA, 0x00EA), (0x00EC, 0x00EF), (0x00F1, 0x00F1),
        (0x00F4, 0x00F5), (0x00FB, 0x00FB), (0x01C0, 0x01C0), (0x02C9, 0x02CB), (0x0FD6, 0x0FD6),
        (0x1E9E, 0x1E9E), (0x2011, 0x2011), (0x2013, 0x2014), (0x2018, 0x2019), (0x201C, 0x201D),
        (0x203E, 0x203E), (0x207F, 0x207F), (0x2150, 0x2152), (0x2189, 0x2189), (0x2195, 0x2195),
        (0x21F5, 0x21F5), (0x2219, 0x2219), (0x223C, 0x223C), (0x229D, 0x229D), (0x22C4, 0x22C4),
        (0x22EE, 0x22EF), (0x2300, 0x2300), (0x239F, 0x239F), (0x23A2, 0x23A2), (0x23A5, 0x23A5),
        (0x23AA, 0x23AA), (0x244A, 0x244A), (0x25FB, 0x25FC), (0x2612, 0x2612), (0x26AA, 0x26AB),
        (0x26BD, 0x26BE), (0x26CB, 0x26CB), (0x27BF, 0x27BF), (0x29C8, 0x29C8), (0x2B1A, 0x2B1A),
        (0x2B25, 0x2B26), (0x2B29, 0x2B29), (0x2B60, 0x2B65), (0x2B82, 0x2B83), (0x2B95, 0x2B95),
        (0x2B97, 0x2B97), (0x2E40, 0x2E40), (0x301E, 0x301E), (0x3244, 0x3244), (0x32FF, 0x32FF),
        (0xA7B5, 0xA7B5), (0xAB53, 0xAB53), (0xFE17, 0xFE19), (0xFE30, 0xFE30), (0xFF0D, 0xFF0D),
        (0xFF5E, 0xFF5E))
    for c in range(first, last + 1))
# The letters upTeX leaves to LaTeX (\kcatcode 15) that LaTeX's OT1 has no glyph or accent for:
# "Command \k unavailable in encoding OT1" and the like, an error that stops the report.
OT1_LACKS = frozenset("ÐÞðþ" + "".join(map(chr, [*range(0x100, 0x250), *range(0x1E00, 0x1F00)])))
# Half-width katakana: in an escape, LuaTeX-ja drops the last of a run of them (ｱｲｳ gave ｱｲ).
HALFWIDTH_KANA = frozenset(map(chr, range(0xFF61, 0xFFA0)))
# What listings cannot be given as it is, outside comments and literals.
NOT_PLAIN = re.compile(r"[^\n\x20-\x5b\x5d-\x5f\x61-\x7e]+")  # printable ASCII but the backslash and the backquote


def escaped_text(text: str) -> str:
    """One line of text set as typed inside listings' escape (typewriter font)."""
    out = []
    for i, c in enumerate(text):
        if c in LIGATURES and c == text[i - 1:i]:
            out.append("{}")
        if c == " ":
            out.append("\\ ")
        elif c in QUOTES:
            out.append(QUOTES[c])
        elif c in SPECIAL:
            out.append("{\\char%d}" % ord(c))
        elif unicodedata.category(c) == "Cc":
            out.append("?")  # a control character: no font draws it, and TeX takes ^^L for its own
        else:
            out.append("\\kfgradeAsTyped{%04X}{%s}" % (ord(c), _glyph(c)) if ord(c) in MISREAD else _glyph(c))
    return "".join(out)


def _glyph(c: str) -> str:
    """A character that is not ASCII, drawn where each engine draws it right."""
    if c in OT1_LACKS:
        return "\\kfgradeLetter{%04X}{%s}" % (ord(c), c)
    if c in HALFWIDTH_KANA:
        return "\\kfgradeKana{%04X}{%s}" % (ord(c), c)
    return c


def _escaped(piece: str) -> str:
    """A piece of code escaped line by line (an escape does not run across lines)."""
    return "\n".join(ESCAPE + "{}" + escaped_text(line) + ESCAPE if line else "" for line in piece.split("\n"))


def listing(d: Definition) -> tuple[int, str]:
    """The first line number and the body of a definition's listing: its own comment that
    stands apart comes first, and the numbers then jump to the definition's own line."""
    if not d.comment:
        return d.line, listing_body(d.text)
    jump = ESCAPE + r"\setcounter{lstnumber}{%d}" % (d.line - 1) + ESCAPE  # the next line is numbered d.line
    return d.comment_line, listing_body(d.comment) + jump + "\n" + listing_body(d.text)


def listing_body(code: str) -> str:
    """The code as an lstlisting's body in the style STYLE: plain ASCII code given to
    listings as it is, comments, literals and anything else escaped to LaTeX."""
    code = "\n".join(line.expandtabs(8) for line in code.split("\n"))  # listings' tabsize, as escapes have no tabs
    out, end = [], 0
    for m in COMMENT_OR_LITERAL.finditer(code):
        out.append(_plain(code[end:m.start()]))
        out.append(_escaped(m.group(0)))
        end = m.end()
    out.append(_plain(code[end:]))
    return "".join(out)


def _plain(code: str) -> str:
    return NOT_PLAIN.sub(lambda m: _escaped(m.group(0)), code)
