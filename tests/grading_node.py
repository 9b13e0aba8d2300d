"""A `kfgrade worker` process on a shared queue, for the shared queue's tests and the load
script: started, ready once it has said so, stopped (or killed) with its grading processes."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
SHORT_LEASE_S = "4"  # the fault tests' lease (KFGRADE_LEASE_S): a lapsed lease is seconds away, not 30


class GradingNode:
    """One grading node, in a process group of its own; ``lease_s`` its $KFGRADE_LEASE_S (None:
    the program's own)."""

    def __init__(self, url: str, jobs: int = 1, lease_s: str | None = None, extra: tuple[str, ...] = ()):
        env = dict(os.environ, **({"KFGRADE_LEASE_S": lease_s} if lease_s else {}))
        self.process = subprocess.Popen([sys.executable, "-m", "grader", "worker", "--queue", url, "--jobs", str(jobs),
                                         *extra],
                                        cwd=PROJECT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                        start_new_session=True)
        line = self.process.stderr.readline().decode(errors="replace")
        if "from the shared queue" not in line:  # (stopped first: reading to its end would wait for ever)
            self.kill()
            raise AssertionError(line + self.process.stderr.read().decode(errors="replace"))
        self.node = line.rsplit("node ", 1)[-1].strip()
        self.lines: list[str] = [line]  # what it logged (its events: grader/service/events.py)
        threading.Thread(target=self._read, daemon=True).start()  # never let its pipe fill

    def _read(self) -> None:
        for raw in self.process.stderr:
            self.lines.append(raw.decode(errors="replace"))

    def events(self, name: str) -> list[str]:
        """Its logged lines of one event."""
        return [line for line in self.lines if f" event={name} " in line or line.rstrip().endswith(f"event={name}")]

    def kill(self) -> None:
        os.killpg(self.process.pid, signal.SIGKILL)
        self.process.wait()

    def stop(self) -> None:
        if self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGTERM)
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.kill()
