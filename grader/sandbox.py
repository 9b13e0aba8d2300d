"""Running a program under limits: rlimits set before exec, a wall-clock watchdog,
a process group of its own killed at the end, and output captured with caps."""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Limits:
    """What one process may use."""

    wall_s: float = 10.0
    cpu_s: int = 10
    memory_bytes: int = 1 << 30
    file_bytes: int = 64 << 20
    output_bytes: int = 64 << 10  # kept of stdout and of stderr each


@dataclass(frozen=True)
class RunOutcome:
    """How a process ended, and the start of what it printed."""

    returncode: int | None
    timed_out: bool
    stdout: bytes
    stderr: bytes
    wall_s: float

    @property
    def signal(self) -> int | None:
        """The signal that killed it, if one did."""
        return -self.returncode if self.returncode is not None and self.returncode < 0 else None

    @property
    def ok(self) -> bool:
        """Exited by itself with status 0."""
        return self.returncode == 0 and not self.timed_out


def _limit(limits: Limits):
    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_CPU, (limits.cpu_s, limits.cpu_s + 1))
        resource.setrlimit(resource.RLIMIT_AS, (limits.memory_bytes, limits.memory_bytes))
        resource.setrlimit(resource.RLIMIT_FSIZE, (limits.file_bytes, limits.file_bytes))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))

    return apply


def _kill_group(pgid: int) -> None:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def run_limited(argv: list[str], cwd: Path, limits: Limits, env: dict[str, str] | None = None) -> RunOutcome:
    """Run argv in cwd under limits; never raises for anything the program does."""
    start = time.monotonic()
    with tempfile.TemporaryFile(dir=cwd) as out, tempfile.TemporaryFile(dir=cwd) as err:
        proc = subprocess.Popen(argv, cwd=cwd, stdin=subprocess.DEVNULL, stdout=out, stderr=err, env=env,
                                start_new_session=True, preexec_fn=_limit(limits))
        timed_out = False
        try:
            proc.wait(timeout=limits.wall_s)
        except subprocess.TimeoutExpired:
            timed_out = True
        _kill_group(proc.pid)  # whatever it started goes too
        proc.wait()
        out.seek(0)
        err.seek(0)
        return RunOutcome(None if timed_out else proc.returncode, timed_out, out.read(limits.output_bytes),
                          err.read(limits.output_bytes), time.monotonic() - start)
