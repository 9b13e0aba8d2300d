"""The folders gradings make in the temporary folder (a grading's build and runs; a service
grading process's kept programs), each locked by the process that made it for as long as it
lives, and the sweep of the ones whose maker was killed (SIGKILL, the OOM killer, a node's
power) before it could remove them: at the start of a server, a grading node or a batch, and
every SWEEP_EVERY_S while a server or node runs (its worker kills a grading process that overran
its deadline, and that process's grading folder stays behind).

The lock is flock(2) on the folder itself: the kernel lets it go when its holder dies, however
it dies, so a folder whose lock can be taken has no live maker. A folder younger than
SETTLE_S is never swept (between its mkdtemp and its lock there are microseconds), nor one of
another user's, nor anything but a folder named by SWEPT_PREFIXES."""

from __future__ import annotations

import contextlib
import fcntl
import os
import tempfile
import threading
import time
import weakref
from dataclasses import dataclass
from typing import Callable

GRADING_PREFIX = "kfgrade-grading-"
FILMS_PREFIX = "kfgrade-films-"
SWEPT_PREFIXES = (GRADING_PREFIX, FILMS_PREFIX)
SETTLE_S = 60.0
SWEEP_EVERY_S = 300.0


class LockedFolder:
    """A new folder in ``parent``, locked until cleanup() removes it (or its maker dies); removed
    as tempfile.TemporaryDirectory removes its own (also when forgotten, and whatever modes a
    program left inside). The lock's descriptor is close-on-exec: no program started here holds it."""

    def __init__(self, prefix: str, parent: str, mode: int = 0o711):
        self._folder = tempfile.TemporaryDirectory(prefix=prefix, dir=parent)
        self.name = self._folder.name
        self._lock = os.open(self.name, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
        self._unlock = weakref.finalize(self, os.close, self._lock)
        fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        os.chmod(self.name, mode)

    def cleanup(self) -> None:
        """Remove the folder, then let its lock go (again: nothing)."""
        try:
            self._folder.cleanup()
        finally:
            self._unlock()


@dataclass(frozen=True)
class Swept:
    """What a sweep removed: how many folders, how many bytes in them, and where it looked."""

    folders: int
    bytes: int
    parents: tuple[str, ...]


def sweep_left_folders(parents: tuple[str, ...] | None = None, now: float | None = None) -> Swept:
    """Remove this user's grading folders in ``parents`` (the temporary folder and /tmp, where
    gradings make them) that nobody holds and are older than SETTLE_S."""
    parents = parents or tuple(dict.fromkeys((tempfile.gettempdir(), "/tmp")))
    now = time.time() if now is None else now
    folders = size = 0
    for parent in parents:
        try:
            entries = list(os.scandir(parent))
        except OSError:
            continue
        for entry in entries:
            if entry.name.startswith(SWEPT_PREFIXES) and _is_left(entry, now):
                removed = _remove_if_free(entry.path)
                if removed is not None:
                    folders, size = folders + 1, size + removed
    return Swept(folders, size, parents)


def sweep_now_and_every(every_s: float, said: Callable[[Swept], None], until: threading.Event,
                        parents: tuple[str, ...] | None = None) -> threading.Thread:
    """Sweep now, then every ``every_s`` in a thread of its own until ``until`` is set;
    ``said`` is told of each sweep that removed something (a failed sweep is tried again later)."""
    def sweep_once() -> None:
        try:
            swept = sweep_left_folders(parents)
        except Exception:  # noqa: BLE001 - a sweep must never stop a server; the next one tries again
            return
        if swept.folders:
            said(swept)

    def sweep_every() -> None:
        while not until.wait(every_s):
            sweep_once()

    sweep_once()
    thread = threading.Thread(target=sweep_every, name="kfgrade-folder-sweep", daemon=True)
    thread.start()
    return thread


def _is_left(entry: os.DirEntry, now: float) -> bool:
    try:
        info = entry.stat(follow_symlinks=False)
    except OSError:
        return False
    return entry.is_dir(follow_symlinks=False) and info.st_uid == os.geteuid() and now - info.st_mtime >= SETTLE_S


def _remove_if_free(path: str) -> int | None:
    """The bytes removed with the folder at ``path``, or None if its maker still holds it."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC)
    except OSError:
        return None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return None
        return _remove_tree(path)
    finally:
        os.close(fd)


def _remove_tree(top: str) -> int:
    """Remove the folder ``top`` and what is in it, also through folders a program left without
    read, write or search permission (its makers are dead: nothing moves under it); the bytes of
    the files removed. Without recursion: a program may have nested folders thousands deep."""
    removed = 0
    stack = [(top, False)]
    while stack:
        path, emptied = stack.pop()
        if emptied:
            with contextlib.suppress(OSError):
                os.rmdir(path)
            continue
        with contextlib.suppress(OSError):
            os.chmod(path, 0o700)  # a real folder, not a link (scandir said so)
        stack.append((path, True))
        try:
            entries = list(os.scandir(path))
        except OSError:
            continue
        for entry in entries:
            try:
                if entry.is_dir(follow_symlinks=False):
                    stack.append((entry.path, False))
                else:
                    size = entry.stat(follow_symlinks=False).st_size
                    os.unlink(entry.path)
                    removed += size
            except OSError:
                pass
    return removed
