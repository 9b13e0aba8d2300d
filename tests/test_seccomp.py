"""The sandbox's seccomp filter: every listed system call fails with EPERM inside it,
while what programs need (fork, threads, g++) still works.

Shown to fail against a broken copy: with Sandbox.run given no filter (seccomp=None,
today's main before this test), perf_event_open, keyctl, add_key, unshare and the
namespace clone all succeed (errno 0) inside bubblewrap, and the test fails on them.
"""

from __future__ import annotations

import errno
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

from grader.sandbox import Limits, Mount, Sandbox, SandboxMode
from grader.seccomp_filter import seccomp_filter

PROBE = Path(__file__).parent / "sandbox" / "syscall_probe.c"
REFUSED = ("perf_event_open", "keyctl", "add_key", "request_key", "bpf", "userfaultfd", "io_uring_setup",
           "io_uring_enter", "io_uring_register", "unshare", "setns", "mount", "umount2", "pivot_root", "ptrace",
           "kexec_load", "kexec_file_load", "init_module", "finit_module", "reboot", "swapon", "clone_newuser",
           "ioctl_tiocsti", "socket_vsock", "socket_inet", "socket_inet6", "socket_netlink", "socket_packet",
           "socketpair_inet", "memfd_create", "shmget", "msgget", "mq_open", "fallocate_keep_size")


@pytest.fixture(scope="module")
def probe():
    """The probe, built in a folder a prisoner uid can reach (pytest's own is root's alone)."""
    folder = Path(tempfile.mkdtemp(prefix="kfgrade-test-seccomp-"))
    folder.chmod(0o755)
    binary = folder / "syscall_probe"
    subprocess.run(["gcc", "-O1", "-o", str(binary), str(PROBE)], check=True)
    yield binary
    shutil.rmtree(folder)


def probed(binary: Path, sandbox: Sandbox) -> dict[str, int]:
    outcome = sandbox.run([str(binary)], binary.parent, Limits(wall_s=20), {"PATH": "/usr/bin:/bin"},
                          [Mount(binary.parent)])
    results = {name: int(code) for name, code in (line.split() for line in outcome.stdout.decode().splitlines())}
    assert "fork" in results, outcome  # the probe got to its end (unfiltered, a changed namespace ends it oddly)
    return results


def test_listed_system_calls_fail_with_eperm(probe, sandbox):
    assert sandbox.seccomp is not None and sandbox.seccomp.is_file()
    results = probed(probe, sandbox)
    assert set(REFUSED) <= set(results), results
    assert {name: results[name] for name in REFUSED} == {name: errno.EPERM for name in REFUSED}
    assert results["clone3"] == errno.ENOSYS, "glibc falls back to clone, whose flags the filter sees"
    assert results["fork"] == 0
    assert results["socket_unix"] == 0, "a Unix socket is all a program has, and may have"
    assert results["fallocate"] == 0, "posix_fallocate's mode 0 grows the file, within RLIMIT_FSIZE"


def test_without_the_filter_the_probe_sees_the_difference(probe, sandbox):
    """The probe itself can tell: in bubblewrap without the filter, some of these work."""
    unfiltered = probed(probe, Sandbox(SandboxMode.BUBBLEWRAP))
    assert [name for name in REFUSED if unfiltered[name] != errno.EPERM], unfiltered


def test_the_filter_is_built_once_and_kept(tmp_path):
    first = seccomp_filter(tmp_path)
    assert first.stat().st_size > 0 and first.stat().st_size % 8 == 0  # sock_filter entries
    mtime = first.stat().st_mtime_ns
    assert seccomp_filter(tmp_path) == first and first.stat().st_mtime_ns == mtime
    assert shutil.which("gcc")
