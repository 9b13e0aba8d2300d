"""The compose file's scale-out topology with the real processes (there is no Docker here):
PostgreSQL, docker/nginx.conf's balancer (Debian's nginx, set up by ci/setup.sh) in front of
two front ends that grade nothing, and a grading node. A submission through the balancer is
graded and read back through it; with one front end stopped, the balancer sends everything
to the other; a front end starts with no bubblewrap at all; the node's alive file stays
fresh (its health check). test_docker.py checks the compose file itself.

Broken copy tried: the front end requiring the sandbox again (`serve --workers 0` with no
bwrap on PATH exits 1, and the topology does not come up)."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import httpx
import pytest

from conftest import PROJECT
from corpus_entries import REFERENCE
from grading_node import GradingNode
from service_server import Server, free_port, submit, wait_done
from throwaway_postgres import ThrowawayPostgres

pytestmark = pytest.mark.slow
NGINX = shutil.which("nginx") or "/usr/sbin/nginx"


def balancer_config(folder, port: int, front_ends: list[Server]) -> str:
    """docker/nginx.conf with this test's port, front ends, logs and temporary folders."""
    text = (PROJECT / "docker" / "nginx.conf").read_text(encoding="utf-8")
    marker = next(line for line in text.splitlines() if "KFGRADE-FRONT-ENDS" in line)
    servers = "\n".join(f"        server 127.0.0.1:{f.port} max_fails=1 fail_timeout=5s;" for f in front_ends)
    text = text.replace(marker, servers).replace("listen 8000;", f"listen 127.0.0.1:{port};")
    temp = "".join(f"    {kind}_temp_path {folder}/{kind};\n" for kind in ("client_body", "proxy", "fastcgi", "uwsgi",
                                                                            "scgi"))
    return text.replace("http {\n", f"http {{\n    access_log off;\n{temp}", 1)


def test_the_scale_out_topology_balances_and_survives_a_front_end(tmp_path):
    assert os.path.exists(NGINX), "nginx is missing: run ci/setup.sh"
    no_bwrap = {k: v for k, v in os.environ.items()}
    no_bwrap.update(PATH="/nonexistent", KFGRADE_INSTRUCTOR_TOKEN="t")
    with ThrowawayPostgres() as postgres:
        fronts = [Server(tmp_path / f"front-{i}", ("--queue", postgres.url, "--workers", "0", "--rate-per-minute",
                                                   "0", "--forwarded-allow-ips", "127.0.0.1"), env=no_bwrap).start()
                  for i in range(2)]
        alive = tmp_path / "node-alive"
        node = GradingNode(postgres.url, 1, None, extra=("--alive-file", str(alive)))
        port = free_port()
        # not under pytest's folder (private to root): nginx's workers write request bodies here
        folder = Path(tempfile.mkdtemp(prefix="kfgrade-test-nginx-", dir="/var/lib"))
        folder.chmod(0o755)
        (folder / "nginx.conf").write_text(balancer_config(folder, port, fronts))
        balancer = subprocess.Popen([NGINX, "-p", str(folder), "-c", str(folder / "nginx.conf"),
                                     "-g", f"daemon off; pid {folder}/nginx.pid; error_log {folder}/error.log;"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
        url = f"http://127.0.0.1:{port}"
        try:
            for _ in range(100):
                try:
                    if httpx.get(url + "/api/health", timeout=2).status_code == 200:
                        break
                except httpx.TransportError:
                    time.sleep(0.1)
            first = submit(url, REFERENCE.read_bytes())
            assert first.status_code == 202, first.text
            assert wait_done(url, first.json()["id"], 180)["result"]["score"] == 100
            fronts[0].stop()
            for _ in range(4):  # every request now goes to the front end that is left
                answer = submit(url, REFERENCE.read_bytes())
                assert answer.status_code == 202, answer.text
            assert wait_done(url, answer.json()["id"], 180)["result"]["score"] == 100
            assert time.time() - alive.stat().st_mtime < 15, "the node's health check would fail"
        finally:
            balancer.terminate()
            balancer.wait(10)
            shutil.rmtree(folder, ignore_errors=True)
            node.stop()
            for front in fronts:
                front.stop()
