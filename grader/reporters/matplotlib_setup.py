"""matplotlib for drawing off-screen, with a folder of its own it can write.

matplotlib keeps its font list in ~/.config/matplotlib (or $MPLCONFIGDIR). Where that
cannot be written (nobody's HOME is /nonexistent, a service user has none), it builds the
list again at every start, in a throwaway folder, and says so on stderr: 0.8 s a report
(bench/reports_without_home.py). There, it is given a folder of this user's own in the
temporary folder, private (0700), used only if it is a real folder of this user's (not a
link, nobody else's, writable by nobody else)."""

from __future__ import annotations

import os
import stat
import sys
import tempfile
from pathlib import Path


def matplotlib_agg():
    """matplotlib on its Agg back end, its config folder one it can write (chosen before its
    first import, which is when matplotlib reads it; every call after is the import alone)."""
    if "matplotlib" not in sys.modules and "MPLCONFIGDIR" not in os.environ and not _default_folder_writable():
        folder = own_folder()
        if folder is not None:
            os.environ["MPLCONFIGDIR"] = str(folder)
    import matplotlib

    matplotlib.use("Agg")
    return matplotlib


def _default_folder_writable() -> bool:
    """Whether matplotlib's own choice, $XDG_CONFIG_HOME or ~/.config, then matplotlib, can be made and written."""
    base = os.environ.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    folder = Path(base) / "matplotlib"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(folder, os.W_OK)


def own_folder() -> Path | None:
    """TMPDIR/kfgrade-matplotlib-UID, made 0700 if missing; None if what is there is not
    this user's own private folder (someone may have put it there first)."""
    folder = Path(tempfile.gettempdir()) / f"kfgrade-matplotlib-{os.getuid()}"
    try:
        folder.mkdir(mode=0o700, exist_ok=True)
        found = folder.lstat()
    except OSError:
        return None
    if not stat.S_ISDIR(found.st_mode) or found.st_uid != os.getuid() or found.st_mode & 0o077:
        return None
    return folder
