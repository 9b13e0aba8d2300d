"""What a process the grader starts for itself (a service's grading process, a batch's
worker) does first: die with the process that started it."""

from __future__ import annotations

import ctypes
import os
import signal

PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def die_with(parent_pid: int) -> None:
    """This process is killed when the thread that started it ends, its parent killed with
    SIGKILL included (PR_SET_PDEATHSIG: a pipe or a pool's queue would only be noticed at the
    next job, if ever); if the parent is already gone, now. Its sandboxes die with it
    (bubblewrap's --die-with-parent)."""
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_PDEATHSIG)")
    if os.getppid() != parent_pid:
        os._exit(1)
