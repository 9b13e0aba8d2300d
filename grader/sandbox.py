"""Running a program under limits, and the sandbox every compile and run of a
submission goes through.

Limits are rlimits set before exec (CPU, address space, file size, open files,
processes, no core), a wall-clock watchdog, and a session and process group of
its own, killed at the end. The sandbox adds bubblewrap namespaces: no network,
its own PID namespace (so nothing it started outlives it), a private /tmp, the
system read-only, and of the grader's files only the folders it is given. Run as
root, it also drops to a prisoner uid of its own, so that RLIMIT_NPROC counts
its processes alone (the kernel never applies that limit to root).

Where bubblewrap cannot work (no user namespaces, e.g. an unprivileged
container), the grader refuses, unless rlimits-only was allowed explicitly: that
mode is unsafe, and every result says it was used.
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
import fcntl
import os
import resource
import secrets
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from .seccomp_filter import SeccompUnavailable, seccomp_filter

PRISONER_UIDS = range(61000, 62000)
LOCK_DIR = Path("/run/kfgrade-uids") if os.path.isdir("/run") else Path(tempfile.gettempdir()) / "kfgrade-uids"
SWEEP_GRACE_S = 0.05  # how long what is left of a run may take to end before it is killed
SYSTEM_DIRS = ("/usr", "/etc/alternatives", "/etc/ld.so.cache")
SCRATCH_ENV = "KFGRADE_SCRATCH_BYTES"  # the size of a sandboxed run's tmpfs, told to the harness


@dataclass(frozen=True)
class Limits:
    """What one process tree may use."""

    wall_s: float = 10.0
    cpu_s: int = 10
    memory_bytes: int = 1 << 30
    file_bytes: int = 16 << 20
    open_files: int = 64
    processes: int = 32
    output_bytes: int = 64 << 10  # kept of stdout and of stderr each
    scratch_bytes: int = 32 << 20  # each writable place inside the sandbox: a tmpfs of this size


@dataclass(frozen=True)
class RunOutcome:
    """How a process ended, and the start of what it printed."""

    returncode: int | None
    timed_out: bool
    stdout: bytes
    stderr: bytes
    wall_s: float

    @property
    def signal(self) -> int | None:
        """The signal that killed it, if one did."""
        return -self.returncode if self.returncode is not None and self.returncode < 0 else None

    @property
    def ok(self) -> bool:
        """Exited by itself with status 0."""
        return self.returncode == 0 and not self.timed_out


def within_hard_limit(kind: int, wanted: int) -> int:
    """``wanted``, or the hard limit this process already has if that is lower: a process that
    is not root cannot raise a hard limit (a VPL jail has set its server's before we start),
    and asking makes setrlimit fail."""
    hard = resource.getrlimit(kind)[1]
    return wanted if hard == resource.RLIM_INFINITY else min(wanted, hard)


def _set(kind: int, soft: int, hard: int | None = None) -> None:
    hard = soft if hard is None else hard
    resource.setrlimit(kind, (within_hard_limit(kind, soft), within_hard_limit(kind, hard)))


def _preexec(limits: Limits, uid: int | None, nproc: int | None):
    def apply() -> None:
        _set(resource.RLIMIT_CPU, limits.cpu_s, limits.cpu_s + 1)
        _set(resource.RLIMIT_AS, limits.memory_bytes)
        _set(resource.RLIMIT_FSIZE, limits.file_bytes)
        _set(resource.RLIMIT_NOFILE, limits.open_files)
        _set(resource.RLIMIT_CORE, 0)
        if uid is not None:
            _set(resource.RLIMIT_NPROC, limits.processes)
            _become(uid)
        elif nproc is not None:
            _set(resource.RLIMIT_NPROC, nproc)

    return apply


def _pids_of(uid: int):
    """The /proc entries (PIDs, as text) of the processes of ``uid``, zombies included."""
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            try:
                if entry.stat().st_uid == uid:
                    yield entry.name
            except OSError:
                continue


def tasks_of(uid: int) -> int:
    """How many tasks (processes and their threads) ``uid`` runs now: what RLIMIT_NPROC counts."""
    count = 0
    for pid in _pids_of(uid):
        try:
            count += len(os.listdir(f"/proc/{pid}/task"))
        except OSError:
            continue
    return count


def _nproc_for_this_uid(limits: Limits) -> int | None:
    """RLIMIT_NPROC for a run that keeps the grader's own uid (not root: the kernel never
    applies it to root): what the uid runs now plus the run's processes, within the hard
    limit. The PID namespace and the watchdog end them; this keeps a fork bomb from taking
    the machine (or the VPL jail's process limit) meanwhile."""
    if os.geteuid() == 0:
        return None
    return within_hard_limit(resource.RLIMIT_NPROC, tasks_of(os.getuid()) + limits.processes)


def _become(uid: int) -> None:
    os.setgroups([])
    os.setgid(uid)
    os.setuid(uid)


def _kill_group(pgid: int) -> None:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def run_limited(argv: list[str], cwd: Path, limits: Limits, env: dict[str, str] | None = None,
                uid: int | None = None, pass_fds: tuple[int, ...] = ()) -> RunOutcome:
    """Run argv in cwd under limits (no namespaces), inheriting ``pass_fds``; never raises
    for anything the program does."""
    start = time.monotonic()
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        proc = subprocess.Popen(argv, cwd=cwd, stdin=subprocess.DEVNULL, stdout=out, stderr=err, env=env,
                                start_new_session=True, preexec_fn=_preexec(limits, uid, None if uid is not None else
                                                                         _nproc_for_this_uid(limits)),
                                pass_fds=pass_fds)
        # A watchdog thread kills it at the deadline, and we wait without polling:
        # Popen.wait(timeout) sleeps in steps of up to 50 ms, which every run would pay.
        expired = threading.Event()
        watchdog = threading.Timer(limits.wall_s, lambda: (expired.set(), _kill_group(proc.pid)))
        watchdog.daemon = True
        watchdog.start()
        try:
            proc.wait()
        finally:
            watchdog.cancel()
        timed_out = expired.is_set()
        _kill_group(proc.pid)  # whatever it started in its group goes too
        proc.wait()
        out.seek(0)
        err.seek(0)
        return RunOutcome(None if timed_out else proc.returncode, timed_out, out.read(limits.output_bytes),
                          err.read(limits.output_bytes), time.monotonic() - start)


class SandboxMode(enum.Enum):
    """How submissions are confined."""

    BUBBLEWRAP = "bubblewrap"
    RLIMITS_ONLY = "rlimits-only (unsafe)"


class SandboxUnavailable(RuntimeError):
    """bubblewrap cannot run here, and rlimits-only was not allowed."""


@dataclass(frozen=True)
class Mount:
    """A host folder or file made visible inside the sandbox at the same path.

    ``writable`` binds the host's own folder: what is written there lands on the host's
    disk (the compiler's object and binary, which the grader takes back; each file within
    RLIMIT_FSIZE). ``scratch`` shows the folder as a fresh tmpfs of Limits.scratch_bytes
    holding read-only binds of what the folder holds now (the grader's input files): the
    run writes there as in a folder of its own, and none of it reaches the host."""

    path: Path
    writable: bool = False
    scratch: bool = False


@dataclass(frozen=True)
class Sandbox:
    """Runs submission code (and the compiler on it) confined."""

    mode: SandboxMode
    why_unsafe: str = ""  # what made bubblewrap unusable, when mode is RLIMITS_ONLY
    seccomp: Path | None = None  # the BPF filter bubblewrap loads (seccomp_filter.py)
    _root: bool = field(default_factory=lambda: os.geteuid() == 0)

    @property
    def uses_other_uid(self) -> bool:
        """Whether runs switch to a prisoner uid (as root), which reads only what all may read."""
        return self._root

    @property
    def safe(self) -> bool:
        """Whether namespaces confine the code (not only rlimits)."""
        return self.mode is SandboxMode.BUBBLEWRAP

    def run(self, argv: list[str], cwd: Path, limits: Limits, env: dict[str, str], mounts: list[Mount],
            pass_fds: tuple[int, ...] = ()) -> RunOutcome:
        """Run argv confined; only ``mounts`` (and the read-only system) are visible, and of
        the grader's descriptors only ``pass_fds`` (the run's channels) are inherited."""
        with prisoner_uid(self._root) as uid:
            if uid is not None:
                for m in mounts:
                    if m.writable or m.scratch:
                        _give(m.path, uid)
            # bubblewrap itself runs as the submission's uid, as pid 1 of its namespace, where the
            # program can read its /proc/1/environ: it gets the program's environment and nothing
            # of the grader's (docs/sandbox.md, "What a sandboxed process can see"), and the size
            # of its tmpfs, by which the harness knows them (harness_main.cpp, ScratchFull).
            if self.mode is SandboxMode.RLIMITS_ONLY:
                outcome = run_limited(argv, cwd, limits, env, uid, pass_fds)
            elif self.seccomp is None:
                env = {**env, SCRATCH_ENV: str(limits.scratch_bytes)}
                outcome = run_limited(bwrap_argv(argv, cwd, mounts, limits.scratch_bytes), cwd, limits, env, uid,
                                      pass_fds)
            else:
                env = {**env, SCRATCH_ENV: str(limits.scratch_bytes)}
                with open(self.seccomp, "rb") as bpf:
                    outcome = run_limited(bwrap_argv(argv, cwd, mounts, limits.scratch_bytes, bpf.fileno()), cwd,
                                          dataclasses.replace(limits, open_files=limits.open_files + 1), env, uid,
                                          (*pass_fds, bpf.fileno()))
            if uid is not None:
                sweep(uid)
            return outcome


@contextlib.contextmanager
def prisoner_uid(root: bool):
    """A prisoner uid no other run holds, this process's or another's (a lock file per uid),
    for as long as the block lasts; None when we cannot switch uids (not root).

    Two runs sharing a uid would share RLIMIT_NPROC, and one's sweep would kill the other.
    """
    if not root:
        yield None
        return
    LOCK_DIR.mkdir(mode=0o700, exist_ok=True)
    start = secrets.randbelow(len(PRISONER_UIDS))
    for i in range(len(PRISONER_UIDS)):
        uid = PRISONER_UIDS[(start + i) % len(PRISONER_UIDS)]
        fd = os.open(LOCK_DIR / str(uid), os.O_RDWR | os.O_CREAT, 0o600)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            continue
        try:
            yield uid
        finally:
            os.close(fd)  # closing releases the lock
        return
    raise SandboxUnavailable("every prisoner uid is in use")


def processes_of(uid: int) -> list[int]:
    """PIDs of the processes of ``uid`` that still run (zombies run nothing: whoever
    inherited them reaps them in its own time)."""
    pids = []
    for pid in _pids_of(uid):
        try:
            with open(f"/proc/{pid}/stat", "rb") as f:
                state = f.read().rsplit(b")", 1)[1].split()[0]
        except (OSError, IndexError):
            continue
        if state not in (b"Z", b"X"):
            pids.append(int(pid))
    return pids


def sweep(uid: int, wait_s: float = 5.0) -> None:
    """Wait until no process of a prisoner uid is left, killing those that stay.

    The PID namespace dies with the sandbox, but the kernel tears it down
    asynchronously: its init is still exiting when bubblewrap has returned, and a
    fork bomb takes a moment to go. Those are waited for (woken the moment they
    end, not by polling); whatever still runs after a grace period is killed.
    """
    deadline = time.monotonic() + wait_s
    grace = True
    while (pids := processes_of(uid)) and (left := deadline - time.monotonic()) > 0:
        if not grace:
            # kill(-1) as the prisoner itself: every process of that uid, wherever it is
            subprocess.run(["/bin/kill", "-KILL", "-1"], preexec_fn=lambda: _become(uid), env={},
                           stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _wait_for_exit(pids, min(left, SWEEP_GRACE_S))
        grace = False


def _wait_for_exit(pids: list[int], timeout_s: float) -> None:
    """Return when every one of pids has ended, or after timeout_s."""
    fds = []
    for pid in pids:
        try:
            fds.append(os.pidfd_open(pid))
        except OSError:  # ended already
            pass
    try:
        deadline = time.monotonic() + timeout_s
        poller = select.poll()
        for fd in fds:
            poller.register(fd, select.POLLIN)
        waiting = len(fds)
        while waiting and (left := deadline - time.monotonic()) > 0:
            for fd, _ in poller.poll(left * 1000):
                poller.unregister(fd)
                waiting -= 1
    finally:
        for fd in fds:
            os.close(fd)


def _give(folder: Path, uid: int) -> None:
    """Hand a folder (and what is in it) to the prisoner uid."""
    for root, dirs, files in os.walk(folder):
        os.chown(root, uid, uid)
        for name in dirs + files:
            os.chown(os.path.join(root, name), uid, uid, follow_symlinks=False)


def bwrap_argv(argv: list[str], cwd: Path, mounts: list[Mount], scratch_bytes: int,
               seccomp_fd: int | None = None) -> list[str]:
    """The bubblewrap command line that confines argv (with the seccomp filter read from
    ``seccomp_fd``, if given). Its environment is the one bubblewrap is started with (no
    --setenv: the command line is readable inside, as /proc/1/cmdline).

    Every place the run can write is a tmpfs of ``scratch_bytes`` (/tmp, /dev/shm, each
    scratch mount) or a ``writable`` host folder; the root and /dev are read-only."""
    size = ["--size", str(scratch_bytes)]
    out = [shutil.which("bwrap") or "bwrap", "--unshare-all", "--die-with-parent", "--new-session",
           "--cap-drop", "ALL", "--proc", "/proc", "--dev", "/dev", *size, "--tmpfs", "/dev/shm",
           "--remount-ro", "/dev", *size, "--tmpfs", "/tmp"]
    if seccomp_fd is not None:
        out += ["--seccomp", str(seccomp_fd)]
    for d in SYSTEM_DIRS:
        if os.path.exists(d):
            out += ["--ro-bind", d, d]
    for name in ("bin", "lib", "lib64", "sbin"):
        target = os.path.realpath("/" + name)
        if os.path.islink("/" + name) and os.path.exists(target):
            out += ["--symlink", os.path.relpath(target, "/"), "/" + name]
    for m in mounts:
        if m.scratch:
            out += [*size, "--tmpfs", str(m.path)]
            for entry in sorted(os.listdir(m.path)):
                out += ["--ro-bind", str(m.path / entry), str(m.path / entry)]
        else:
            out += ["--bind" if m.writable else "--ro-bind", str(m.path), str(m.path)]
    return out + ["--remount-ro", "/", "--chdir", str(cwd), "--", *argv]


def probe_bubblewrap() -> str:
    """'' if bubblewrap can confine a process here, else why not."""
    if not shutil.which("bwrap"):
        return "bubblewrap (bwrap) is not installed"
    with tempfile.TemporaryDirectory(prefix="kfgrade-probe-") as tmp:
        folder = Path(tmp)
        os.chmod(folder, 0o755)
        sandbox = Sandbox(SandboxMode.BUBBLEWRAP)
        outcome = sandbox.run(["/bin/true"], folder, Limits(wall_s=10), {"PATH": "/usr/bin:/bin"},
                              [Mount(folder, scratch=True)])
    if outcome.ok:
        return ""
    detail = outcome.stderr.decode("utf-8", "replace").strip().splitlines()
    return "bubblewrap cannot create its namespaces here" + (f" ({detail[-1]})" if detail else "")


USER_NAMESPACE_SETTINGS = (  # (the file, the value that turns them off, the sysctl that turns them on)
    ("/proc/sys/user/max_user_namespaces", "0", "user.max_user_namespaces=10000"),
    ("/proc/sys/kernel/unprivileged_userns_clone", "0", "kernel.unprivileged_userns_clone=1"),  # Debian
    ("/proc/sys/kernel/apparmor_restrict_unprivileged_userns", "1", "kernel.apparmor_restrict_unprivileged_userns=0"),
)


def user_namespaces_turned_off() -> str | None:
    """The sysctl that would allow unprivileged user namespaces, if one turns them off here;
    None if every setting allows them (then a refusal comes from elsewhere: a chroot, as a VPL
    jail in chroot mode runs its tasks, where the kernel refuses them whatever the settings)."""
    for path, off, fix in USER_NAMESPACE_SETTINGS:
        try:
            if Path(path).read_text().strip() == off:
                return fix
        except OSError:
            pass
    return None


def filter_or_none() -> Path | None:
    """The seccomp filter, or None where it cannot be built (open_sandbox then says why)."""
    try:
        return seccomp_filter()
    except SeccompUnavailable:
        return None


def open_sandbox(allow_rlimits_only: bool, problem: str | None = None) -> Sandbox:
    """The sandbox to use: bubblewrap with the seccomp filter, or (only if allowed) rlimits
    alone; else SandboxUnavailable. ``problem`` is probe_bubblewrap()'s answer, if asked already."""
    problem = probe_bubblewrap() if problem is None else problem
    if not problem:
        try:
            return Sandbox(SandboxMode.BUBBLEWRAP, seccomp=seccomp_filter())
        except SeccompUnavailable as e:
            problem = str(e)
    if allow_rlimits_only:
        return Sandbox(SandboxMode.RLIMITS_ONLY, why_unsafe=problem)
    raise SandboxUnavailable(problem)


def open_sandbox_or_refuse(allow_rlimits_only: bool, refusing: str) -> Sandbox | None:
    """open_sandbox() for a command that runs submissions; None, after saying on stderr
    "kfgrade: refusing to <refusing> without a sandbox: <why>", where there is none."""
    try:
        return open_sandbox(allow_rlimits_only)
    except SandboxUnavailable as e:
        print(f"kfgrade: refusing to {refusing} without a sandbox: {e}", file=sys.stderr)
        return None
