"""Where the grader keeps what it builds once per content (the harness's objects, the
reference, the precompiled header, the sandbox's seccomp filter).

Root's cache is /var/cache/kfgrade; `kfgrade cache --build` fills it at install time.
Any other user (a VPL prisoner, a new uid with a fresh HOME at every evaluation) reads
an entry there only if nobody but root can have written it (root owns it and every
folder above it, and none is writable by group or others), and builds what is missing
in a cache of its own: never in one shared with other users, where one student's
program could change the next one's grade."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Callable


INSTALLED_CACHE = Path("/var/cache/kfgrade")


def _only_root_can_write(path: Path) -> bool:
    """Root owns it, nobody else may write it, and this user may read it (and pass a folder)."""
    st = os.lstat(path)
    readable = os.access(path, os.R_OK | (os.X_OK if os.path.isdir(path) else 0))
    return st.st_uid == 0 and not st.st_mode & 0o022 and not os.path.islink(path) and readable


def installed_entry(name: str, cache_dir: Path) -> Path | None:
    """``name`` in the installed cache, for a user who is not root and has no cache of their
    choosing; None unless root alone can have written it, and all that it holds."""
    if os.geteuid() == 0 or cache_dir == INSTALLED_CACHE:
        return None
    entry = INSTALLED_CACHE / name
    try:
        if not entry.is_dir() or not all(_only_root_can_write(p) for p in [entry, *entry.parents][::-1]):
            return None
        for root, dirs, files in os.walk(entry):
            if not all(_only_root_can_write(Path(root) / n) for n in dirs + files):
                return None
    except OSError:
        return None
    return entry


def default_cache_dir() -> Path:
    """$KFGRADE_CACHE, else /var/cache/kfgrade for root (prisoner uids read the precompiled
    header there, and cannot pass /root), else ~/.cache/kfgrade."""
    if os.environ.get("KFGRADE_CACHE"):
        return Path(os.environ["KFGRADE_CACHE"])
    return INSTALLED_CACHE if os.geteuid() == 0 else Path.home() / ".cache" / "kfgrade"


def built_once(cache_dir: Path, name: str, build: Callable[[Path], None]) -> Path:
    """The folder ``cache_dir/name`` (or the installed cache's, for another user), made by
    build(tmpdir) the first time: in a temporary folder beside it, renamed into place at
    once, so that a reader never sees half of it and two processes building it at the same
    time both end with one whole copy."""
    final = cache_dir / name
    if final.is_dir():
        return final
    if (installed := installed_entry(name, cache_dir)) is not None:
        return installed
    cache_dir.mkdir(mode=0o755, parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=cache_dir))
    try:
        build(tmp)
        tmp.chmod(0o755)  # readable by prisoner uids, writable by its builder only
        os.rename(tmp, final)
    except OSError:
        if not final.is_dir():
            raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return final
