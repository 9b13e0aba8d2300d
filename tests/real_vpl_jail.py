"""The real vpl-jail-system (jcrodriguez-dis/vpl-jail-system at 1731d967, ci/vendor/, a copy of
../shared/vendor/), as ci/build-vpl-jail.sh builds and installs it, started from / on
127.0.0.1 with its shipped configuration (only the port, the address and no HTTPS changed,
and USE_NAMESPACE when a test asks for chroot mode), and driven the way mod_vpl (da0f80a2)
drives it: jail/jailserver_manager.class.php's JSON-RPC (`available`, `request`,
`getresult`), vpl_submission_CE.class.php's request fields, and the monitor's WebSocket,
which must be opened or the task is killed.

Starting it needs root (it overlays / on /jail and mounts /proc, /dev there); one jail
runs on a machine at a time (a lock file), and its working directory must be /: the
daemon never changes it, and a waiting parent anywhere else pins the old root its tasks
unmount after pivot_root (FORMATS.md, "Start the daemon from /").

Its syslog (the SECURITY lines that say why a task died) goes nowhere on a machine with
no /dev/log: while it runs, a socket there collects them for the failure messages.
"""

from __future__ import annotations

import asyncio
import contextlib
import fcntl
import json
import os
import shlex
import signal
import socket
import stat
import subprocess
import threading
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

import httpx
import websockets

from service_server import free_port
from vpl_jail import SET_LANG, kfgrade_installed_for_the_jail

PROGRAMS = Path("/usr/sbin/vpl")
SHIPPED_CONFIG = PROGRAMS / "vpl-jail-system.conf.shipped"
CONFIG = Path("/etc/vpl/vpl-jail-system.conf")
LOCK = Path("/run/lock/kfgrade-real-vpl-jail.lock")
START_TIMEOUT_S = 150  # measured here: 26-60 s before `available` answers (it scans the disk)
# The daemon's PATH, as a service manager gives it; the task's PATH is the daemon's.
SYSTEM_PATH = "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"


def installed() -> None:
    """The jail as the project's set-up installs it (a test that cannot find it fails)."""
    if not (PROGRAMS / "vpl-jail-server").is_file() or not SHIPPED_CONFIG.is_file():
        raise FileNotFoundError(f"the real VPL jail is not installed in {PROGRAMS}: run ci/setup.sh as root")


class SyslogCatcher:
    """A datagram socket at /dev/log, where the jail's syslog(3) lines land, if none listens
    there (a socket left by a run that was killed is taken over)."""

    def __init__(self):
        self.lines: list[str] = []
        self._socket: socket.socket | None = None
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    @staticmethod
    def _someone_listens() -> bool:
        if not os.path.exists("/dev/log"):
            return False
        probe = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        try:
            probe.connect("/dev/log")
            return True
        except OSError:  # ECONNREFUSED: nobody reads it (or not a socket)
            return False
        finally:
            probe.close()

    def __enter__(self) -> "SyslogCatcher":
        if not self._someone_listens():
            if os.path.lexists("/dev/log") and stat.S_ISSOCK(os.lstat("/dev/log").st_mode):
                os.unlink("/dev/log")
            if not os.path.lexists("/dev/log"):
                self._socket = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
                self._socket.bind("/dev/log")
                self._socket.settimeout(0.5)
                os.chmod("/dev/log", 0o666)
                self._thread = threading.Thread(target=self._catch, daemon=True)
                self._thread.start()
        return self

    def _catch(self) -> None:
        while not self._stop.is_set():
            try:
                self.lines.append(self._socket.recv(65536).decode(errors="replace"))
            except TimeoutError:
                continue
            except OSError:
                return

    def __exit__(self, *exc) -> None:
        if self._socket is not None:
            self._stop.set()
            self._thread.join()
            os.unlink("/dev/log")
            self._socket.close()


def running_jail_servers() -> list[int]:
    """The pids of every vpl-jail-server running on this machine."""
    found = []
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            try:
                if os.readlink(f"/proc/{entry.name}/exe") == str(PROGRAMS / "vpl-jail-server"):
                    found.append(int(entry.name))
            except OSError:
                pass
    return found


def take_the_machines_jail(timeout_s: float = 900) -> int:
    """The lock that makes this the one test jail of the machine, waited for at most timeout_s."""
    fd = os.open(LOCK, os.O_RDWR | os.O_CREAT, 0o600)
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return fd
        except BlockingIOError:
            if time.monotonic() > deadline:
                os.close(fd)
                raise RuntimeError(f"another test's jail held {LOCK} for {timeout_s:.0f} s")
            time.sleep(1)


@dataclass
class JailServer:
    """The jail server process, started from / in the foreground by its own init script."""

    kfgrade_dir: Path  # a folder with only `kfgrade` in it (kfgrade_installed_for_the_jail): last on the PATH
    environment: dict[str, str] = field(default_factory=dict)  # more of the daemon's environment
    use_namespace: bool = True
    port: int = field(default_factory=free_port)
    process: subprocess.Popen | None = None
    log: Path | None = None
    _lock: int | None = None
    _syslog: SyslogCatcher | None = None
    _config_before: str | None = None  # the machine's configuration, put back at the stop
    _owns_the_jail: bool = False  # past the checks: the stop undoes what the start did

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}/"

    def start(self, log: Path) -> "JailServer":
        installed()
        self._lock = take_the_machines_jail()
        if others := running_jail_servers():
            os.close(self._lock)
            self._lock = None
            raise RuntimeError(f"a vpl-jail-server not started by this test runs on this machine (pids {others}): "
                               "its init script would stop it; stop it first")
        self._config_before = CONFIG.read_text() if CONFIG.exists() else None
        self._owns_the_jail = True
        shipped = SHIPPED_CONFIG.read_text()
        extra = f"\nPORT={self.port}\nSECURE_PORT=0\nINTERFACE=127.0.0.1\n"
        if not self.use_namespace:
            extra += "USE_NAMESPACE=false\n"
        CONFIG.parent.mkdir(parents=True, exist_ok=True)
        CONFIG.write_text(shipped + extra)
        CONFIG.chmod(0o600)
        self._syslog = SyslogCatcher().__enter__()
        self.log = log
        env = {"PATH": f"{SYSTEM_PATH}:{self.kfgrade_dir}", "LANG": "C.UTF-8", **self.environment}
        with open(log, "wb") as out:
            self.process = subprocess.Popen([str(PROGRAMS / "vpl-jail-system"), "start_foreground"], cwd="/", env=env,
                                            stdin=subprocess.DEVNULL, stdout=out, stderr=subprocess.STDOUT,
                                            start_new_session=True)
        deadline = time.monotonic() + START_TIMEOUT_S
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"the jail server ended ({self.process.returncode}):\n{self.said()}")
            try:
                if self.call("available", {"maxmemory": 2 << 30}, timeout_s=5).get("status") == "ready":
                    return self
            except (httpx.HTTPError, ValueError):
                pass
            time.sleep(1)
        raise RuntimeError(f"the jail server did not answer `available` in {START_TIMEOUT_S} s:\n{self.said()}")

    def said(self, lines: int = 40) -> str:
        """The end of its log and of its syslog, for a failure message."""
        text = self.log.read_text(errors="replace") if self.log and self.log.exists() else ""
        logged = [line for line in text.splitlines() if "to find writable dirs" not in line]
        syslog = self._syslog.lines if self._syslog else []
        return "\n".join(logged[-lines:] + ["--- syslog:"] + syslog[-lines:])

    def stop(self) -> None:
        if not self._owns_the_jail:
            return
        self._owns_the_jail = False
        try:
            if self.process and self.process.poll() is None:
                os.killpg(self.process.pid, signal.SIGTERM)
                try:
                    self.process.wait(30)
                except subprocess.TimeoutExpired:
                    os.killpg(self.process.pid, signal.SIGKILL)
                    self.process.wait()
            subprocess.run([str(PROGRAMS / "vpl-jail-system"), "stop"], cwd="/", capture_output=True, timeout=120)
        finally:
            if self._config_before is None:
                CONFIG.unlink(missing_ok=True)
            else:
                CONFIG.write_text(self._config_before)
            if self._syslog:
                self._syslog.__exit__(None, None, None)
            if self._lock is not None:
                os.close(self._lock)

    def call(self, method: str, params: dict, timeout_s: float = 60) -> dict:
        """One JSON-RPC call, as jailserver_manager::jsonrpc_encode and get_response make it."""
        request_id = f"2-{uuid.uuid4().hex}"
        body = json.dumps({"method": method, "params": params, "id": request_id}, ensure_ascii=False)
        answer = httpx.post(self.url, content=body.encode(), timeout=timeout_s,
                            headers={"Content-type": "application/json;charset=UTF-8"})
        answer.raise_for_status()
        response = answer.json()
        assert response["id"] == request_id, "JSONRPC response mismatch ID"
        return response["result"]


@contextlib.contextmanager
def running_jail(log: Path, **options):
    """A JailServer started (kfgrade installed for it first, ``options`` as JailServer's), stopped after."""
    server = JailServer(kfgrade_dir=kfgrade_installed_for_the_jail(), **options)
    try:
        server.start(log)
        yield server
    finally:
        server.stop()


def environment_script(env: dict[str, object]) -> str:
    """vpl_environment.sh as vpl_submission_CE builds it: vpl_bash_export lines, then the locale loop."""
    return "".join(f"export {k}={v}\n" if isinstance(v, int) else f"export {k}={shlex.quote(str(v))}\n"
                   for k, v in env.items()) + SET_LANG


@dataclass(frozen=True)
class JailResult:
    """What getresult gives, and what the monitor said."""

    compilation: str
    execution: str
    executed: int
    monitor: list[str]


def evaluate(server: JailServer, bundle: Path, submitted: dict[str, bytes], *, max_time: int = 60,
             lang: str = "en_US.UTF-8", grade_max: float = 100) -> JailResult:
    """One evaluation (type 2), as Moodle sends it: the bundle's execution files deleted after the
    evaluate script (none kept), the submitted files, and vpl_environment.sh."""
    execution_files = {p.name: p.read_text(encoding="utf-8") for p in bundle.iterdir()
                       if p.is_file() and p.name not in ("GUIDE.md", "GUIDE.ja.md", "check_evaluation.sh")}
    names = list(submitted)
    env: dict[str, object] = {"VPL_LANG": lang, "MOODLE_USER_ID": 2, "MOODLE_USER_NAME": "Student",
                              "VPL_MAXTIME": max_time, "VPL_MAXMEMORY": 2 << 30, "VPL_MAXFILESIZE": 64 << 20,
                              "VPL_MAXPROCESSES": 200, "VPL_GRADEMIN": "0.00000", "VPL_GRADEMAX": f"{grade_max:.5f}",
                              "VPL_COMPILATIONFAILED": "The compilation or preparation of execution has failed",
                              "VPL_SUBFILES": "\n".join(names), "VPL_EVALUATION_COUNT": 1}
    for i, name in enumerate(names):
        env[f"VPL_SUBFILE{i}"] = name
    files = {**execution_files, **{n: d.decode("utf-8") for n, d in submitted.items()},
             "vpl_environment.sh": environment_script(env)}
    params = {"files": files, "fileencoding": {n: 0 for n in files},
              "filestodelete": {n: 1 for n in execution_files}, "maxtime": max_time, "maxfilesize": 64 << 20,
              "maxmemory": 2 << 30, "maxprocesses": 200, "execute": "vpl_evaluate.sh", "interactive": 0,
              "lang": lang, "runscript": "", "debugscript": "", "evaluator": "", "run_mode": 1,
              "evaluation_mode": 0, "activityid": 1, "type": 2, "pln": "", "userid": 2,
              "submittedlist": names, "pluginversion": 2024093000}
    assert server.call("available", {"maxmemory": 2 << 30})["status"] == "ready"
    tickets = server.call("request", params)
    monitor = asyncio.run(_watch(f"ws://127.0.0.1:{server.port}/{tickets['monitorticket']}/monitor", max_time + 30))
    result = server.call("getresult", {"adminticket": tickets["adminticket"]})
    return JailResult(result.get("compilation", ""), result.get("execution", ""), int(result.get("executed", 0)),
                      monitor)


async def _watch(url: str, timeout_s: float) -> list[str]:
    """The monitor's messages until it closes (compilation:, retrieve:, close:, message:...)."""
    said = []
    async with websockets.connect(url, open_timeout=10, max_size=None) as ws:
        try:
            async with asyncio.timeout(timeout_s):
                async for message in ws:
                    said.append(message if isinstance(message, str) else message.decode(errors="replace"))
                    if said[-1].startswith(("close:", "retrieve:")):
                        break
        except (TimeoutError, websockets.ConnectionClosed):
            pass
    return said
