"""The real vpl-jail-system (jcrodriguez-dis/vpl-jail-system at 1731d967, from
../shared/vendor/), built, installed and started on 127.0.0.1 with its shipped
configuration (only the port, the address and no HTTPS changed), and driven the way
mod_vpl (da0f80a2) drives it: jail/jailserver_manager.class.php's JSON-RPC
(`available`, `request`, `getresult`), vpl_submission_CE.class.php's request fields,
and the monitor's WebSocket, which must be opened or the task is killed.

Building and starting it needs root (it overlays / on /jail and mounts /proc, /dev
there) and autoconf, automake and libssl-dev.

Not run by the suite yet (issue 13): on the Firecracker VMs this project runs on, every
task of the shipped configuration dies when the jail's pivot_root cannot unmount its old
root (EBUSY, reproduced with unshare and pivot_root alone), and with USE_NAMESPACE=false
the jail chroots, where the kernel refuses the user namespaces bubblewrap needs. Tried
by hand there, it drives the jail as far as that: tasks run, as a prisoner with the
jail's limits, and kfgrade says it cannot confine the submission.
"""

from __future__ import annotations

import asyncio
import json
import os
import shlex
import shutil
import signal
import socket
import subprocess
import tarfile
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

import httpx
import websockets

from service_server import free_port
from vpl_jail import SET_LANG

VENDOR = Path(__file__).resolve().parent.parent.parent / "shared" / "vendor" / "vpl-jail-system-1731d967.tar.gz"
PROGRAMS = Path("/usr/sbin/vpl")
CONFIG = Path("/etc/vpl/vpl-jail-system.conf")


def vendor_source() -> Path:
    """The jail's source, as shipped beside the project (a test that cannot find it fails)."""
    if not VENDOR.is_file():
        raise FileNotFoundError(f"the real jail's source is not at {VENDOR}")
    return VENDOR


def build_and_install(work: Path) -> None:
    """autotools, as the project's NOTES.txt says; then the files install-vpl-sh copies."""
    with tarfile.open(vendor_source()) as tar:
        tar.extractall(work, filter="data")
    src = work / "vpl-jail-system"
    for step in (["autoreconf", "-i"], ["./configure"], ["make", "-j2"]):
        done = subprocess.run(step, cwd=src, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(step)} failed: {done.stdout[-2000:]}{done.stderr[-2000:]}")
    PROGRAMS.mkdir(parents=True, exist_ok=True)
    shutil.copy(src / "src" / "vpl-jail-server", PROGRAMS / "vpl-jail-server")
    for launcher in (src / "launchers").glob("*.sh"):
        shutil.copy(launcher, PROGRAMS / launcher.name)
        (PROGRAMS / launcher.name).chmod(0o755)
    shutil.copy(src / "vpl-jail-system.initd", PROGRAMS / "vpl-jail-system")
    (PROGRAMS / "vpl-jail-system").chmod(0o755)
    CONFIG.parent.mkdir(parents=True, exist_ok=True)


@dataclass
class JailServer:
    """The jail server process, started in the foreground by its own init script."""

    port: int = field(default_factory=free_port)
    process: subprocess.Popen | None = None

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}/"

    def start(self, shipped_config: Path, timeout_s: float = 120) -> "JailServer":
        config = shipped_config.read_text() + f"\nPORT={self.port}\nSECURE_PORT=0\nINTERFACE=127.0.0.1\n"
        CONFIG.write_text(config)
        CONFIG.chmod(0o600)
        self.process = subprocess.Popen([str(PROGRAMS / "vpl-jail-system"), "start_foreground"],
                                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            try:
                with socket.create_connection(("127.0.0.1", self.port), timeout=1):
                    return self
            except OSError:
                if self.process.poll() is not None:
                    raise RuntimeError("the jail server ended: " + self.process.stdout.read().decode()[-3000:])
                time.sleep(0.5)
        raise RuntimeError("the jail server did not listen in time")

    def stop(self) -> None:
        if self.process and self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGTERM)
            try:
                self.process.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait()
        subprocess.run([str(PROGRAMS / "vpl-jail-system"), "stop"], capture_output=True)

    def call(self, method: str, params: dict) -> dict:
        """One JSON-RPC call, as jailserver_manager::jsonrpc_encode and get_response make it."""
        request_id = f"2-{uuid.uuid4().hex}"
        body = json.dumps({"method": method, "params": params, "id": request_id}, ensure_ascii=False)
        answer = httpx.post(self.url, content=body.encode(), timeout=60,
                            headers={"Content-type": "application/json;charset=UTF-8"})
        answer.raise_for_status()
        response = answer.json()
        assert response["id"] == request_id, "JSONRPC response mismatch ID"
        return response["result"]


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
