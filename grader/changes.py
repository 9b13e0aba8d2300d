"""What a student changed against the template: the file's top-level definitions (each
function, and any other definition: a global, a struct, an array's initialiser), compared
as code, that is as tokens with comments and whitespace left out. The report PDF's check
reads it (which functions the PDF should quote), and so can a listing of the changes.

A definition's text begins with the comment lines right above it, but for the lines that
the template has above a later definition: those stay that definition's (_comments_home).

A small scanner, not a C++ parser: it knows comments, string and character literals,
raw strings, preprocessor lines and braces, which is all it takes to find where each
top-level definition begins and ends in the files of this assignment.
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass, replace

TOKEN = re.compile(r"""R"(?P<delim>[^()\s]{0,16})\(.*?\)(?P=delim)"|"(?:\\.|[^"\\\n])*"|'(?:\\.|[^'\\\n])*'"""
                   r"""|[A-Za-z_]\w*|\d[\w.]*(?:[eE][-+]?\d+)?\w*|::|->|[-+*/%&|^!=<>]=|&&|\|\||<<|>>|\+\+|--|\S""",
                   re.S)
COMMENT_OR_LITERAL = re.compile(r"""//[^\n]*|/\*.*?\*/|R"(?P<delim>[^()\s]{0,16})\(.*?\)(?P=delim)"|"(?:\\.|[^"\\\n])*"|'(?:\\.|[^'\\\n])*'""",
                                re.S)
SCOPE_KEYWORDS = ("namespace", "extern")  # blocks whose content is itself top level
TYPE_KEYWORDS = ("struct", "class", "enum", "union")


def without_comments(source: str) -> str:
    """The source with every comment made a space (literals kept as they are)."""
    return COMMENT_OR_LITERAL.sub(lambda m: m.group(0) if m.group(0)[0] in "\"'R" else " ", source)


def tokens(source: str) -> tuple[str, ...]:
    """The source's tokens, comments and whitespace left out."""
    return tuple(m.group(0) for m in TOKEN.finditer(without_comments(source)))


@dataclass(frozen=True)
class Definition:
    """One top-level definition of a file."""

    name: str
    kind: str  # "function", "type" or "variable"
    text: str  # as it stands in the file, with the comment lines right above it
    line: int  # its text's first line, from 1
    tokens: tuple[str, ...]
    comment: str = ""  # its own comment where that stands apart, other definitions put between (_comments_home)
    comment_line: int = 0  # that comment's first line

    @property
    def body(self) -> tuple[str, ...]:
        """A function's tokens from its opening brace (the parameters' names may differ in a quote)."""
        return self.tokens[self.tokens.index("{"):] if "{" in self.tokens else self.tokens


def _mask(source: str) -> str:
    """The source with comments, literals and preprocessor lines blanked out (the same
    length and line breaks), so that braces and semicolons can be counted."""
    def blank(m: re.Match) -> str:
        return re.sub(r"[^\n]", " ", m.group(0))
    masked = COMMENT_OR_LITERAL.sub(blank, source)
    return re.sub(r"^[ \t]*#(?:[^\n]*\\\n)*[^\n]*", blank, masked, flags=re.M)


def _matching_brace(masked: str, start: int) -> int:
    """The index just past the brace that closes the one at start (the end if none does)."""
    depth = 0
    for i in range(start, len(masked)):
        if masked[i] == "{":
            depth += 1
        elif masked[i] == "}":
            depth -= 1
            if depth == 0:
                return i + 1
    return len(masked)


def _name(header: str) -> tuple[str, str] | None:
    """(name, kind) of a definition from its masked header, or None for what defines nothing
    (a prototype, a using-declaration, a stray semicolon)."""
    words = re.findall(r"[A-Za-z_][\w:]*|[()=\[{]", header)
    if not words:
        return None
    if words[0] in TYPE_KEYWORDS or (words[0] == "typedef" and len(words) > 1 and words[1] in TYPE_KEYWORDS):
        named = [w for w in words[1:] if w not in TYPE_KEYWORDS and w not in "()=[{" and w != "class"]
        return (named[0] if named else words[0]), "type"
    if words[0] in ("using", "typedef", "template") and "(" not in words:
        return None
    if "=" in words and ("(" not in words or words.index("=") < words.index("(")):
        before = words[:words.index("=")]
        names = [w for w in before if w not in "()[{"]
        return (names[-1], "variable") if names else None
    if "(" in words:
        before = [w for w in words[:words.index("(")] if w not in "=[{"]
        if not before:
            return None
        return before[-1], "function"
    names = [w for w in words if w not in "()=[{"]
    if len(names) >= 2 and names[0] not in ("return", "using"):
        return names[-1], "variable"
    return None


def definitions(source: str, template: str | None = None) -> list[Definition]:
    """Every top-level definition, in the file's order (inside a namespace too); with the
    template, a comment the template has above a definition stays that definition's."""
    masked = _mask(source)
    found: list[Definition] = []
    _scan(source, masked, 0, len(masked), found)
    return found if template is None else _comments_home(found, definitions(template))


def _scan(source: str, masked: str, start: int, end: int, found: list[Definition]) -> None:
    statement = start  # where the current top-level statement began
    i = start
    while i < end:
        c = masked[i]
        if c == ";":
            _add(source, masked, statement, i + 1, found, block=False)
            statement = i + 1
        elif c == "{":
            header = masked[statement:i].strip()
            close = _matching_brace(masked, i)
            if header.split(" ", 1)[0] in SCOPE_KEYWORDS:
                _scan(source, masked, i + 1, close - 1, found)
                statement = i = close
                continue
            stop = close
            if re.match(r"(?:typedef\s+)?(?:struct|class|enum|union)\b", header) or "=" in header:
                semicolon = masked.find(";", close)
                stop = semicolon + 1 if semicolon >= 0 else close
            _add(source, masked, statement, stop, found, block=True)
            statement = i = stop
            continue
        i += 1


def _with_leading_comment(source: str, begin: int) -> int:
    """Where a definition starts with the comment lines right above it (no blank line between):
    what a student wrote to explain it belongs to its listing."""
    line_start = source.rfind("\n", 0, begin) + 1
    if source[line_start:begin].strip():
        return begin  # the definition does not begin its line
    while line_start > 0:
        previous = source.rfind("\n", 0, line_start - 1) + 1
        if not _is_comment_line(source[previous:line_start - 1]):
            break
        line_start = previous
    return line_start if source[line_start:begin].strip() else begin


def _is_comment_line(line: str) -> bool:
    line = line.strip()
    return line.startswith("//") or (line.startswith("/*") and line.endswith("*/"))


def _leading_comment(d: Definition) -> list[str]:
    """The comment lines a definition's text begins with."""
    lines = d.text.split("\n")
    count = next((i for i, line in enumerate(lines) if not _is_comment_line(line)), len(lines))
    return lines[:count]


def _comments_home(found: list[Definition], given: list[Definition]) -> list[Definition]:
    """The definitions with their own comments: a student who puts a helper between a task's
    comment and its signature has not made the comment the helper's. The lines a definition's
    comment begins with that the template has above a later definition (and not above this
    one) are the nearest such definition's comment."""
    theirs: dict[str, set[str]] = {}
    for d in given:
        theirs.setdefault(d.name, {line.strip() for line in _leading_comment(d)})
    found = list(found)
    where: dict[str, list[int]] = {}
    for j, d in enumerate(found):
        where.setdefault(d.name, []).append(j)
    for i, d in enumerate(found):
        lines = _leading_comment(d)
        own = theirs.get(d.name, set())
        homes = []  # (index, lines moved) of each later definition whose template comment this begins with
        for name, wanted in theirs.items():  # the template's few definitions, however long the file
            count = next((k for k, line in enumerate(lines) if line.strip() not in wanted - own), len(lines))
            places = where.get(name, [])
            after = bisect.bisect_right(places, i)
            if name != d.name and after < len(places) and any(re.search(r"\w", line) for line in lines[:count]):
                homes.append((places[after], count))
        if not homes:
            continue
        j, count = min(homes)
        home, moved = found[j], lines[:count]
        if home.comment or {line.strip() for line in moved} <= {line.strip() for line in _leading_comment(home)}:
            continue  # it was given one already, or has this one right above it too (a copy)
        found[i] = replace(d, text="\n".join(d.text.split("\n")[count:]), line=d.line + count)
        found[j] = replace(home, comment="\n".join(moved), comment_line=d.line)
    return found


def _add(source: str, masked: str, start: int, stop: int, found: list[Definition], block: bool) -> None:
    header = masked[start:stop].strip()
    if not header:
        return
    if not block and "(" in header.split("=")[0] and "=" not in header:
        return  # a prototype
    named = _name(masked[start:masked.find("{", start) if block else stop])
    if named is None:
        return
    begin = _with_leading_comment(source, start + (len(masked[start:stop]) - len(masked[start:stop].lstrip())))
    text = source[begin:stop]
    found.append(Definition(named[0], named[1], text, source.count("\n", 0, begin) + 1, tokens(text)))


@dataclass(frozen=True)
class Change:
    """A definition of the student's file that is not the template's."""

    definition: Definition
    added: bool  # the template has no definition of this name (else it was changed)


def changes(source: str, template: str) -> list[Change]:
    """The definitions of source that the template lacks or that differ from the template's
    as tokens, in source's order; a name defined twice is matched by its order."""
    given: dict[tuple[str, int], tuple[str, ...]] = {}
    counts: dict[str, int] = {}
    for d in definitions(template):
        counts[d.name] = counts.get(d.name, 0) + 1
        given[(d.name, counts[d.name])] = d.tokens
    found, seen = [], {}
    for d in definitions(source, template):
        seen[d.name] = seen.get(d.name, 0) + 1
        key = (d.name, seen[d.name])
        if given.get(key) != d.tokens:
            found.append(Change(d, added=key not in given))
    return found


def changed_definitions(source: str, template: str) -> list[Definition]:
    """The definitions of changes(), without whether each was added or changed."""
    return [c.definition for c in changes(source, template)]
