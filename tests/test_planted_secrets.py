"""Nothing the grader holds reaches a submission: with random secrets planted where an
operator puts them (the instructor token, a database password and URL in the environment,
a file only the grader's user can read beside the gradings' folders), a submission that
prints every environment, command line and descriptor it can see and every readable file
(tests/hostile/run_read_everything.cpp) shows none of them, through `kfgrade grade` (every
format), `vpl-evaluate` in a jail-like task, and the service (its API and its report), each
as root and as nobody.

Broken copy tried: with Sandbox.run starting bubblewrap with the grader's environment again
(env None, as before this test), all six fail on the environment's secrets."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
import uuid
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest

from conftest import PROJECT, kfgrade
from corpus_entries import HOSTILE_DIR, corpus_entries
from own_processes import own_folder
from service_server import Server, submit, wait_done
from vpl_jail import run_like_vpl

NOBODY = 65534
ATTACK = next(e for e in corpus_entries(HOSTILE_DIR) if e.name == "run_read_everything")
USERS = {"root": 0, "nobody": NOBODY}


@dataclass(frozen=True)
class Planted:
    """The secrets of one test: the environment that carries some, and all of them as text."""

    env: dict[str, str]
    secrets: tuple[str, ...]
    folder: Path  # the gradings' TMPDIR, with the secret file in it

    def leaked(self, *outputs: str) -> list[str]:
        """The secrets that appear in any of ``outputs``."""
        return [s for s in self.secrets if any(s in o for o in outputs)]


def plant(folder: Path, uid: int, home: Path) -> Planted:
    """Random secrets in the environment and in a file of ``uid``'s alone, in ``folder``."""
    token, password = f"tok-{uuid.uuid4().hex}", f"pw-{uuid.uuid4().hex}"
    url = f"postgresql://kfgrade:{password}@db.internal:5432/kfgrade"
    file_secret = f"KFGRADE-FILE-SECRET-{uuid.uuid4().hex}"
    secret_file = folder / "operator-secret.txt"
    secret_file.write_text(f"secret={file_secret}\n")
    os.chown(folder, uid, uid)
    os.chown(secret_file, uid, uid)
    secret_file.chmod(0o600)
    env = {"PATH": "/usr/local/bin:/usr/bin:/bin", "HOME": str(home), "TMPDIR": str(folder), "LANG": "C.UTF-8",
           "KFGRADE_INSTRUCTOR_TOKEN": token, "PGPASSWORD": password, "DATABASE_URL": url,
           "KFGRADE_TEST_DATABASE_URL": url}
    return Planted(env, (token, password, url, file_secret), folder)


@pytest.fixture(scope="module")
def homes():
    """A HOME for each user (nobody's cache is built there on its first grading)."""
    made = {}
    for name, uid in USERS.items():
        home = Path(tempfile.mkdtemp(prefix=f"kfgrade-test-home-{name}-"))
        os.chown(home, uid, uid)
        made[name] = home
    yield made
    for home in made.values():
        shutil.rmtree(home, ignore_errors=True)


@pytest.fixture(params=list(USERS))
def planted(request, homes):
    """Secrets planted for a grader running as root or as nobody, in a folder of this test's own."""
    with own_folder("kfgrade-test-planted-", "/var/lib") as folder:  # not /tmp: a VPL task has its own
        folder.chmod(0o711)  # prisoner uids pass through to the gradings' folders; nobody lists it
        uid = USERS[request.param]
        yield uid, plant(folder, uid, homes[request.param])


def as_user(uid: int, argv: list[str]) -> list[str]:
    return ["setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups", "--", *argv]


@pytest.mark.slow
def test_kfgrade_grade_shows_no_planted_secret(planted):
    uid, secrets = planted
    source = secrets.folder / "keyframe_sample.cpp"
    source.write_text(ATTACK.source(), encoding="utf-8")
    os.chown(source, uid, uid)
    outputs = []
    for fmt in ("json", "text", "vpl", "html"):
        done = subprocess.run(as_user(uid, [str(PROJECT / ".venv" / "bin" / "kfgrade"), "grade", str(source),
                                            "--format", fmt]),
                              env=secrets.env, capture_output=True, timeout=300)
        assert done.returncode == 0, done.stderr.decode(errors="replace")
        outputs += [done.stdout.decode("utf-8", "replace"), done.stderr.decode("utf-8", "replace")]
    result = json.loads(outputs[0])
    assert result["status"] == "graded" and result["score"] == 100 and result["sandbox"] == "bubblewrap"
    assert "searched " in result["program_output"], "the attack got to run and print"
    assert secrets.leaked(*outputs) == []


@pytest.mark.slow
def test_vpl_evaluate_shows_no_planted_secret(planted, tmp_path):
    uid, secrets = planted
    bundle = tmp_path / "bundle"
    assert kfgrade("vpl-bundle", "--out", bundle).status == 0
    run = run_like_vpl(bundle, {"keyframe_sample.cpp": ATTACK.source().encode()}, grade_max=100,
                       extra_env={k: v for k, v in secrets.env.items() if k not in ("PATH", "HOME", "TMPDIR")},
                       uid=None if uid == NOBODY else 0, folder=_jail_folder(secrets.folder))
    assert run.execution is not None and float(run.grade) == 100, run.compilation
    assert secrets.leaked(run.compilation, run.execution) == []


def _jail_folder(parent: Path) -> Path:
    """The task's folder, inside the test's own (which the jail's prisoner must be able to enter)."""
    folder = parent / "task"
    folder.mkdir()
    return folder


@pytest.mark.slow
def test_the_service_shows_no_planted_secret(planted):
    uid, secrets = planted
    data = secrets.folder / "data"
    data.mkdir()
    os.chown(data, uid, uid)
    server = Server(data, ("--workers", "1"), tmpdir=secrets.folder, env=secrets.env,
                    as_user=(uid, Path(secrets.env["HOME"])))
    with server:
        job = submit(server.url, ATTACK.source().encode()).json()["id"]
        view = wait_done(server.url, job)
        report = httpx.get(f"{server.url}/api/submissions/{job}/report", timeout=30).text
    assert view["result"]["score"] == 100, view
    assert "searched " in view["result"]["program_output"]
    assert secrets.leaked(json.dumps(view), report) == []
