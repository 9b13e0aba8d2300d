"""Whether a text meant to be Japanese has English sentences in it: runs of three or more
English words, once what may stay in English is set aside (text in quotes, which names
Moodle's own English menus or a student's file; file names, paths, codes and identifiers;
the C++ of <pre> and <code> blocks, scripts and styles of a page)."""

from __future__ import annotations

import re
from html.parser import HTMLParser

QUOTED = re.compile(r"'[^'\n]*'|\"[^\"\n]*\"|「[^」\n]*」|`[^`\n]*`")
NOT_WORDS = re.compile(r"\S*[./_\\:=<>()\[\]{}\d@#%&|]\S*")  # file names, paths, codes, identifiers, numbers
ENGLISH_PHRASE = re.compile(r"\b[A-Za-z][a-z]+(?:[ ,;-]+[A-Za-z][a-z]*){2,}\b")


class _VisibleText(HTMLParser):
    SKIPPED = {"pre", "code", "script", "style", "svg"}

    def __init__(self):
        super().__init__()
        self.depth, self.parts = 0, []

    def handle_starttag(self, tag, attrs):
        self.depth += tag in self.SKIPPED
        self.parts += [v for k, v in attrs if k in ("title", "alt", "aria-label") and v]

    def handle_endtag(self, tag):
        self.depth -= tag in self.SKIPPED and self.depth > 0

    def handle_data(self, data):
        if not self.depth:
            self.parts.append(data)


def visible_text(page: str) -> str:
    """What a reader of the page sees as words (and its titles and labels), without its code."""
    parser = _VisibleText()
    parser.feed(page)
    return "\n".join(parser.parts)


def english_phrases(text: str) -> list[str]:
    """The English phrases of ``text`` (see the module's docstring)."""
    found = []
    for line in text.splitlines():
        line = NOT_WORDS.sub(" ", QUOTED.sub(" ", line))
        found += [m.group(0) for m in ENGLISH_PHRASE.finditer(line)]
    return found
