"""Two files in two columns, line by line as a diff aligns them, for the class summary's
near-identical pairs. The files are a student's: the diff is bounded in lines and in time
(diff-match-patch's line mode, Myers' O(ND) diff with a deadline: past it, the alignment
is coarser, never wrong and never slow), so that no pair of files can hold up the
summary (a 20,000-line file of one repeated line made difflib's matcher run for hours)."""

from __future__ import annotations

import html

from diff_match_patch import diff_match_patch

MAX_LINES = 2000  # of each file shown (the assignment's file is about 300 lines)
MAX_CHARS = 64 << 10  # of each file shown (about 10 kB)
DIFF_SECONDS = 0.5  # the most one pair's alignment may take


def aligned_rows(left: list[str], right: list[str], seconds: float = DIFF_SECONDS
                 ) -> list[tuple[int | None, int | None, bool]]:
    """(left line index, right line index, same) a row: equal lines side by side, a run of
    removed lines beside the run of added lines that follows it."""
    dmp = diff_match_patch()
    dmp.Diff_Timeout = seconds
    # a line each (no line at all for an empty file, which "\n".join would give as one empty line)
    a, b, _ = dmp.diff_linesToChars("".join(line + "\n" for line in left), "".join(line + "\n" for line in right))
    diffs = dmp.diff_main(a, b, False)
    rows: list[tuple[int | None, int | None, bool]] = []
    i = j = 0
    pending: list[int] = []  # removed lines waiting for the added ones beside them

    def flush() -> None:
        rows.extend((k, None, False) for k in pending)
        pending.clear()

    for op, chars in diffs:
        count = len(chars)
        if op == 0:
            flush()
            rows.extend((i + k, j + k, True) for k in range(count))
            i, j = i + count, j + count
        elif op == -1:
            pending.extend(range(i, i + count))
            i += count
        else:
            beside, rest = pending[:count], pending[count:]
            rows.extend((k, j + n, False) for n, k in enumerate(beside))
            rows.extend((None, j + n, False) for n in range(len(beside), count))
            pending[:] = rest
            j += count
    flush()
    return rows


def side_by_side(a: str, b: str, given: set[str]) -> str:
    """The two files (their first MAX_LINES lines, MAX_CHARS characters) in two columns; a line both wrote (not a
    line of the template) is marked."""
    e = html.escape
    left, right = a[:MAX_CHARS].splitlines()[:MAX_LINES], b[:MAX_CHARS].splitlines()[:MAX_LINES]
    rows = []
    for i, j, same in aligned_rows(left, right):
        x = left[i] if i is not None else ""
        y = right[j] if j is not None else ""
        shared = same and x.strip() and x not in given
        cls = " class='shared'" if shared else (" class='given'" if same else "")
        rows.append(f"<tr{cls}><td>{'' if i is None else i + 1}</td><td><pre>{e(x)}</pre></td>"
                    f"<td>{'' if j is None else j + 1}</td><td><pre>{e(y)}</pre></td></tr>")
    return f"<table class='side-by-side'>{''.join(rows)}</table>"
