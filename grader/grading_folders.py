"""The folders gradings make in the temporary folder (a grading's build and runs; a service
grading process's kept programs), each locked by the process that made it for as long as it
lives, and the sweep of the ones whose maker was killed (SIGKILL, the OOM killer, a node's
power, a worker stopping a grading process at its deadline) before it could remove them: when
a server, a grading node or a batch starts, when a worker's grading process dies, and every
SWEEP_EVERY_S while a server or node runs.

The lock is flock(2) on the folder itself, taken before the folder gets its name (it is made
under MAKING_PREFIX, locked, then renamed): a folder named by SWEPT_PREFIXES whose lock can
be taken has no live maker, however young it is. The kernel lets a lock go when its holder
dies, however it dies. Nothing else is touched: not another user's folder, not a link, not
a folder of another name (an earlier kfgrade's, unlocked, are left alone).

The removal goes by open folders (openat, unlinkat), never by path, so a program of the
prisoner's uid still running (without bubblewrap, a process of a killed grading may live on)
cannot turn it on anything outside by swapping a folder for a link; folders nested deeper
than a path can name are moved up and removed from there; each round is bounded in time."""

from __future__ import annotations

import contextlib
import fcntl
import os
import stat
import tempfile
import threading
import time
import weakref
from dataclasses import dataclass
from typing import Callable

GRADING_PREFIX = "kfgrade-grading-"
FILMS_PREFIX = "kfgrade-kept-programs-"  # (an earlier kfgrade's kfgrade-films-* are not ours to sweep)
SWEPT_PREFIXES = (GRADING_PREFIX, FILMS_PREFIX)
MAKING_PREFIX = ".kfgrade-making-"  # a folder being made, not yet locked: swept only after SETTLE_S
SETTLE_S = 60.0
SWEEP_EVERY_S = 300.0
ROUND_BUDGET_S = 30.0  # a round stops there; what is left is the next round's
OPEN_FOLDERS = 64  # folders held open at once while emptying; deeper ones are moved up first
# where gradings make their folders besides the temporary folder: /tmp (head_start.grading_parent),
# and where Python's temporary folder falls back to when /tmp is full
FALLBACK_PARENTS = ("/tmp", "/var/tmp", "/usr/tmp")

_FOLDER = os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC


class LockedFolder:
    """A new folder in ``parent`` (named ``prefix`` and a random part), locked from before it
    has that name until cleanup() removes it (also when forgotten), or its maker dies. The
    lock's descriptor is close-on-exec: no program started here holds it."""

    def __init__(self, prefix: str, parent: str, mode: int = 0o711):
        making = tempfile.mkdtemp(prefix=MAKING_PREFIX, dir=parent)
        lock = os.open(making, _FOLDER)
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            self.name = _rename_to_new_name(making, parent, prefix)
            os.fchmod(lock, mode)
        except BaseException:
            os.close(lock)
            with contextlib.suppress(OSError):
                os.rmdir(making)
            raise
        self._remove = weakref.finalize(self, _remove_and_unlock, self.name, lock)

    def cleanup(self) -> None:
        """Remove the folder, then let its lock go (again: nothing)."""
        self._remove()


def _rename_to_new_name(making: str, parent: str, prefix: str) -> str:
    for _ in range(100):
        name = os.path.join(parent, prefix + os.urandom(8).hex())
        if os.path.lexists(name):
            continue
        try:
            os.rename(making, name)  # (onto nothing: a 64-bit name nobody has; an empty folder's would be replaced)
            return name
        except OSError:  # taken meanwhile (or another user's, in a sticky folder): another name
            continue
    raise FileExistsError(f"no free name for a folder in {parent}")


def _remove_and_unlock(name: str, lock: int) -> None:
    try:
        _empty(lock, time.monotonic() + ROUND_BUDGET_S)
        with contextlib.suppress(OSError):
            os.rmdir(name)
    finally:
        os.close(lock)


@dataclass(frozen=True)
class Swept:
    """What a sweep did: the folders it removed and the bytes of disk that freed, the folders of
    dead makers it could not remove wholly or did not reach in its time (the next round's), and
    the folders it found them in."""

    folders: int
    bytes: int
    kept: int
    parents: tuple[str, ...]


def sweep_left_folders(parents: tuple[str, ...] | None = None, budget_s: float = ROUND_BUDGET_S) -> Swept:
    """Remove this user's grading folders in ``parents`` (the temporary folder, and those of
    FALLBACK_PARENTS, where gradings make them) that no live process holds, within ``budget_s``."""
    parents = parents or tuple(dict.fromkeys((tempfile.gettempdir(), *FALLBACK_PARENTS)))
    deadline = time.monotonic() + budget_s
    folders = size = kept = 0
    found_in: dict[str, None] = {}
    for parent in parents:
        try:
            names = [entry.name for entry in os.scandir(parent)
                     if entry.name.startswith(SWEPT_PREFIXES) or entry.name.startswith(MAKING_PREFIX)]
        except OSError:
            continue
        for name in names:
            if time.monotonic() > deadline:
                return Swept(folders, size, kept + 1, tuple(found_in))
            removed = _remove_if_left(parent, name, deadline)
            if removed is True:
                continue
            found_in[parent] = None
            if removed is None:
                kept += 1
            else:
                folders, size = folders + 1, size + removed
    return Swept(folders, size, kept, tuple(found_in))


def _remove_if_left(parent: str, name: str, deadline: float) -> int | bool | None:
    """The bytes removed with ``parent``/``name``; True if it is not a left folder (a live
    maker's, another user's, not a folder, or one being made just now); None if it was left
    but is not wholly gone."""
    try:
        fd = os.open(os.path.join(parent, name), _FOLDER)
    except PermissionError:  # ours, with every permission taken (a program of its grading's uid)?
        fd = _opened_back(parent, name)
        if fd is None:
            return True
    except OSError:
        return True
    try:
        info = os.fstat(fd)
        being_made = name.startswith(MAKING_PREFIX) and time.time() - info.st_mtime < SETTLE_S
        if info.st_uid != os.geteuid() or not stat.S_ISDIR(info.st_mode) or being_made:
            return True
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            return True
        removed = _empty(fd, deadline)
        try:
            os.rmdir(os.path.join(parent, name))  # ours, in a folder whose sticky bit keeps it ours
        except FileNotFoundError:  # its maker removed it meanwhile, and then let go of it
            return True
        except OSError:
            return None
        return removed
    finally:
        os.close(fd)


def _opened_back(parent: str, name: str) -> int | None:
    """A folder in ``parent`` that a program left without read permission, opened (_reopened);
    None if it cannot be."""
    try:
        within = os.open(parent, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
    except OSError:
        return None
    try:
        return _reopened(within, name)
    finally:
        os.close(within)


def _reopened(within: int, name: str) -> int | None:
    """``name`` in the open folder ``within``, a folder of ours without read permission, opened
    with its owner's read and search permission given back (what else it had is kept: a live
    grading's goes on), by an O_PATH descriptor, never a path or a link (as open(2) says of
    O_PATH, /proc/self/fd names the folder itself); None if it cannot be."""
    try:
        path_only = os.open(name, os.O_PATH | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC, dir_fd=within)
    except OSError:
        return None
    try:
        os.chmod(f"/proc/self/fd/{path_only}", stat.S_IMODE(os.fstat(path_only).st_mode) | 0o500)
        return os.open(f"/proc/self/fd/{path_only}", os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
    except OSError:
        return None
    finally:
        os.close(path_only)


def _empty(top: int, deadline: float) -> int:
    """Remove what is in the open folder ``top`` (the bytes of disk the removed files freed), through
    folders a program left without permissions, by open folders only. A folder OPEN_FOLDERS
    deep is moved up into ``top`` and emptied from there, so that no more are held open."""
    removed, moved = 0, 0
    with contextlib.suppress(OSError):
        os.fchmod(top, 0o700)  # (a left folder: nobody passes through it any more)
    roots: list[str | None] = [None]  # folders moved up into top, to empty; None: top itself
    while roots and time.monotonic() < deadline:
        root = roots.pop()
        first = top if root is None else _open_folder(top, root)
        if first is None:  # what was moved up was no folder (swapped for a link): the name goes
            with contextlib.suppress(OSError):
                os.unlink(root, dir_fd=top)
            continue
        levels = [(first, _names(first), root)]  # (open folder, its entries left, its name in the one above)
        while levels and time.monotonic() < deadline:
            folder, names, own_name = levels[-1]
            if not names:
                levels.pop()
                if folder != top:
                    os.close(folder)
                    with contextlib.suppress(OSError):
                        os.rmdir(own_name, dir_fd=levels[-1][0] if levels else top)
                continue
            name = names.pop()
            try:
                info = os.stat(name, dir_fd=folder, follow_symlinks=False)
            except OSError:
                continue
            if not stat.S_ISDIR(info.st_mode):
                with contextlib.suppress(OSError):
                    os.unlink(name, dir_fd=folder)
                    removed += info.st_blocks * 512 if info.st_nlink <= 1 else 0  # the disk it frees
                continue
            if len(levels) >= OPEN_FOLDERS:  # deep: moved up (which needs its write permission), emptied from top
                opened = _open_folder(folder, name)
                if opened is not None:
                    os.close(opened)
                moved += 1
                up = f".deep-{moved}-{os.urandom(4).hex()}"
                with contextlib.suppress(OSError):
                    os.rename(name, up, src_dir_fd=folder, dst_dir_fd=top)
                    roots.append(up)
                continue
            inner = _open_folder(folder, name)
            if inner is None:  # not a folder any more (swapped for a link?): the name goes, not what it names
                with contextlib.suppress(OSError):
                    os.unlink(name, dir_fd=folder)
                continue
            levels.append((inner, _names(inner), name))
        for folder, _names_left, _name in levels:  # out of time: let go of what is open
            if folder != top:
                os.close(folder)
    return removed


def _open_folder(within: int, name: str) -> int | None:
    """``name`` in the open folder ``within`` opened as a folder (never through a link), with
    its owner's permissions given back (a program may have taken them); None if it is not a
    folder of ours."""
    try:
        fd = os.open(name, _FOLDER, dir_fd=within)
    except PermissionError:  # no read permission: reached by an O_PATH descriptor, never a path
        fd = _reopened(within, name)
        if fd is None:
            return None
    except OSError:
        return None
    with contextlib.suppress(OSError):
        os.fchmod(fd, 0o700)  # write and search, to empty it
    return fd


def _names(folder: int) -> list[str]:
    try:
        return os.listdir(folder)
    except OSError:
        return []


class FolderSweeper:
    """Sweeps in a thread of its own: at once, whenever now() is called, and every
    ``every_s``, until stop(); ``said`` is told of each round that removed or kept something
    (a failed round is tried again at the next)."""

    def __init__(self, said: Callable[[Swept], None], every_s: float = SWEEP_EVERY_S,
                 parents: tuple[str, ...] | None = None):
        self.said, self.every_s, self.parents = said, every_s, parents
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._sweep_every, name="kfgrade-folder-sweep", daemon=True)

    def start(self) -> "FolderSweeper":
        self._thread.start()
        return self

    def now(self) -> None:
        """Sweep soon (a grading process just died: its folder is left)."""
        self._wake.set()

    def stop(self, wait_s: float = 5.0) -> None:
        self._stop.set()
        self._wake.set()
        self._thread.join(wait_s)

    @property
    def running(self) -> bool:
        return self._thread.is_alive()

    def _sweep_every(self) -> None:
        while not self._stop.is_set():
            try:
                swept = sweep_left_folders(self.parents)
                if swept.folders or swept.kept:
                    self.said(swept)
            except Exception:  # noqa: BLE001 - a sweep (or its log line) never stops the rounds
                pass
            self._wake.wait(self.every_s)
            self._wake.clear()
