"""Running a VPL bundle the way Moodle VPL and its jail do (as FORMATS.md measured the
real vpl-jail-system), and reading the output the way Moodle does (moodle_vpl_parser.py).

The jail: one fresh folder with the submitted files, the activity's execution
files and a vpl_environment.sh; the action's script runs; the execution files not
kept are deleted; vpl_execution runs if the script left one; its stdout is what
Moodle parses.
"""

from __future__ import annotations

import atexit
import functools
import os
import random
import select
import shlex
import shutil
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from conftest import PROJECT
from moodle_vpl_parser import MoodleReading, read_like_moodle

NOT_EXECUTION_FILES = {"GUIDE.md", "GUIDE.ja.md", "requested"}


@dataclass(frozen=True)
class VplRun:
    """What Moodle gets from one evaluation, read with mod_vpl's own rules (moodle_vpl_parser.py)."""

    compilation: str
    execution: str | None  # None: the script left no vpl_execution

    def reading(self, older: bool = False) -> MoodleReading:
        """How a Moodle site reads the output (``older``: its parser before ccb4e484)."""
        return read_like_moodle(self.execution or "", older)

    @property
    def grade(self) -> str:
        """The proposed grade: the text after the last line starting with 'Grade :=>>'."""
        return self.reading().grade

    @property
    def comments(self) -> str:
        """The proposed comments: 'Comment :=>>' lines and the lines inside <|-- ... --|> blocks."""
        return self.reading().comments

    @property
    def titles(self) -> list[str]:
        """Comment lines shown as titles."""
        return self.reading().shown.titles

    @property
    def preformatted(self) -> list[str]:
        """Comment lines shown preformatted."""
        return self.reading().shown.preformatted


# mod_vpl's locale loop, as vpl_submission_CE.class.php (da0f80a2) appends it to vpl_environment.sh
# (real_vpl_jail.py sends the same)
SET_LANG = """for NEWLANG in $VPL_LANG en_US.UTF-8 C.utf8 POSIX C
do
    export LC_ALL=$NEWLANG 2> .vpl_set_locale_error
    if [ -s .vpl_set_locale_error ]; then
        rm .vpl_set_locale_error
        continue
    else
        break
    fi
done
"""
# The jail server's own hard limits while the scripts run (vpl-jail-system's shipped
# configuration, as `ulimit -a` in a real task shows them: tests/real_vpl_jail.py): set
# before the script starts. No address-space limit: the real jail's memory limit is a
# cgroup's, where the host has the memory controller.
JAIL_HARD_LIMITS = ("--fsize=67108864", "--cpu=1800", "--nproc=500", "--nofile=20000")
PRISONER_UIDS = range(10000, 12001)  # the shipped MIN_PRISONER_UGID..MAX_PRISONER_UGID
# A task's PATH is the daemon's, as a service manager gives it; kfgrade is found where an
# install puts it (here: a folder holding only kfgrade, last), never the project's .venv/bin first.
SYSTEM_PATH = "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
@functools.cache
def kfgrade_installed_for_the_jail() -> Path:
    """kfgrade installed as a jail server's teacher installs it (ci/install-jail-server.sh),
    into a prefix of this test process's own (removed at its exit): a task sees the host's
    disk but not its /tmp or /var/tmp, where the project (and its .venv) may be. The folder
    holding only `kfgrade`, for the daemon's PATH."""
    prefix = Path(tempfile.mkdtemp(prefix="kfgrade-jail-install-", dir="/var/lib"))
    atexit.register(shutil.rmtree, prefix, True)
    prefix.chmod(0o755)
    bin_dir = prefix / "bin"
    bin_dir.mkdir(mode=0o755)
    done = subprocess.run([str(PROJECT / "ci" / "install-jail-server.sh")], capture_output=True, text=True,
                          env={**os.environ, "KFGRADE_PREFIX": str(prefix / "opt"), "KFGRADE_BIN_DIR": str(bin_dir)},
                          timeout=900)
    if done.returncode != 0:
        raise RuntimeError(f"ci/install-jail-server.sh failed:\n{done.stdout[-2000:]}{done.stderr[-2000:]}")
    return bin_dir


def _kfgrade_only_dir() -> Path:
    """Where a task finds kfgrade: installed as a jail server has it (the project itself may
    be under /tmp, which a task does not see)."""
    return kfgrade_installed_for_the_jail()


def _fresh_uid() -> int:
    """A uid no process runs as and no home of /home is named for: a new prisoner, as the jail takes."""
    busy = {int(p.name[1:]) for p in Path("/home").glob("p[0-9]*") if p.name[1:].isdigit()}
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            try:
                busy.add(entry.stat().st_uid)
            except OSError:
                pass
    while (uid := random.choice(PRISONER_UIDS)) in busy:
        pass
    return uid


# What the jail gives a task of its own (a real task's mountinfo and /proc/1, tests/real_vpl_jail.py):
# a PID namespace (the task's first process is pid 1), and a private /tmp, /var/tmp and /dev/shm.
# a PID namespace (the task's first process is pid 1), and HOME/.tmp bound over /tmp, /var/tmp and
# /dev/shm (jail.cpp setupPrivateWritableDirs: on disk, in HOME, shared by the two stages).
PRIVATE_PLACES = ("/tmp", "/var/tmp", "/dev/shm")
_BIND_PRIVATE = "".join(f'mount --bind "$0/.tmp" {p} || exit 97; ' for p in PRIVATE_PLACES) + 'exec "$@"'

# The jail's own launcher of vpl_execution (it sources vpl_environment.sh, so the execution
# stage has the VPL_ variables too), as ci/build-vpl-jail.sh installed it.
BATCH_LAUNCHER = Path("/usr/sbin/vpl/vpl_batch_launcher.sh")


def _write_like_the_jail(path: Path, data: bytes) -> None:
    """A file of the task, as processMonitor::writeFile writes it: a name ending in .sh has
    its carriage returns removed (its shipped launchers have CRLF lines)."""
    path.write_bytes(data.replace(b"\r", b"") if path.name.endswith(".sh") and len(path.name) > 4 else data)


def _as_prisoner(uid: int, home: Path, argv: list[str], limits: tuple[str, ...] = JAIL_HARD_LIMITS) -> list[str]:
    """argv as the jail runs it: namespaces of its own (killed with it), its private places,
    its hard limits, a uid that is not root, no capabilities, NoNewPrivs."""
    return ["unshare", "--mount", "--propagation", "private", "--pid", "--fork", "--kill-child", "--mount-proc", "--",
            "sh", "-c", _BIND_PRIVATE, str(home), "prlimit", *limits, "--", "setpriv", f"--reuid={uid}",
            f"--regid={uid}", "--clear-groups", "--inh-caps=-all", "--no-new-privs", "--", *argv]


def prisoner_home(uid: int) -> Path:
    """The task's HOME, as the jail names it: /home/pUID (made by run_like_vpl)."""
    return Path("/home") / f"p{uid}"


def fresh_uid() -> int:
    """A prisoner uid for a run_like_vpl(uid=...) whose HOME (prisoner_home) a test must know first."""
    return _fresh_uid()


def _on_a_terminal(argv: list[str], cwd: Path, env: dict[str, str], timeout_s: float) -> tuple[str, bool]:
    """Run argv with a pseudo-terminal for its stdin, stdout and stderr, as the jail runs the
    evaluate script; its output (with the terminal's \\r\\n), and whether it ran out of time."""
    master, slave = os.openpty()
    proc = subprocess.Popen(argv, cwd=cwd, env=env, stdin=slave, stdout=slave, stderr=slave, start_new_session=True)
    os.close(slave)
    out, deadline, late = bytearray(), time.monotonic() + timeout_s, False
    while True:
        ready, _, _ = select.select([master], [], [], max(0.0, deadline - time.monotonic()))
        if not ready:
            late = True
            os.killpg(proc.pid, signal.SIGKILL)
            break
        try:
            chunk = os.read(master, 65536)
        except OSError:  # EIO: every writer closed the terminal
            break
        if not chunk:
            break
        out += chunk
    proc.wait()
    os.close(master)
    return out.decode(errors="replace"), late


def run_like_vpl(bundle: Path, submitted: dict[str, bytes], *, action: str = "evaluate", grade_max: float = 10,
                 grade_min: float = 0, lang: str = "en", max_time: float = 240, keep: tuple[str, ...] = (),
                 folder: Path | None = None, hard_limits: tuple[str, ...] = JAIL_HARD_LIMITS,
                 path_first: Path | None = None, extra_env: dict[str, str] | None = None,
                 uid: int | None = None) -> VplRun:
    """One VPL action (evaluate, run) of ``submitted`` with the activity ``bundle``, as the
    jail runs it: a new uid that is not root, HOME the task's folder (fresh: /home/pUID,
    or ``folder`` if given, an empty folder removed afterwards), a PID namespace and a
    private /tmp, /var/tmp, /dev/shm, only the jail's variables and mod_vpl's
    vpl_environment.sh, the server's hard limits set before the script, the script on a
    pseudo-terminal, vpl_execution through the jail's own launcher, and ``max_time`` over
    the script and vpl_execution together. An
    execution past max_time is None, as the monitor gives no result. ``path_first`` is a folder
    put first on PATH (a test's own stand-ins for system tools); ``extra_env`` is added to the
    task's environment, and ``uid`` replaces the fresh prisoner (0: a jail run as root)."""
    if path_first and any(path_first.is_relative_to(p) for p in PRIVATE_PLACES):
        raise ValueError(f"{path_first} is in a place the task has its own of: it would not see it")
    uid = _fresh_uid() if uid is None else uid
    if folder is None and uid == 0:
        folder = Path(tempfile.mkdtemp(prefix="vpl-jail-root-", dir="/home"))
    elif folder is None:
        folder = prisoner_home(uid)
        folder.mkdir(mode=0o700)  # fresh: a home left behind is not this task's
    try:
        execution_files = [p for p in bundle.iterdir() if p.name not in NOT_EXECUTION_FILES]
        for p in execution_files:
            _write_like_the_jail(folder / p.name, p.read_bytes())
            shutil.copymode(p, folder / p.name)
        for name, data in submitted.items():
            _write_like_the_jail(folder / name, data)
        names = "\n".join(submitted)
        env_lines = {"VPL_SUBFILES": names, "VPL_GRADEMIN": grade_min, "VPL_GRADEMAX": grade_max, "VPL_LANG": lang,
                     "VPL_MAXTIME": max_time, "VPL_MAXMEMORY": 2 << 30, "VPL_MAXFILESIZE": 64 << 20,
                     "VPL_MAXPROCESSES": 200, "VPL_COMPILATIONFAILED": "Compilation failed"}
        for i, name in enumerate(submitted):
            env_lines[f"VPL_SUBFILE{i}"] = name
        (folder / "vpl_environment.sh").write_text(
            "#!/bin/bash\n" + "".join(f"export {k}={shlex.quote(str(v))}\n" for k, v in env_lines.items()) + SET_LANG)
        (folder / ".tmp").mkdir()
        (folder / ".tmp").chmod(0o1777)
        for path in [folder, *folder.iterdir()]:
            os.chown(path, uid, uid)
        os.chmod(folder, 0o700)
        path = f"{SYSTEM_PATH}:{_kfgrade_only_dir()}"
        env = {"HOME": str(folder), "TMPDIR": "/tmp", "PATH": f"{path_first}:{path}" if path_first else path,
               "TERM": "dumb", "UID": str(uid), "USER": f"p{uid}", "USERNAME": f"Prisoner {uid}", "VPL_LANG": lang,
               **(extra_env or {})}
        start = time.monotonic()
        script = _as_prisoner(uid, folder, ["bash", f"vpl_{action}.sh"], hard_limits)
        compiled, late = _on_a_terminal(script, folder, env, max_time)
        if late:
            return VplRun(compiled, None)
        for p in execution_files:  # VPL removes the execution files not to keep before running
            if p.name not in keep:
                (folder / p.name).unlink(missing_ok=True)
        program = folder / ("vpl_execution" if action == "evaluate" else "vpl_wexecution")
        if not program.exists():
            return VplRun(compiled, None)
        if action != "evaluate":
            return VplRun(compiled, "")
        if not BATCH_LAUNCHER.is_file():
            raise FileNotFoundError(f"the real jail's {BATCH_LAUNCHER} is not installed: run ci/setup.sh as root")
        launcher = folder / ".vpl_launcher.sh"
        _write_like_the_jail(launcher, BATCH_LAUNCHER.read_bytes())
        launcher.chmod(0o700)
        os.chown(launcher, uid, uid)
        left = max_time - (time.monotonic() - start)
        try:
            executed = subprocess.run(_as_prisoner(uid, folder, ["./.vpl_launcher.sh"], hard_limits), cwd=folder,
                                      env=env,
                                      capture_output=True,
                                      timeout=max(0.1, left))
        except subprocess.TimeoutExpired:
            return VplRun(compiled, None)
        return VplRun(compiled, executed.stdout.decode(errors="replace"))
    finally:
        if uid != 0:
            subprocess.run(["pkill", "-KILL", "-U", str(uid)], capture_output=True)
        shutil.rmtree(folder, ignore_errors=True)
