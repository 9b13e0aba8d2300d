"""The seccomp filter of every sandboxed compile and run: built with libseccomp by
seccomp/export_filter.c (which lists the system calls it refuses, and why), once per
content and machine, and cached; bubblewrap loads it (--seccomp FD) just before it
runs the program."""

from __future__ import annotations

import hashlib
import os
import platform
import shutil
import subprocess
import tempfile
from pathlib import Path

from .cache import default_cache_dir

SOURCE = Path(__file__).parent / "seccomp" / "export_filter.c"
CC = "gcc"


class SeccompUnavailable(RuntimeError):
    """The filter cannot be built here (no C compiler or no libseccomp)."""


def seccomp_filter(cache_dir: Path | None = None) -> Path:
    """The filter as bubblewrap reads it (a BPF program), built on the first call."""
    cache_dir = cache_dir or default_cache_dir()
    source = SOURCE.read_bytes()
    key = hashlib.sha256(source + platform.machine().encode()).hexdigest()[:20]
    final = cache_dir / f"seccomp-{key}" / "filter.bpf"
    if final.is_file():
        return final
    cache_dir.mkdir(mode=0o755, parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".seccomp-", dir=cache_dir))
    try:
        try:
            built = subprocess.run([CC, "-O2", "-o", str(tmp / "export_filter"), str(SOURCE), "-lseccomp"],
                                   capture_output=True, text=True, timeout=120)
        except OSError as e:
            raise SeccompUnavailable(f"no C compiler ({CC}) to build the seccomp filter") from e
        if built.returncode != 0:
            raise SeccompUnavailable("the seccomp filter does not build (is libseccomp-dev installed? "
                                     "ci/setup.sh installs it): " + built.stderr.strip()[-300:])
        exported = subprocess.run([str(tmp / "export_filter"), str(tmp / "filter.bpf")], capture_output=True,
                                  text=True, timeout=60)
        if exported.returncode != 0:
            raise SeccompUnavailable("the seccomp filter cannot be made: " + exported.stderr.strip()[-300:])
        (tmp / "export_filter").unlink()
        tmp.chmod(0o755)
        try:
            os.rename(tmp, final.parent)
        except OSError:
            if not final.is_file():
                raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return final
