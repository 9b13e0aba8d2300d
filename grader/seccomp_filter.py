"""The seccomp filter of every sandboxed compile and run: built with libseccomp by
seccomp/export_filter.c (which lists the system calls it refuses, and why), once per
content and machine, and cached; bubblewrap loads it (--seccomp FD) just before it
runs the program."""

from __future__ import annotations

import hashlib
import platform
import subprocess
from pathlib import Path

from .cache import built_once, default_cache_dir

SOURCE = Path(__file__).parent / "seccomp" / "export_filter.c"
CC = "gcc"


class SeccompUnavailable(RuntimeError):
    """The filter cannot be built here (no C compiler or no libseccomp)."""


def seccomp_filter(cache_dir: Path | None = None) -> Path:
    """The filter as bubblewrap reads it (a BPF program), built on the first call."""
    key = hashlib.sha256(SOURCE.read_bytes() + platform.machine().encode()).hexdigest()[:20]
    return built_once(cache_dir or default_cache_dir(), f"seccomp-{key}", _build) / "filter.bpf"


def _build(folder: Path) -> None:
    """Compile export_filter.c against libseccomp in ``folder`` and leave its filter there."""
    try:
        built = subprocess.run([CC, "-O2", "-o", str(folder / "export_filter"), str(SOURCE), "-lseccomp"],
                               capture_output=True, text=True, timeout=120)
    except OSError as e:
        raise SeccompUnavailable(f"no C compiler ({CC}) to build the seccomp filter") from e
    if built.returncode != 0:
        raise SeccompUnavailable("the seccomp filter does not build (is libseccomp-dev installed? "
                                 "ci/setup.sh installs it): " + built.stderr.strip()[-300:])
    exported = subprocess.run([str(folder / "export_filter"), str(folder / "filter.bpf")], capture_output=True,
                              text=True, timeout=60)
    if exported.returncode != 0:
        raise SeccompUnavailable("the seccomp filter cannot be made: " + exported.stderr.strip()[-300:])
    (folder / "export_filter").unlink()
    folder.chmod(0o755)
