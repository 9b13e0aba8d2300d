"""The activity's files (`kfgrade vpl-bundle`): VPL's execution files from bundle_files/,
the framework files for the graphical run, the file students start from, the
instructor guides, and an own model answer and seed as secret execution files."""

from __future__ import annotations

import shlex
import shutil
import stat
from pathlib import Path

from ..rubric import ASSIGNMENTS_DIR, Assignment
from ..shipped import template_dir
from .evaluate import SUBMISSION

BUNDLE_DIR = Path(__file__).parent / "bundle_files"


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
        text = text.replace("@ASSIGNMENT@", assignment.id)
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
