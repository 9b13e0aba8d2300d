"""A throwaway PostgreSQL cluster for a test: initdb in a temporary folder, pg_ctl on a free
port (as the user `postgres` when the tests run as root, which PostgreSQL refuses to be),
stopped and removed after. Debian's postgresql package (ci/setup.sh) provides the tools."""

from __future__ import annotations

import os
import pwd
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

from service_server import free_port

BIN = Path("/usr/lib/postgresql/15/bin")


class ThrowawayPostgres:
    """One cluster: start(), url, restart(), stop()."""

    def __init__(self, folder: Path | None = None):
        assert (BIN / "initdb").exists(), "PostgreSQL is missing: run ci/setup.sh"
        # its own folder under /tmp: pytest's are private to root, and the cluster's user must reach it
        self.folder = folder or Path(tempfile.mkdtemp(prefix="kfgrade-postgres-"))
        self.data = self.folder / "data"
        self.socket_dir = self.folder / "socket"
        self.port = free_port()
        self.user = "postgres" if os.geteuid() == 0 else None

    @property
    def url(self) -> str:
        return f"postgresql://kfgrade@127.0.0.1:{self.port}/postgres"

    def _as_owner(self, argv: list[str]) -> subprocess.CompletedProcess:
        if self.user:
            entry = pwd.getpwnam(self.user)
            argv = ["setpriv", f"--reuid={entry.pw_uid}", f"--regid={entry.pw_gid}", "--clear-groups",
                    "env", f"HOME={self.folder}", *argv]
        return subprocess.run(argv, capture_output=True, text=True, timeout=120)

    def start(self) -> "ThrowawayPostgres":
        self.folder.mkdir(parents=True, exist_ok=True)
        self.socket_dir.mkdir(exist_ok=True)
        if self.user:
            entry = pwd.getpwnam(self.user)
            for path in (self.folder, self.socket_dir):
                os.chown(path, entry.pw_uid, entry.pw_gid)
        if not self.data.exists():
            done = self._as_owner([str(BIN / "initdb"), "-D", str(self.data), "-U", "kfgrade", "-A", "trust",
                                   "--no-sync", "-E", "UTF8"])
            assert done.returncode == 0, done.stderr
        self._pg_ctl("start")
        return self

    def _pg_ctl(self, action: str) -> None:
        options = (f"-p {self.port} -k {self.socket_dir} -c listen_addresses=127.0.0.1 -c fsync=off "
                   "-c max_connections=200")
        done = self._as_owner([str(BIN / "pg_ctl"), "-D", str(self.data), "-l", str(self.folder / "log"), "-w",
                               "-o", options, "-m", "fast", action])
        assert done.returncode == 0, done.stdout + done.stderr + self.log()

    def log(self) -> str:
        path = self.folder / "log"
        return path.read_text(errors="replace")[-3000:] if path.exists() else ""

    def restart(self) -> None:
        self._pg_ctl("restart")

    def stop(self) -> None:
        if self.data.exists():
            self._as_owner([str(BIN / "pg_ctl"), "-D", str(self.data), "-w", "-m", "immediate", "stop"])

    def remove(self) -> None:
        self.stop()
        shutil.rmtree(self.folder, ignore_errors=True)

    def __enter__(self) -> "ThrowawayPostgres":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.remove()


@pytest.fixture
def postgres():
    """A test's own cluster (import it into the test module)."""
    with ThrowawayPostgres() as cluster:
        yield cluster
