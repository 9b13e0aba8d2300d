"""`kfgrade cache --build`: everything a grading builds once, built now (at install time,
as root), so that a VPL evaluation, a new prisoner uid with an empty HOME every time,
starts warm: the seccomp filter, the harness's objects, the precompiled header, the
reference with its mutants, and the reference's samples for every assignment that comes
with kfgrade at its own seed."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from .build import Toolchain
from .reference_runs import ReferenceRuns
from .rubric import assignment_names, load_assignment
from .seccomp_filter import seccomp_filter


def build_cache(toolchain: Toolchain) -> list[str]:
    """Build every shared part into toolchain.cache_dir, readable by all and writable by its
    owner only; the lines to print."""
    done = [f"seccomp filter    {seccomp_filter(toolchain.cache_dir)}"]
    done.append(f"harness objects   {toolchain.harness_objects()[0].parent}")
    done.append(f"precompiled header {toolchain.precompiled_header()}")
    binary = toolchain.reference_binary()
    done.append(f"reference         {binary}")
    with tempfile.TemporaryDirectory(prefix="kfgrade-cache-") as tmp:
        for name in assignment_names():
            ReferenceRuns(toolchain, Path(tmp) / name).run_all(load_assignment(name))
            done.append(f"samples of        {name}")
    _readable_by_all(toolchain.cache_dir)
    return done


def _readable_by_all(folder: Path) -> None:
    """Everything under folder: readable (and folders passable) by all, writable by the owner only."""
    folder.chmod(0o755)
    for root, dirs, files in os.walk(folder):
        for name in dirs:
            os.chmod(os.path.join(root, name), 0o755)
        for name in files:
            path = os.path.join(root, name)
            os.chmod(path, 0o755 if os.access(path, os.X_OK) else 0o644)
