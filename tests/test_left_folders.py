"""The folders of gradings killed before they could remove them (SIGKILL, the OOM killer, a
node's power) are swept when a server, a grading node or a batch starts, and nothing else is:
not a live grading's (another grading on the same machine), not a folder just made, not
another user's, not one of another name. Everything here as nobody, with real processes killed.
(Broken copies tried: LockedFolder without its flock: the live grading's folder is swept;
the lock inherited: a dead maker's child keeps it; WorkerPool.start or the batch without the
sweep: the killed server's folders stay; no rounds after the first: the later folder stays.)"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import PROJECT
from corpus_entries import CORPUS_DIR, CorpusEntry
from cpp_source import replace_functions
from grader.grading_folders import FILMS_PREFIX, GRADING_PREFIX, SETTLE_S
from own_processes import own_folder
from service_server import Server, submit, wait_done

NOBODY = 65534
PYTHON = str(PROJECT / ".venv" / "bin" / "python")

# A grading's folder as a grading makes it, with what a hostile program may leave in it:
# a file, and a folder it took every permission from. Its maker waits on stdin.
MAKER = """
import os, sys
from grader.grading_folders import GRADING_PREFIX, LockedFolder
folder = LockedFolder(GRADING_PREFIX, sys.argv[1])
os.mkdir(os.path.join(folder.name, "run"))
with open(os.path.join(folder.name, "run", "left.txt"), "wb") as f:
    f.write(b"x" * 1000)
os.chmod(os.path.join(folder.name, "run"), 0)
print(folder.name, flush=True)
sys.stdin.read()
folder.cleanup()
"""

SWEEP = """
import json, sys
from grader.grading_folders import sweep_left_folders
swept = sweep_left_folders((sys.argv[1],))
print(json.dumps({"folders": swept.folders, "bytes": swept.bytes}))
"""


def as_nobody(*argv: str) -> list[str]:
    return ["setpriv", f"--reuid={NOBODY}", f"--regid={NOBODY}", "--clear-groups",
            "env", "-i", "HOME=/nonexistent", f"PYTHONPATH={PROJECT}", *argv]


def start_maker(parent: Path, nobody: bool = True) -> tuple[subprocess.Popen, Path]:
    """A process that makes a grading's folder in ``parent`` (as nobody, else as this test's user)."""
    argv = [PYTHON, "-c", MAKER, str(parent)]
    maker = subprocess.Popen(as_nobody(*argv) if nobody else argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                             text=True, env=None if nobody else dict(os.environ, PYTHONPATH=str(PROJECT)))
    return maker, Path(maker.stdout.readline().strip())


def backdate(*folders: Path, by_s: float = 2 * SETTLE_S) -> None:
    old = time.time() - by_s
    for folder in folders:
        os.utime(folder, (old, old))


@pytest.fixture
def parent():
    """A temporary folder of this test's own, nobody's."""
    with own_folder("kfgrade-test-left-folders-") as folder:
        os.chown(folder, NOBODY, NOBODY)
        yield folder


def test_only_the_folders_of_killed_gradings_are_swept(parent):
    killed, killed_folder = start_maker(parent)
    killed.kill()
    killed.wait()
    live, live_folder = start_maker(parent)
    young, young_folder = start_maker(parent)  # killed too, but just made
    young.kill()
    young.wait()
    other_name = parent / "kfgrade-goldens-abc"
    other_name.mkdir()
    os.chown(other_name, NOBODY, NOBODY)
    others = parent / f"{GRADING_PREFIX}root"  # root's: not nobody's to sweep
    others.mkdir()
    backdate(killed_folder, live_folder, other_name, others)
    try:
        done = subprocess.run(as_nobody(PYTHON, "-c", SWEEP, str(parent)), capture_output=True, text=True,
                              timeout=60)
        assert done.returncode == 0, done.stderr
        assert json.loads(done.stdout) == {"folders": 1, "bytes": 1000}
        assert not killed_folder.exists()
        assert live_folder.is_dir() and young_folder.is_dir() and other_name.is_dir() and others.is_dir()
    finally:
        live.communicate("", timeout=30)
    assert live.returncode == 0 and not live_folder.exists(), "a live grading removes its own folder"


def test_a_folder_of_a_killed_process_holds_no_lock_its_children_keep(parent):
    """The lock is the maker's only: a program it started (close-on-exec) does not keep a dead
    maker's folder from being swept."""
    maker = subprocess.Popen(as_nobody(PYTHON, "-c", MAKER.replace("print(folder.name, flush=True)",
                             "import subprocess; child = subprocess.Popen(['sleep', '300'], close_fds=False); "
                             "print(folder.name, child.pid, flush=True)"), str(parent)),
                             stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    name, child = maker.stdout.readline().split()
    try:
        maker.kill()
        maker.wait()
        backdate(Path(name))
        done = subprocess.run(as_nobody(PYTHON, "-c", SWEEP, str(parent)), capture_output=True, text=True,
                              timeout=60)
        assert json.loads(done.stdout)["folders"] == 1 and not Path(name).exists()
    finally:
        os.kill(int(child), signal.SIGKILL)


def test_a_running_server_sweeps_again_now_and_then(parent):
    """What a grading process killed at its deadline leaves while its server runs on is swept
    at the next round (every SWEEP_EVERY_S; here every 0.2 s), and the rounds end with the server."""
    import threading

    from grader.grading_folders import sweep_now_and_every

    said, until = [], threading.Event()
    thread = sweep_now_and_every(0.2, said.append, until, parents=(str(parent),))
    try:
        killed, killed_folder = start_maker(parent, nobody=False)  # this process's user's, as a server's
        killed.kill()
        killed.wait()
        backdate(killed_folder)
        deadline = time.monotonic() + 30
        while killed_folder.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not killed_folder.exists() and [s.folders for s in said] == [1]
    finally:
        until.set()
    thread.join(5)
    assert not thread.is_alive()


def test_a_batch_sweeps_them_first_and_says_so(parent):
    """As nobody, the way an instructor's account runs it, in Japanese."""
    from moodle_class import make_class

    killed, killed_folder = start_maker(parent)
    killed.kill()
    killed.wait()
    backdate(killed_folder)
    make_class(parent / "download.zip", 2, awkward=False)
    os.chown(parent / "download.zip", NOBODY, NOBODY)
    done = subprocess.run(as_nobody("PATH=/usr/bin:/bin", f"TMPDIR={parent}", str(PROJECT / ".venv" / "bin" / "kfgrade"),
                                    "batch", str(parent / "download.zip"), "--out", str(parent / "out"), "--lang", "ja"),
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert f"途中で強制終了された採点が {parent}, /tmp に残したフォルダを" in done.stderr, done.stderr
    assert not killed_folder.exists()
    assert [p.name for p in parent.iterdir() if p.name.startswith(GRADING_PREFIX)] == []


def two_mistakes() -> bytes:
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8")
    patch = "\n".join((CORPUS_DIR / f"{name}.cpp").read_text(encoding="utf-8")
                      for name in ("slerp_long_path", "hermite_swapped_basis"))
    return replace_functions(reference, patch).encode("utf-8")


def left(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir() if p.name.startswith((GRADING_PREFIX, FILMS_PREFIX)))


@pytest.mark.slow
def test_a_killed_servers_folders_are_swept_when_it_starts_again(tmp_path):
    """A server killed mid-grading, holding a graded job's pictures: its grading's folder and its
    grading process's kept programs stay; started again, it removes them, says so in its log,
    and grades the job it was grading."""
    with own_folder("kfgrade-test-left-by-server-") as temp:
        server = Server(tmp_path / "data", ("--rate-per-minute", "0", "--jobs", "1", "--pictures-when-opened-only"),
                        tmpdir=temp)
        with server:
            held = submit(server.url, two_mistakes()).json()["id"]
            wait_done(server.url, held)
            graded = submit(server.url, CorpusEntry("slerp_long_path", CORPUS_DIR / "slerp_long_path.cpp")
                            .source().encode("utf-8")).json()["id"]
            deadline = time.monotonic() + 60
            while not any(p.name.startswith(GRADING_PREFIX) for p in temp.iterdir()):
                assert time.monotonic() < deadline, "no grading folder seen"
                time.sleep(0.005)
            server.kill()
            time.sleep(0.5)  # the sandboxes die with their parents
            killed = left(temp)
            assert {p.name.split("-")[1] for p in killed} == {"grading", "films"}, killed
            backdate(*killed)
            server.start()
            assert wait_done(server.url, graded)["result"]["status"]
            remain = left(temp)
        log = server.process.stdout.read().decode(errors="replace")
    swept = re.findall(r"event=swept_left_folders node=\S+ folders=(\d+) mib=[\d.]+ where=(\S+)", log)
    assert swept and int(swept[0][0]) >= 2 and str(temp) in swept[0][1].split(":"), log[-2000:]
    assert not set(killed) & set(remain), remain
    assert all(p.name.startswith(FILMS_PREFIX) for p in remain) and len(remain) <= 1, \
        "no grading's folder left; the new server's grading process keeps its own programs' folder"


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-v"]))
