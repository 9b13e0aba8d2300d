"""The activity's files (`kfgrade vpl-bundle`): VPL's execution files from bundle_files/,
the framework files for the graphical run, the file students start from, the
instructor guides, and an own model answer and seed as secret execution files."""

from __future__ import annotations

import shlex
import shutil
import stat
from pathlib import Path

from .. import catalogue
from ..limits import GradingLimits
from ..rubric import ASSIGNMENTS_DIR, Assignment
from ..shipped import PROJECT_DIR, template_dir
from .evaluate import JAIL_OVERHEAD_S, SUBMISSION

BUNDLE_DIR = Path(__file__).parent / "bundle_files"
# the catalogue's sentences the evaluate script says itself (@name_en@, @name_ja@ in it)
SCRIPT_SENTENCES = ("vpl_script_refused", "vpl_script_failed", "vpl_script_missing")


def _source_dir() -> str:
    """The source folder this kfgrade runs from, for the guide's install step."""
    if (PROJECT_DIR / "ci" / "install-jail-server.sh").is_file():
        return str(PROJECT_DIR)
    return "<your copy of kfgrade's source folder>"


def maxtime_table(lang: str) -> str:
    """The shortest maximum execution time kfgrade grades within, by the jail server's CPUs
    (GradingLimits.minimum_budget_s, plus the jail's own time around kfgrade)."""
    limits = GradingLimits()
    head = ("| CPUs | shortest maximum execution time |", "| CPU 数 | 最大実行時間の最小値 |")[lang == "ja"]
    rows = [f"   | {cpus} | {limits.minimum_budget_s(cpus) + JAIL_OVERHEAD_S:g} s |" for cpus in (1, 2, 4, 8)]
    return "\n".join(["   " + head, "   |---|---|", *rows])


def _secret_args(reference: bool, seed: bool) -> str:
    """The evaluate script's lines that pass this activity's secret execution files on."""
    lines = ['args+=(--reference kfgrade_reference.cpp)'] if reference else []
    lines += ['args+=(--seed "$(tr -dc 0-9 < kfgrade_seed)")'] if seed else []
    return "\n".join(lines) or "# (none: the default model answer and seed)"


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
        text = text.replace("@ASSIGNMENT@", assignment.id).replace("@BUNDLE_DIR@", str(out.resolve()))
        text = text.replace("@SOURCE_DIR@", _source_dir()).replace("@MAXTIME_TABLE@", maxtime_table("en"))
        text = text.replace("@MAXTIME_TABLE_JA@", maxtime_table("ja"))
        for name in SCRIPT_SENTENCES:
            for lang in catalogue.LANGS:
                text = text.replace(f"@{name}_{lang}@", shlex.quote(catalogue.phrase(name, lang)))
        target = out / template.name
        target.write_text(text, encoding="utf-8")
        if target.suffix == ".sh":
            target.chmod(target.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
        written.append(target)
    for name in ("keyframe.h", "model_mesh.h", "keyframe_framework.cpp"):  # for vpl_run.sh's own build
        written.append(Path(shutil.copy(template_dir() / name, out / name)))
    requested = out / "requested"
    requested.mkdir(exist_ok=True)
    written.append(Path(shutil.copy(assignment.template, requested / SUBMISSION)))
    if reference is not None:
        written.append(Path(shutil.copy(reference, out / "kfgrade_reference.cpp")))
    if seed is not None:
        (out / "kfgrade_seed").write_text(f"{seed}\n")
        written.append(out / "kfgrade_seed")
    return written
