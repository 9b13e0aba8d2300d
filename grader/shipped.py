"""Where the files kfgrade ships beside its code are: the student template and the model
answer. In a source tree (or an editable install) they are the project's
`student_template/` and `reference/`; installed from a wheel (`pip install .`), the
packages `kfgrade_student_template` and `kfgrade_reference`, which pyproject.toml maps
onto those same folders."""

from __future__ import annotations

import importlib.util
from functools import cache
from pathlib import Path

PROJECT_DIR = Path(__file__).resolve().parent.parent


def _shipped(folder: str, package: str) -> Path:
    here = PROJECT_DIR / folder
    if here.is_dir():
        return here
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        raise FileNotFoundError(f"kfgrade is installed without its {folder}/ (package {package})")
    return Path(list(spec.submodule_search_locations)[0])


@cache
def template_dir() -> Path:
    """student_template/: the sample program, its headers, the drills' templates."""
    return _shipped("student_template", "kfgrade_student_template")


@cache
def reference_dir() -> Path:
    """reference/: the model answer, its mutants, the goldens."""
    return _shipped("reference", "kfgrade_reference")
