"""A real `kfgrade serve` on 127.0.0.1, in a process of its own, for the service's tests,
the browser test and the load script."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import httpx

PROJECT = Path(__file__).resolve().parent.parent
TOKEN = "test-instructor-token"


def free_port() -> int:
    """A port nobody listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass
class Server:
    """One server process over a data folder that outlives it (so it can be restarted)."""

    data: Path
    options: tuple[str, ...] = ()
    port: int = field(default_factory=free_port)
    tmpdir: Path | None = None  # where its gradings make their folders (a test's own, to find its processes)
    process: subprocess.Popen | None = None
    env: dict[str, str] | None = None  # its whole environment (default: the test's, with the token)
    as_user: tuple[int, Path] | None = None  # (uid, HOME): run as that user instead of the test's
    wrapper: tuple[str, ...] = ()  # a command that runs it (e.g. prlimit with its limits)

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def start(self, timeout_s: float = 120.0) -> "Server":
        """Start and wait until it answers /api/health."""
        env = dict(os.environ, KFGRADE_INSTRUCTOR_TOKEN=TOKEN) if self.env is None else dict(self.env)
        if self.tmpdir is not None:
            env["TMPDIR"] = str(self.tmpdir)
        argv = [sys.executable, "-m", "grader", "serve", "--port", str(self.port), "--data", str(self.data),
                *self.options]
        if self.as_user is not None:
            uid, home = self.as_user
            env["HOME"] = str(home)
            argv = ["setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups", "--", *argv]
        self.process = subprocess.Popen([*self.wrapper, *argv], cwd=PROJECT, env=env, stdout=subprocess.PIPE,
                                        stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"kfgrade serve exited {self.process.returncode}: "
                                   f"{self.process.stdout.read().decode(errors='replace')}")
            try:
                if httpx.get(self.url + "/api/health", timeout=2).status_code == 200:
                    return self
            except httpx.TransportError:
                pass
            time.sleep(0.2)
        self.stop()
        raise RuntimeError("kfgrade serve did not answer in time")

    def kill(self) -> None:
        """SIGKILL the server and everything it started: a crash, not a shutdown."""
        os.killpg(self.process.pid, signal.SIGKILL)
        self.process.wait()

    def stop(self) -> None:
        """SIGTERM (a clean shutdown), then SIGKILL if it lingers."""
        if self.process is None or self.process.poll() is not None:
            return
        os.killpg(self.process.pid, signal.SIGTERM)
        try:
            self.process.wait(timeout=40)
        except subprocess.TimeoutExpired:
            self.kill()

    def __enter__(self) -> "Server":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


def submit(url: str, source: bytes, file_name: str = "keyframe_sample.cpp", client: httpx.Client | None = None,
           **fields) -> httpx.Response:
    """POST a file as the page does (on ``client``'s connections, else a new one)."""
    return (client or httpx).post(url + "/api/submissions", files={"file": (file_name, source, "text/x-c++src")},
                      data=fields, timeout=30)


def wait_done(url: str, job_id: str, timeout_s: float = 300.0, every_s: float = 0.2,
              client: httpx.Client | None = None) -> dict:
    """Poll (every every_s) until the job is done; its API view. With ``client``, on its kept-alive
    connection, as a browser polls (a new client a poll costs the poller milliseconds of CPU)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        view = (client or httpx).get(f"{url}/api/submissions/{job_id}", timeout=10).json()
        if view["state"] == "done":
            return view
        time.sleep(every_s)
    raise TimeoutError(f"job {job_id} not done in {timeout_s} s")


def report_page(url: str, job_id: str, embedded: bool = True) -> str:
    """The job's report page as a browser gets it (``embedded``: as the student page frames it)."""
    answer = httpx.get(f"{url}/api/submissions/{job_id}/report" + ("?embedded=true" if embedded else ""),
                       timeout=30)
    assert answer.status_code == 200, answer.status_code
    return answer.text


def is_whole(page: str) -> bool:
    """True once a report page has its pictures (or had none to draw): it no longer reloads itself."""
    return 'http-equiv="refresh"' not in page and "pictures-later" not in page


def wait_whole_report(url: str, job_id: str, timeout_s: float = 60.0, embedded: bool = True) -> str:
    """Open the report (which asks for its pictures) until it is whole, as the page's reloading does."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        page = report_page(url, job_id, embedded)
        if is_whole(page):
            return page
        time.sleep(0.3)
    raise TimeoutError(f"the report of {job_id} still without its pictures after {timeout_s} s")
