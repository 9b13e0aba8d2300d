"""Finds and replaces top-level C++ function definitions by name.

The corpus of sample submissions is written as the model answer with one or two
functions replaced; this is the splicer that builds them, and the check that the
template's given code is the reference's.
"""

from __future__ import annotations

import re


def function_spans(source: str) -> dict[str, tuple[int, int]]:
    """Map each top-level function's name to the span of its definition.

    A definition starts at column 0 with ``TYPE NAME(`` and ends at the first
    ``}`` in column 0 after it, the style of reference/ and student_template/.
    """
    spans: dict[str, tuple[int, int]] = {}
    header = re.compile(r"^(?:static\s+)?[\w:<>]+\s+(\w+)\s*\(", re.M)
    for match in header.finditer(source):
        end = source.find("\n}", match.start())
        if end < 0:
            continue
        start = source.rfind("\n", 0, match.start()) + 1
        spans[match.group(1)] = (start, end + 2)
    return spans


def replace_functions(source: str, replacements: str) -> str:
    """Replace, in ``source``, every function that ``replacements`` defines.

    What ``replacements`` has besides those (a submission's own helpers, and any
    top-level code before its first function: includes, globals) is inserted
    before the first function replaced, or before the source's first function if
    it replaces none, so that it is declared before use.
    """
    new, old = function_spans(replacements), function_spans(source)
    replaced = [name for name in new if name in old]
    insert_at = min(old[name][0] for name in replaced) if replaced else min(start for start, _ in old.values())
    for name in sorted(replaced, key=lambda n: -old[n][0]):
        start, end = old[name]
        source = source[:start] + replacements[slice(*new[name])] + source[end:]
    first = min((start for start, _ in new.values()), default=len(replacements))
    prelude = replacements[:first].rstrip() + "\n\n" if replacements[:first].strip() else ""
    added = "".join(replacements[slice(*new[name])] + "\n\n" for name in new if name not in old)
    return source[:insert_at] + prelude + added + source[insert_at:]
