"""The folders of gradings killed before they could remove them (SIGKILL, the OOM killer, a
node's power, a grading process stopped at its deadline) are swept when a server, a grading
node or a batch starts, when a grading process dies, and every few minutes; nothing else is:
not a live grading's (another grading on the same machine), not another user's, not a link,
not a folder of another name (an earlier kfgrade's, unlocked), not what a program of the
prisoner's uid still running swaps in for a folder. Real processes killed, as nobody where
an instructor's or a jail's account would run it.
(Broken copies tried: LockedFolder without its flock: the live grading's folder is swept;
the lock inherited: a dead maker's child keeps it; the removal by path (shutil.rmtree
through chmod and paths, as first written): root's folder emptied through a swapped link,
and a tree deeper than a path can name left; no sweep in WorkerPool.start, after a grading
process died, or in the batch: the folders stay; the folder named before it is locked, with
a minute's grace instead: a server restarted at once sweeps nothing; a folder without write
permission moved up before its permissions are given back: kept for ever, as nobody; the top
folder without permissions not opened back: never swept nor said; the log line outside the
round's guard: the rounds end at its first failure; no /var/tmp: the fallback's folder stays.)"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from conftest import PROJECT
from corpus_entries import CORPUS_DIR, CorpusEntry
from cpp_source import replace_functions
from grader.grading_folders import FILMS_PREFIX, GRADING_PREFIX, MAKING_PREFIX, SETTLE_S, FolderSweeper
from own_processes import grading_processes, own_folder
from service_server import Server, submit, wait_done

NOBODY = 65534
PRISONER = 62517  # a uid of nobody's on this machine, as the sandbox's prisoners are
PYTHON = str(PROJECT / ".venv" / "bin" / "python")

# A grading's folder as a grading makes it, with what a hostile program may leave in it:
# a file, and a folder it took every permission from. Its maker waits on stdin.
MAKER = """
import os, sys
from grader.grading_folders import GRADING_PREFIX, LockedFolder
folder = LockedFolder(GRADING_PREFIX, sys.argv[1])
os.mkdir(os.path.join(folder.name, "run"))
with open(os.path.join(folder.name, "run", "left.txt"), "wb") as f:
    f.write(os.urandom(1 << 20))
os.chmod(os.path.join(folder.name, "run"), 0)
print(folder.name, flush=True)
sys.stdin.read()
folder.cleanup()
"""

SWEEP = """
import json, sys
from grader.grading_folders import sweep_left_folders
swept = sweep_left_folders((sys.argv[1],))
print(json.dumps({"folders": swept.folders, "bytes": swept.bytes, "kept": swept.kept}))
"""


def as_nobody(*argv: str) -> list[str]:
    return ["setpriv", f"--reuid={NOBODY}", f"--regid={NOBODY}", "--clear-groups",
            "env", "-i", "HOME=/nonexistent", f"PYTHONPATH={PROJECT}", *argv]


def start_maker(parent: Path, nobody: bool = True, code: str = MAKER) -> tuple[subprocess.Popen, Path]:
    """A process that makes a grading's folder in ``parent`` (as nobody, else as this test's user)."""
    argv = [PYTHON, "-c", code, str(parent)]
    maker = subprocess.Popen(as_nobody(*argv) if nobody else argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                             text=True, env=None if nobody else dict(os.environ, PYTHONPATH=str(PROJECT)))
    return maker, Path(maker.stdout.readline().split()[0])


def killed_maker(parent: Path, nobody: bool = True) -> Path:
    maker, folder = start_maker(parent, nobody)
    maker.kill()
    maker.wait()
    return folder


def sweep_as_nobody(parent: Path) -> dict:
    done = subprocess.run(as_nobody(PYTHON, "-c", SWEEP, str(parent)), capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    swept = json.loads(done.stdout)
    swept["mib"] = round(swept.pop("bytes") / 2**20, 1)  # the disk freed: the maker's file, blocks and all
    return swept


def backdate(*folders: Path, by_s: float = 2 * SETTLE_S) -> None:
    old = time.time() - by_s
    for folder in folders:
        os.utime(folder, (old, old), follow_symlinks=False)


@pytest.fixture
def parent():
    """A temporary folder of this test's own, nobody's."""
    with own_folder("kfgrade-test-left-folders-") as folder:
        os.chown(folder, NOBODY, NOBODY)
        yield folder


def test_only_the_folders_of_dead_makers_are_swept_however_young(parent):
    killed = killed_maker(parent)  # just now: no grace needed, its lock was taken before its name
    live, live_folder = start_maker(parent)
    making_now = parent / f"{MAKING_PREFIX}now"  # a folder being made this very moment, not locked yet
    making_left = parent / f"{MAKING_PREFIX}left"  # one whose maker died before locking it
    earlier = parent / "kfgrade-films-abc"  # an earlier kfgrade's, unlocked, perhaps in use
    other_name = parent / "kfgrade-goldens-abc"
    others = parent / f"{GRADING_PREFIX}root"  # root's: not nobody's to sweep
    outside = parent / "outside"
    for folder in (making_now, making_left, earlier, other_name, others, outside):
        folder.mkdir()
        if folder is not making_left:
            (folder / "kept.txt").write_text("kept")
        if folder is not others:
            os.chown(folder, NOBODY, NOBODY)
    link = parent / f"{GRADING_PREFIX}link"  # a link of the name: not followed, not removed
    link.symlink_to(outside)
    os.lchown(link, NOBODY, NOBODY)
    backdate(making_left)
    try:
        assert sweep_as_nobody(parent) == {"folders": 2, "mib": 1.0, "kept": 0}
        assert not killed.exists() and not making_left.exists()
        assert live_folder.is_dir() and (live_folder / "run").exists()
        for folder in (making_now, earlier, other_name, others, outside):
            assert (folder / "kept.txt").read_text() == "kept", folder
        assert link.is_symlink()
    finally:
        live.communicate("", timeout=30)
    assert live.returncode == 0 and not live_folder.exists(), "a live grading removes its own folder"


def test_a_grading_folder_its_program_took_every_permission_from_is_swept(parent):
    """(A program of the grading's own uid, as without a prisoner uid, can chmod it to 0.)"""
    maker, folder = start_maker(parent, code=MAKER.replace("print(folder.name, flush=True)",
                                                          "print(folder.name, flush=True); os.chmod(folder.name, 0)"))
    deadline = time.monotonic() + 30
    while folder.stat().st_mode & 0o777 and time.monotonic() < deadline:
        time.sleep(0.01)
    maker.kill()
    maker.wait()
    assert sweep_as_nobody(parent) == {"folders": 1, "mib": 1.0, "kept": 0}
    assert not folder.exists()


def test_a_program_a_dead_maker_started_keeps_no_lock(parent):
    """The lock is close-on-exec: a program the maker started lives on without it."""
    code = MAKER.replace("print(folder.name, flush=True)",
                         "import subprocess; child = subprocess.Popen(['sleep', '300'], close_fds=False); "
                         "print(folder.name, child.pid, flush=True)")
    maker = subprocess.Popen(as_nobody(PYTHON, "-c", code, str(parent)), stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, text=True)
    name, child = maker.stdout.readline().split()
    try:
        maker.kill()
        maker.wait()
        assert sweep_as_nobody(parent)["folders"] == 1 and not Path(name).exists()
    finally:
        os.kill(int(child), signal.SIGKILL)


def test_a_tree_deeper_than_a_path_can_name_is_removed(parent):
    """A program can nest folders thousands deep (mkdir and chdir in a loop), with permissions
    taken (no read, no write, none) at every depth, the ones moved up included."""
    maker, folder = start_maker(parent, code=MAKER.replace("print(folder.name, flush=True)", """
fd = os.open(folder.name, os.O_RDONLY)
for i in range(3000):
    os.mkdir("dddddddddd", dir_fd=fd)
    inner = os.open("dddddddddd", os.O_RDONLY, dir_fd=fd)
    if i:
        os.chmod(f"/proc/self/fd/{fd}", (0o300, 0o500, 0o000)[i % 3])  # (folders are moved up 64 deep: each mode)
    os.close(fd)
    fd = inner
os.close(os.open("payload", os.O_WRONLY | os.O_CREAT, 0o644, dir_fd=fd))
print(folder.name, flush=True)"""))
    maker.kill()
    maker.wait()
    assert sweep_as_nobody(parent) == {"folders": 1, "mib": 1.0, "kept": 0}
    assert not folder.exists()


def test_a_prisoners_program_still_running_cannot_turn_the_sweep_outside(parent):
    """Without bubblewrap, a killed grading's program may live on as its prisoner uid, in its
    run folder, swapping a folder of it for a link to one of the grader's (renameat2's
    RENAME_EXCHANGE in a loop) while root sweeps: nothing outside is removed or changed."""
    swapper = r"""
import ctypes, os, sys
libc = ctypes.CDLL(None, use_errno=True)
os.chdir(sys.argv[1])
os.mkdir("d")
for i in range(5):
    open(f"d/f{i}", "w").close()
os.symlink(sys.argv[2], "alt")
for i in range(20000):
    open(f"junk{i:05d}", "w").close()  # the sweep spends a while here
print("ready", flush=True)
while True:
    libc.renameat2(-100, b"d", -100, b"alt", 2)
"""
    victim = parent / "graders"
    victim.mkdir()
    for i in range(200):
        (victim / f"precious-{i}").write_text("the grader's")
    for attempt in range(3):
        folder = parent / f"{GRADING_PREFIX}swapped{attempt}"  # its maker (root) gone
        folder.mkdir(mode=0o711)
        run = folder / "run"
        run.mkdir()
        os.chown(run, PRISONER, PRISONER)
        program = subprocess.Popen(["setpriv", f"--reuid={PRISONER}", f"--regid={PRISONER}", "--clear-groups",
                                    "/usr/bin/python3", "-c", swapper, str(run), str(victim)],
                                   stdout=subprocess.PIPE, text=True)
        try:
            assert program.stdout.readline().strip() == "ready"
            from grader.grading_folders import sweep_left_folders

            sweep_left_folders((str(parent),), budget_s=60)
        finally:
            program.kill()
            program.wait()
        assert sorted(p.name for p in victim.iterdir()) == sorted(f"precious-{i}" for i in range(200)), attempt
        assert victim.stat().st_mode & 0o777 == 0o755 and not os.path.islink(victim)
        subprocess.run(["rm", "-rf", str(folder)], check=True)


def test_a_running_server_sweeps_when_told_and_now_and_then(parent):
    """What a grading process that died leaves is swept when its worker says so (now()), and
    in any case at the next round; the rounds end with the server."""
    said = []
    told = FolderSweeper(said.append, every_s=3600, parents=(str(parent),)).start()
    try:
        time.sleep(0.3)  # its first round, at once, found nothing
        left = killed_maker(parent, nobody=False)  # this process's user's, as a server's
        told.now()
        deadline = time.monotonic() + 30
        while left.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not left.exists() and [s.folders for s in said] == [1]
    finally:
        told.stop()
    assert not told.running
    rounds = FolderSweeper(said.append, every_s=0.2, parents=(str(parent),)).start()
    try:
        time.sleep(0.3)
        left = killed_maker(parent, nobody=False)
        deadline = time.monotonic() + 30
        while left.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not left.exists() and [s.folders for s in said] == [1, 1]
    finally:
        rounds.stop()
    assert not rounds.running


def test_the_rounds_go_on_when_their_log_line_fails(parent):
    """(stderr a pipe whose reader is gone: the line raises; the next round still comes.)"""
    said = []

    def log_line(swept):
        said.append(swept.folders)
        raise BrokenPipeError

    rounds = FolderSweeper(log_line, every_s=0.2, parents=(str(parent),)).start()
    try:
        for count in (1, 2):
            killed_maker(parent, nobody=False)
            deadline = time.monotonic() + 30
            while len(said) < count and time.monotonic() < deadline:
                time.sleep(0.05)
            assert said == [1] * count and rounds.running
    finally:
        rounds.stop()


def test_a_folder_where_the_temporary_folder_fell_back_to_is_swept():
    """Python's temporary folder is /var/tmp while /tmp is full; a grading killed then left its
    folder there, and the sweep of an ordinary day (its temporary folder /tmp) finds it."""
    from grader.grading_folders import sweep_left_folders

    with own_folder("kfgrade-test-fallback-", parent="/var/tmp") as fallback:
        killed = killed_maker(fallback, nobody=False)
        moved = Path("/var/tmp") / killed.name
        killed.rename(moved)
        try:
            sweep_left_folders()
            assert not moved.exists()
        finally:
            subprocess.run(["rm", "-rf", str(moved)], check=True)


def test_a_batch_sweeps_them_first_and_says_so(parent):
    """As nobody, the way an instructor's account runs it, in Japanese, at once after the kill."""
    from moodle_class import make_class

    killed = killed_maker(parent)
    make_class(parent / "download.zip", 2, awkward=False)
    os.chown(parent / "download.zip", NOBODY, NOBODY)
    done = subprocess.run(as_nobody("PATH=/usr/bin:/bin", f"TMPDIR={parent}", str(PROJECT / ".venv" / "bin" / "kfgrade"),
                                    "batch", str(parent / "download.zip"), "--out", str(parent / "out"), "--lang", "ja"),
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert f"途中で強制終了された採点が {parent} に残したフォルダを 1 個 (1.0 MiB) 削除しました" in done.stderr, done.stderr
    assert not killed.exists()
    assert [p.name for p in parent.iterdir() if p.name.startswith(GRADING_PREFIX)] == []


def two_mistakes() -> bytes:
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8")
    patch = "\n".join((CORPUS_DIR / f"{name}.cpp").read_text(encoding="utf-8")
                      for name in ("slerp_long_path", "hermite_swapped_basis"))
    return replace_functions(reference, patch).encode("utf-8")


def left(folder: Path, prefixes: tuple[str, ...] = (GRADING_PREFIX, FILMS_PREFIX)) -> list[Path]:
    return sorted(p for p in folder.iterdir() if p.name.startswith(prefixes))


def wait_for_grading_folder(folder: Path) -> None:
    deadline = time.monotonic() + 60
    while not left(folder, (GRADING_PREFIX,)):
        assert time.monotonic() < deadline, "no grading folder seen"
        time.sleep(0.005)


@pytest.mark.slow
def test_a_killed_servers_folders_are_swept_when_it_is_restarted_at_once(tmp_path):
    """A server killed mid-grading, holding a graded job's pictures: its grading's folder and its
    grading process's kept programs stay; restarted at once (as a supervisor does), it removes
    them, says so in its log, and grades the job it was grading."""
    with own_folder("kfgrade-test-left-by-server-") as temp:
        server = Server(tmp_path / "data", ("--rate-per-minute", "0", "--jobs", "1", "--pictures-when-opened-only"),
                        tmpdir=temp)
        with server:
            held = submit(server.url, two_mistakes()).json()["id"]
            wait_done(server.url, held)
            graded = submit(server.url, CorpusEntry("slerp_long_path", CORPUS_DIR / "slerp_long_path.cpp")
                            .source().encode("utf-8")).json()["id"]
            wait_for_grading_folder(temp)
            server.kill()
            time.sleep(0.5)  # the sandboxes die with their parents
            killed = left(temp)
            assert {p.name.split("-")[1] for p in killed} == {"grading", "kept"}, killed
            server.start()
            assert wait_done(server.url, graded)["result"]["status"]
            remain = left(temp)
        log = server.process.stdout.read().decode(errors="replace")
    swept = re.findall(r"event=swept_left_folders node=\S+ folders=(\d+) mib=[\d.]+ where=(\S+)", log)
    assert swept and int(swept[0][0]) >= 2 and str(temp) in swept[0][1].split(":"), log[-2000:]
    assert not set(killed) & set(remain), remain
    assert all(p.name.startswith(FILMS_PREFIX) for p in remain) and len(remain) <= 1, \
        "no grading's folder left; the new server's grading process keeps its own programs' folder"


@pytest.mark.slow
def test_a_grading_process_killed_mid_grading_leaves_nothing_for_long(tmp_path):
    """The OOM killer's pick (or a worker's stop at the deadline): the job is graded again by a
    new grading process, and the killed one's folder goes at once, while the server runs on."""
    with own_folder("kfgrade-test-left-by-child-") as temp:
        with Server(tmp_path / "data", ("--rate-per-minute", "0", "--jobs", "1"), tmpdir=temp) as server:
            job = submit(server.url, two_mistakes()).json()["id"]
            wait_for_grading_folder(temp)
            killed = left(temp, (GRADING_PREFIX,))
            for pid in grading_processes(server.process.pid):
                os.kill(pid, signal.SIGKILL)
            assert wait_done(server.url, job)["result"]["status"] == "graded"
            deadline = time.monotonic() + 30
            while set(killed) & set(left(temp)) and time.monotonic() < deadline:
                time.sleep(0.1)
            assert not set(killed) & set(left(temp)), left(temp)


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-v"]))
