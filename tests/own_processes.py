"""The processes of a test's own runs, and no one else's: a test gives its gradings a
folder of their own (TMPDIR), and looks for processes that name it. Another grading on
the same machine (a batch beside the suite, another test run) is never counted."""

from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path


def processes_mentioning(folder: Path) -> list[str]:
    """Command lines of running (not zombie) processes that name ``folder``."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            cmdline = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            state = Path(f"/proc/{pid}/stat").read_bytes().rsplit(b")", 1)[1].split()[0]
        except (OSError, IndexError):
            continue
        if state != b"Z" and str(folder) in cmdline:
            found.append(f"{pid}: {cmdline}")
    return found


@contextmanager
def own_folder(prefix: str, parent: str | None = None):
    """A temporary folder of a test's own (in ``parent``, else the temporary folder), which
    prisoner uids can pass through."""
    folder = Path(tempfile.mkdtemp(prefix=prefix, dir=parent))
    folder.chmod(0o755)
    try:
        yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)
