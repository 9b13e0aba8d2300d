"""The processes of a test's own runs, and no one else's: a test gives its gradings a
folder of their own (TMPDIR), and looks for processes that name it. Another grading on
the same machine (a batch beside the suite, another test run) is never counted."""

from __future__ import annotations

import os
import shutil
import signal
import tempfile
import time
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


def children_of(parent_pid: int) -> list[int]:
    """The processes ``parent_pid`` started that still run (any of its threads' children)."""
    children = []
    for task in Path(f"/proc/{parent_pid}/task").glob("*/children"):
        try:
            children += [int(pid) for pid in task.read_text().split()]
        except OSError:
            continue
    return children


def grading_processes(parent_pid: int) -> list[int]:
    """The grading processes a server or grading node started (multiprocessing's spawn
    children of ``parent_pid``): this test's own, found through its process."""
    found = []
    for pid in children_of(parent_pid):
        try:
            cmdline = Path(f"/proc/{pid}/cmdline").read_bytes()
        except OSError:
            continue
        if b"multiprocessing.spawn" in cmdline:
            found.append(pid)
    return found


def kill_grading_while_running(parent_pid: int, attempt_running, times: int, timeout_s: float = 120.0) -> None:
    """SIGKILL the grading process of ``parent_pid`` while a job runs its attempt 1, 2, ...
    ``times`` (attempt_running() is the attempt of the job, if it is running, else None)."""
    for attempt in range(1, times + 1):
        deadline = time.monotonic() + timeout_s
        while attempt_running() != attempt:
            assert time.monotonic() < deadline, f"attempt {attempt} did not start"
            time.sleep(0.05)
        children = grading_processes(parent_pid)
        assert len(children) == 1, children
        os.kill(children[0], signal.SIGKILL)
