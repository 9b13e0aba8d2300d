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
    """Replace, in ``source``, every function that ``replacements`` defines."""
    new_spans = function_spans(replacements)
    if not new_spans:
        raise ValueError("the replacement text defines no function")
    for name, (start, end) in sorted(new_spans.items(), key=lambda item: -function_spans(source)[item[0]][0]):
        old_start, old_end = function_spans(source)[name]
        source = source[:old_start] + replacements[start:end] + source[old_end:]
    return source
