"""How long and how much a grading may take: the limits of each step, and fitting
them into a time budget (VPL's VPL_MAXTIME)."""

from __future__ import annotations

import dataclasses
import math
import os
import resource
from dataclasses import dataclass

from .sandbox import Limits, tasks_of

COMPILE_LIMITS = Limits(wall_s=20.0, cpu_s=20, memory_bytes=2 << 30, file_bytes=64 << 20, output_bytes=32 << 10)
RUN_LIMITS = Limits(wall_s=3.0, cpu_s=3, memory_bytes=1 << 30)  # a part takes milliseconds
SHARED_START_RUNS = 6  # the run limits the one start of every part may take (shared_start.py); then it is killed
SHARED_START_MARGIN_S = 1.0  # that process's own start, beyond its jobs' limits
ALONE_RUNS = 11  # when it fails: after the probe, a process a function part, a playback scenario, the filmstrip
PROBE_AGAIN_S = 3.0  # the least a second probe gets (a machine too busy to start the program in one run's time)
MIN_RUN_WALL_S = 1.0  # below this a slow but honest submission would time out
MIN_COMPILE_WALL_S = 6.0  # a compile with GLM takes about 0.5 s here, more on a loaded server
SLACK_S = 4.0 + SHARED_START_MARGIN_S  # the reference, comparing, reporting (Python's start: the caller's overhead)


def probe_again_limits(run: Limits, jobs: int) -> Limits:
    """The limits of a second probe, after the first ran out of time: long enough that only a
    start-up that never ends runs out again on a busy machine (twice a run, at least
    PROBE_AGAIN_S), and no longer than the alone runs would take. A start-up that fails it
    takes no alone runs, so that case stays within what _limited_s counts; one that passes
    it (a slow machine, or a program that starts slowly on purpose) is followed by the alone
    runs, and the grading may then take up to this probe's time more than the worst case
    (within SLACK_S at the default limits; at the shortest maxtime VPL's own margin)."""
    alone_s = math.ceil(ALONE_RUNS / max(1, jobs)) * run.wall_s
    wall_s = min(alone_s, max(2 * run.wall_s, PROBE_AGAIN_S))
    return dataclasses.replace(run, wall_s=wall_s, cpu_s=max(run.cpu_s, math.ceil(wall_s)))


def _limited_s(compile_wall_s: float, run_wall_s: float, jobs: int) -> float:
    """The most a grading's steps can take under these limits: compile and link, then as
    many run limits one after another as the runs fill on ``jobs`` workers at worst."""
    jobs = max(1, jobs)
    rounds = math.ceil(SHARED_START_RUNS / jobs) + 1 + math.ceil(ALONE_RUNS / jobs)
    return 2 * compile_wall_s + rounds * run_wall_s


def runs_s(run_wall_s: float, jobs: int, picture_jobs: int = 0) -> float:
    """The most a grading's runs can take, one run limit after another as they fill ``jobs``
    workers at worst, with ``picture_jobs`` in the one start too (what a filmstrip begun
    with the grading may wait, at most)."""
    jobs = max(1, jobs)
    return _limited_s(0.0, run_wall_s, jobs) + math.ceil(picture_jobs / jobs) * run_wall_s + SHARED_START_MARGIN_S


@dataclass(frozen=True)
class GradingLimits:
    """The limits of the compile and link steps, and of each run of the submission."""

    compile: Limits = COMPILE_LIMITS
    run: Limits = RUN_LIMITS

    def worst_case_s(self, jobs: int) -> float:
        """The longest a grading can take: compile and link, then the runs on ``jobs`` workers."""
        return _limited_s(self.compile.wall_s, self.run.wall_s, jobs) + SLACK_S

    def fit(self, budget_s: float, jobs: int) -> GradingLimits | None:
        """These limits shrunk (never grown) to finish within ``budget_s``; None if that cannot be done."""
        if self.worst_case_s(jobs) <= budget_s:
            return self
        scale = (budget_s - SLACK_S) / _limited_s(self.compile.wall_s, self.run.wall_s, jobs)
        compile_wall, run_wall = self.compile.wall_s * scale, self.run.wall_s * scale
        if scale <= 0 or compile_wall < MIN_COMPILE_WALL_S or run_wall < MIN_RUN_WALL_S:
            return None
        return GradingLimits(
            dataclasses.replace(self.compile, wall_s=compile_wall, cpu_s=max(1, int(compile_wall))),
            dataclasses.replace(self.run, wall_s=run_wall, cpu_s=max(1, int(run_wall))))

    def minimum_budget_s(self, jobs: int) -> float:
        """The shortest budget that fit() accepts."""
        scale = max(MIN_COMPILE_WALL_S / self.compile.wall_s, MIN_RUN_WALL_S / self.run.wall_s)
        return math.ceil(SLACK_S + scale * _limited_s(self.compile.wall_s, self.run.wall_s, jobs))


# Below these hard limits (a VPL jail server's MAXFILESIZE, MAXMEMORY, MAXPROCESSES, set
# before kfgrade starts), a grading cannot be trusted: kfgrade says so instead.
MIN_FILE_BYTES = 1 << 20  # measured: 256 KB works (the harness binary is 130 KB), 100 KB kills the linker
MIN_MEMORY_BYTES = 512 << 20  # measured: 384 MiB of address space works, 256 MiB does not
MIN_SPARE_PROCESSES = 16  # g++ and its helpers, the harness and its children


@dataclass(frozen=True)
class Shortfall:
    """A hard limit found below what a grading needs, and the jail server's setting for it."""

    setting: str
    found: float  # in ``unit``
    needed: float
    unit: str = " MB"  # "" for a count of processes


def hard_limit_shortfalls() -> list[Shortfall]:
    """The hard limits this process already has (and cannot raise) that are too low to grade."""
    found = []
    for kind, setting, needed in ((resource.RLIMIT_FSIZE, "MAXFILESIZE", MIN_FILE_BYTES),
                                  (resource.RLIMIT_AS, "MAXMEMORY", MIN_MEMORY_BYTES)):
        hard = resource.getrlimit(kind)[1]
        if hard != resource.RLIM_INFINITY and hard < needed:
            found.append(Shortfall(setting, round(hard / 2**20, 1), round(needed / 2**20, 1)))
    hard = resource.getrlimit(resource.RLIMIT_NPROC)[1]
    if os.geteuid() != 0 and hard != resource.RLIM_INFINITY:
        needed = tasks_of(os.getuid()) + MIN_SPARE_PROCESSES
        if hard < needed:
            found.append(Shortfall("MAXPROCESSES", hard, needed, ""))
    return found
