"""Which characters a listing of `kfgrade changes` draws but its PDF reads back as another
one, or as none: the measurement behind MISREAD in grader/reporters/listing_tex.py.

    .venv/bin/python bench/listing_characters.py          # as shipped: prints no character read wrong
    .venv/bin/python bench/listing_characters.py --bare   # without MISREAD's ActualText: what MISREAD holds

Sets every character that Adobe-Japan1 has (by the UniJIS-UTF16-H and UniJIS-UCS2-H CMaps
of TeX Live) but the ideographs, and the letters upTeX leaves to LaTeX, one a comment line
of a listing; compiles the report with upLaTeX + dvipdfmx and with LuaLaTeX; reads each
PDF back with pdftotext; and prints, for each engine, the characters that came back as
another one (whitespace aside, composed forms the same) or as nothing although drawn, as
ranges of code points; then how many came back as nothing (the fonts lack them: no
ActualText draws a glyph).
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import unicodedata
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT))

from grader.reporters import listing_tex  # noqa: E402

PREAMBLES = {"uplatex": r"\documentclass[uplatex,dvipdfmx]{jsarticle}", "lualatex": r"\documentclass{ltjsarticle}"}
LINE = re.compile(r"U\+([0-9A-F]{4}) \[(.*)\]\s*$")


def cmap_code_points(name: str) -> set[int]:
    path = subprocess.run(["kpsewhich", "-format=cmap", name], capture_output=True, text=True, check=True).stdout.strip()
    text = Path(path).read_text(encoding="latin-1")
    points = {int(a, 16) for a in re.findall(r"^<([0-9a-f]{4})>\s+\d+$", text, re.M)}
    for first, last in re.findall(r"^<([0-9a-f]{4})>\s*<([0-9a-f]{4})>\s+\d+$", text, re.M):
        points.update(range(int(first, 16), int(last, 16) + 1))
    return points


def characters(adobe: set[int]) -> list[int]:
    """Adobe-Japan1's characters and upTeX's Latin letters, but ASCII, the ideographs and radicals,
    and what is not drawn (controls, marks, spaces)."""
    shown = []
    for c in sorted(adobe | set(range(0xC0, 0x250)) | set(range(0x1E00, 0x1F00))):
        name = unicodedata.name(chr(c), "")
        if c < 0x80 or 0xD800 <= c < 0xE000 or unicodedata.category(chr(c))[0] in "CMZ" or not name:
            continue
        if name.startswith(("CJK UNIFIED", "CJK COMPATIBILITY IDEOGRAPH", "KANGXI", "CJK RADICAL", "HANGUL")):
            continue
        shown.append(c)
    return shown


def read_back(engine: str, points: list[int], folder: Path) -> dict[int, str]:
    """Each character's line as pdftotext reads the engine's PDF."""
    body = "\n".join(listing_tex.listing_body(f"// U+{c:04X} [{chr(c)}]") for c in points)
    fragment = "\n".join([listing_tex.AS_TYPED_DEFINITION, listing_tex.LETTER_DEFINITION, listing_tex.KANA_DEFINITION,
                          listing_tex.STYLE_DEFINITION,
                          rf"\begin{{lstlisting}}[style={listing_tex.STYLE}]", body, r"\end{lstlisting}"])
    (folder / "changes.tex").write_text(fragment, encoding="utf-8")
    (folder / "report.tex").write_text(PREAMBLES[engine] + "\n\\usepackage{listings}\n\\begin{document}\n"
                                       "\\input{changes}\n\\end{document}\n", encoding="utf-8")
    commands = [[engine, "-interaction=nonstopmode", "-halt-on-error", "report.tex"]]
    if engine == "uplatex":
        commands.append(["dvipdfmx", "-q", "report.dvi"])
    for command in commands:
        subprocess.run(command, cwd=folder, capture_output=True, timeout=600, check=True)
    text = subprocess.run(["pdftotext", "-layout", "-enc", "UTF-8", "report.pdf", "-"], cwd=folder,
                          capture_output=True, timeout=120, check=True).stdout.decode("utf-8")
    return {int(m.group(1), 16): m.group(2) for m in map(LINE.search, text.split("\n")) if m}


def ranges(points: list[int]) -> str:
    spans: list[list[int]] = []
    for c in points:
        if spans and spans[-1][1] == c - 1:
            spans[-1][1] = c
        else:
            spans.append([c, c])
    return ", ".join(f"(0x{a:04X}, 0x{b:04X})" for a, b in spans)


def main() -> None:
    if "--bare" in sys.argv:
        listing_tex.MISREAD = frozenset()  # measure what the fonts do without the ActualText
    adobe = cmap_code_points("UniJIS-UTF16-H") | cmap_code_points("UniJIS-UCS2-H")
    points = characters(adobe)
    for engine in PREAMBLES:
        with tempfile.TemporaryDirectory() as folder:
            got = {c: unicodedata.normalize("NFC", re.sub(r"\s", "", text)) for c, text in
                   read_back(engine, points, Path(folder)).items()}
        # upLaTeX draws each character of the CMaps (a CID) even where the PDF reads nothing;
        # for LuaLaTeX nothing (or U+FFFD) means a glyph its fonts lack
        lacking = [c for c in points if got.get(c, "") in ("", "\ufffd") and not (engine == "uplatex" and c in adobe)]
        wrong = [c for c in points if got.get(c) != unicodedata.normalize("NFC", chr(c)) and c not in lacking]
        print(f"{engine}: {len(points)} characters, {len(wrong)} read back as another or as none:")
        print("   ", ranges(wrong) or "none", "".join(map(chr, wrong)))
        print(f"    {len(lacking)} not drawn (the fonts lack them)")


if __name__ == "__main__":
    main()
