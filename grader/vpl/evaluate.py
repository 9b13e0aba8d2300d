"""Grading inside VPL's jail (`kfgrade vpl-evaluate`): read VPL's environment, refuse what
cannot be trusted, fit the limits into the activity's time and the jail's hard limits,
grade, and print VPL's protocol (the grade, scaled, last)."""

from __future__ import annotations

import re
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

from .. import catalogue
from ..build import Sources, Toolchain
from ..ingest import read_source_file
from ..limits import GradingLimits, hard_limit_shortfalls
from ..pipeline import empty_parts, grade_submission
from ..reporters import vpl as vpl_report
from ..result import Report, Status
from ..rubric import Assignment
from ..sandbox import SandboxUnavailable, open_sandbox, user_namespaces_turned_off

SUBMISSION = "keyframe_sample.cpp"
SECRET_FILES = ("kfgrade_reference.cpp", "kfgrade_seed")
# What VPL's maxtime also covers besides kfgrade's grading: the shell and Python starting,
# vpl_execution, the monitor (measured about 0.5 s on 2 cores, bench/vpl_cold.py).
JAIL_OVERHEAD_S = 1.0


@dataclass(frozen=True)
class VplEnvironment:
    """What VPL's vpl_environment.sh tells a script."""

    subfiles: tuple[str, ...]
    grade_min: float = 0.0
    grade_max: float = 100.0
    lang: str = "en"
    max_time_s: float | None = None

    @classmethod
    def from_env(cls, env: Mapping[str, str]) -> "VplEnvironment":
        """Read VPL_SUBFILES (or VPL_SUBFILE0..N), VPL_GRADEMIN/MAX, VPL_LANG, VPL_MAXTIME."""
        files = [f for f in env.get("VPL_SUBFILES", "").splitlines() if f.strip()]
        if not files:
            files = [env[f"VPL_SUBFILE{i}"] for i in range(1000) if f"VPL_SUBFILE{i}" in env]
        return cls(tuple(files), _number(env.get("VPL_GRADEMIN"), 0.0), _number(env.get("VPL_GRADEMAX"), 100.0),
                   "ja" if env.get("VPL_LANG", "").lower().startswith("ja") else "en",
                   _number(env.get("VPL_MAXTIME"), None))


def _number(text: str | None, default):
    try:
        return float(text) if text not in (None, "") else default
    except ValueError:
        return default


def find_submission(subfiles: tuple[str, ...], folder: Path) -> Path | None:
    """keyframe_sample.cpp among the submitted files, whatever its case (the exact name first)."""
    candidates = [f for f in subfiles if Path(f).name.lower() == SUBMISSION]
    candidates.sort(key=lambda f: Path(f).name != SUBMISSION)
    for name in candidates:
        path = folder / name
        if path.is_file():
            return path
    return None


@dataclass(frozen=True)
class VplAnswer:
    """What vpl_execution prints (VPL's comments and, last, the grade if one is proposed), and
    whether kfgrade graded the file (a compile error is graded: 0, with the compiler's
    words); else it refused or rejected it, and says why."""

    text: str
    graded: bool


def evaluate(env: VplEnvironment, folder: Path, *, assignment: Assignment, sources: Sources, allow_unsafe: bool,
             jobs: int) -> VplAnswer:
    """The answer to one evaluation: VPL's comments and, last, the grade scaled to the activity's range."""
    grade_range = (env.grade_min, env.grade_max)
    lang = env.lang
    if secrets := submitted_secrets(env.subfiles):
        # Its content may stand where the teacher's is: nothing of this folder is trusted, no
        # grade is proposed, and nothing of the submission is built or run.
        reason = catalogue.phrase("vpl_secret_submitted", lang, files=", ".join(secrets))
        report = Report(Status.REJECTED, empty_parts(assignment), reason=reason)
        return VplAnswer(vpl_report.render(report, lang, with_grade=False), False)
    submission = find_submission(env.subfiles, folder)
    if submission is None:
        files = ", ".join(env.subfiles) or "-"
        report = Report(Status.REJECTED, empty_parts(assignment), reason=catalogue.phrase("vpl_no_file", lang, files=files))
        return VplAnswer(vpl_report.render(report, lang, grade_range), False)
    limits = GradingLimits()
    if env.max_time_s is not None:
        fitted = limits.fit(env.max_time_s - JAIL_OVERHEAD_S, jobs)
        if fitted is None:
            needed = limits.minimum_budget_s(jobs) + JAIL_OVERHEAD_S
            reason = catalogue.phrase("vpl_too_short", lang, maxtime=env.max_time_s, needed=needed)
            report = Report(Status.INTERNAL_ERROR, empty_parts(assignment), submission.name, reason=reason)
            return VplAnswer(vpl_report.render(report, lang, with_grade=False), False)
        limits = fitted
    if shortfalls := hard_limit_shortfalls():
        reason = " ".join(catalogue.phrase("vpl_jail_limit", lang, setting=f.setting, found=f.found, needed=f.needed,
                                           unit=f.unit) for f in shortfalls)
        report = Report(Status.INTERNAL_ERROR, empty_parts(assignment), submission.name, reason=reason)
        return VplAnswer(vpl_report.render(report, lang, with_grade=False), False)
    try:
        sandbox = open_sandbox(allow_unsafe)
    except SandboxUnavailable as e:
        reason = catalogue.phrase("vpl_no_sandbox", lang, why=no_sandbox_cause(str(e), lang))
        report = Report(Status.INTERNAL_ERROR, empty_parts(assignment), submission.name, reason=reason)
        return VplAnswer(vpl_report.render(report, lang, with_grade=False), False)  # no grade: it would be wrong
    data, size = read_source_file(submission)
    report = grade_submission(data, assignment=assignment, toolchain=Toolchain(sources), sandbox=sandbox,
                              file_name=submission.name, lang=lang, jobs=jobs, limits=limits, size=size)
    return VplAnswer(vpl_report.render(report, lang, grade_range), report.status in (Status.GRADED, Status.COMPILE_ERROR))


# bubblewrap's words when the kernel refuses it a user namespace (EPERM): "No permissions to
# creating new namespace" (0.7), "No permissions to create a new namespace" (0.8), Debian's too
USER_NAMESPACE_REFUSED = re.compile(r"No permissions to creat\w* (?:a )?new namespace")


def no_sandbox_cause(problem: str, lang: str) -> str:
    """Why bubblewrap cannot run here, as the teacher's action, in the student's language:
    the sysctl that turns user namespaces off, whatever bubblewrap said (EPERM, ENOSPC, an
    AppArmor "Permission denied"); where none does, a kernel refusal (EPERM) is the jail's
    chroot mode (USE_NAMESPACE=false: the kernel refuses them to a chrooted process
    whatever the settings); the seccomp filter or bubblewrap missing, said so; anything
    else in bubblewrap's own words, quoted (probe_bubblewrap keeps its last line)."""
    if not shutil.which("bwrap"):
        return catalogue.phrase("vpl_sandbox_missing", lang)
    if "seccomp" in problem:
        return catalogue.phrase("vpl_sandbox_seccomp", lang)
    setting = user_namespaces_turned_off()
    if setting:
        return catalogue.phrase("vpl_sandbox_userns_off", lang, setting=setting)
    if USER_NAMESPACE_REFUSED.search(problem):
        return catalogue.phrase("vpl_sandbox_chroot", lang)
    said = re.search(r"\((.*)\)$", problem)
    if said:
        return catalogue.phrase("vpl_sandbox_other", lang, said=said[1])
    return catalogue.phrase("vpl_sandbox_silent", lang)


def submitted_secrets(subfiles: tuple[str, ...]) -> list[str]:
    """Submitted files named as a secret execution file (whatever the case)."""
    return [f for f in subfiles if Path(f).name.lower() in SECRET_FILES]
