"""Moodle VPL: grading inside VPL's jail (`kfgrade vpl-evaluate`) and the activity's
files (`kfgrade vpl-bundle`).

VPL runs an action's script (vpl_evaluate.sh) with the submitted files and the
activity's execution files in one folder, then runs the vpl_execution it left and
reads the grade and comments from that program's stdout. The bundle's evaluate
script grades right away, while the execution files that are secret (an
instructor's own model answer, the seed of the random scenarios) are still there,
deletes them, and leaves a vpl_execution that only prints the finished result.
"""

from __future__ import annotations

import shlex
import shutil
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

from . import catalogue
from .build import Sources, Toolchain
from .ingest import read_source_file
from .limits import GradingLimits, hard_limit_shortfalls
from .pipeline import empty_parts, grade_submission
from .reporters import vpl as vpl_report
from .result import Report, Status
from .rubric import ASSIGNMENTS_DIR, Assignment
from .sandbox import SandboxUnavailable, open_sandbox

SUBMISSION = "keyframe_sample.cpp"
BUNDLE_DIR = Path(__file__).parent / "vpl_bundle"
SECRET_FILES = ("kfgrade_reference.cpp", "kfgrade_seed")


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


def evaluate(env: VplEnvironment, folder: Path, *, assignment: Assignment, sources: Sources, allow_unsafe: bool,
             jobs: int) -> str:
    """The text vpl_execution prints: VPL's comments and, last, the grade scaled to the activity's range."""
    grade_range = (env.grade_min, env.grade_max)
    lang = env.lang
    if secrets := submitted_secrets(env.subfiles):
        # Its content may stand where the teacher's is: nothing of this folder is trusted, no
        # grade is proposed, and nothing of the submission is built or run.
        reason = catalogue.phrase("vpl_secret_submitted", lang, files=", ".join(secrets))
        report = Report(Status.REJECTED, empty_parts(assignment), reason=reason)
        return vpl_report.render(report, lang, with_grade=False)
    submission = find_submission(env.subfiles, folder)
    if submission is None:
        files = ", ".join(env.subfiles) or "-"
        report = Report(Status.REJECTED, empty_parts(assignment), reason=catalogue.phrase("vpl_no_file", lang, files=files))
        return vpl_report.render(report, lang, grade_range)
    limits = GradingLimits()
    if env.max_time_s is not None:
        fitted = limits.fit(env.max_time_s, jobs)
        if fitted is None:
            needed = limits.minimum_budget_s(jobs)
            reason = catalogue.phrase("vpl_too_short", lang, maxtime=env.max_time_s, needed=needed)
            report = Report(Status.INTERNAL_ERROR, empty_parts(assignment), submission.name, reason=reason)
            return vpl_report.render(report, lang, with_grade=False)
        limits = fitted
    if shortfalls := hard_limit_shortfalls():
        reason = " ".join(catalogue.phrase("vpl_jail_limit", lang, setting=f.setting, found=round(f.found_mb, 1),
                                           needed=round(f.needed_mb, 1),
                                           unit="" if f.setting == "MAXPROCESSES" else " MB")
                          for f in shortfalls)
        report = Report(Status.INTERNAL_ERROR, empty_parts(assignment), submission.name, reason=reason)
        return vpl_report.render(report, lang, with_grade=False)
    try:
        sandbox = open_sandbox(allow_unsafe)
    except SandboxUnavailable as e:
        reason = f"refusing to run submitted code without a sandbox ({e}); see the instructor guide"
        report = Report(Status.INTERNAL_ERROR, empty_parts(assignment), submission.name, reason=reason)
        return vpl_report.render(report, lang, with_grade=False)  # no grade: it would be wrong
    data, size = read_source_file(submission)
    report = grade_submission(data, assignment=assignment, toolchain=Toolchain(sources), sandbox=sandbox,
                              file_name=submission.name, lang=lang, jobs=jobs, limits=limits, size=size)
    return vpl_report.render(report, lang, grade_range)


def _secret_args(reference: bool, seed: bool) -> str:
    """The evaluate script's lines that pass this activity's secret execution files on."""
    lines = ['args+=(--reference kfgrade_reference.cpp)'] if reference else []
    lines += ['args+=(--seed "$(tr -dc 0-9 < kfgrade_seed)")'] if seed else []
    return "\n".join(lines) or "# (none: the default model answer and seed)"


def submitted_secrets(subfiles: tuple[str, ...]) -> list[str]:
    """Submitted files named as a secret execution file (whatever the case)."""
    return [f for f in subfiles if Path(f).name.lower() in SECRET_FILES]


def write_bundle(out: Path, assignment: Assignment, *, reference: Path | None, seed: int | None,
                 unsafe: bool) -> list[Path]:
    """The activity's execution files, the file students start from, and the instructor guides."""
    out.mkdir(parents=True, exist_ok=True)
    # a built-in assignment by name; an instructor's own file by its path, which the jail must have too
    named = assignment.path.parent == ASSIGNMENTS_DIR
    options = [f"--assignment {assignment.id if named else shlex.quote(str(assignment.path.resolve()))}"]
    options += ["--unsafe-rlimits-only"] if unsafe else []
    written = []
    for template in sorted(BUNDLE_DIR.iterdir()):
        text = template.read_text(encoding="utf-8").replace("@KFGRADE_OPTIONS@", " ".join(options))
        text = text.replace("@SECRET_ARGS@", _secret_args(reference is not None, seed is not None))
        text = text.replace("@ASSIGNMENT@", assignment.id)
        target = out / template.name
        target.write_text(text, encoding="utf-8")
        if target.suffix == ".sh":
            target.chmod(target.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
        written.append(target)
    template_dir = Sources().template_dir
    for name in ("keyframe.h", "model_mesh.h", "keyframe_framework.cpp"):  # for vpl_run.sh's own build
        written.append(Path(shutil.copy(template_dir / name, out / name)))
    requested = out / "requested"
    requested.mkdir(exist_ok=True)
    written.append(Path(shutil.copy(assignment.template, requested / SUBMISSION)))
    if reference is not None:
        written.append(Path(shutil.copy(reference, out / "kfgrade_reference.cpp")))
    if seed is not None:
        (out / "kfgrade_seed").write_text(f"{seed}\n")
        written.append(out / "kfgrade_seed")
    return written
