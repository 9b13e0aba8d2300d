"""`pip install .` (not editable) gives a kfgrade that works without the source tree: it
grades, writes a VPL bundle, and checks its reference (broken copy tried: without the
kfgrade_student_template and kfgrade_reference packages of pyproject.toml, as before,
vpl-bundle and grade fail to find student_template/)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from conftest import PROJECT


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """A virtual environment of the system's Python with kfgrade's wheel installed; its
    dependencies come from the project's .venv (PYTHONPATH), not from the network."""
    folder = tmp_path_factory.mktemp("installed")
    # from a copy without the build leftovers of other builds (setuptools reuses build/)
    tree = shutil.copytree(PROJECT, folder / "tree", ignore=shutil.ignore_patterns(
        ".git", ".venv", "build", "*.egg-info", "__pycache__", ".pytest_cache", "kfgrade-data"))
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", str(tree), "-w", str(folder)],
                   check=True, capture_output=True)
    wheel = next(folder.glob("kfgrade-*.whl"))
    subprocess.run(["/usr/bin/python3", "-m", "venv", str(folder / "venv")], check=True)
    subprocess.run([str(folder / "venv" / "bin" / "pip"), "install", "-q", "--no-deps", str(wheel)], check=True,
                   capture_output=True)
    return folder / "venv"


def run(venv: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    deps = sysconfig.get_paths()["purelib"]  # this interpreter's site-packages: numpy, fastapi, ...
    return subprocess.run([str(venv / "bin" / "kfgrade"), *args], cwd=cwd, capture_output=True, text=True,
                          env={"PATH": "/usr/bin:/bin", "PYTHONPATH": deps, "HOME": str(cwd)}, timeout=300)


def test_an_installed_kfgrade_grades_and_bundles_outside_the_source_tree(installed, tmp_path):
    source = tmp_path / "keyframe_sample.cpp"
    source.write_bytes((PROJECT / "reference" / "keyframe_sample.cpp").read_bytes())
    graded = run(installed, "grade", str(source), "--format", "json", cwd=tmp_path)
    assert graded.returncode == 0, graded.stderr
    assert json.loads(graded.stdout)["score"] == 100
    bundled = run(installed, "vpl-bundle", "--out", str(tmp_path / "bundle"), cwd=tmp_path)
    assert bundled.returncode == 0, bundled.stderr
    assert (tmp_path / "bundle" / "requested" / "keyframe_sample.cpp").read_bytes() == \
        (PROJECT / "student_template" / "keyframe_sample.cpp").read_bytes()
    checked = run(installed, "reference", "--check", cwd=tmp_path)
    assert checked.returncode == 0, checked.stdout + checked.stderr
    module = run(installed, "grade", "--help", cwd=tmp_path)
    assert module.returncode == 0
    where = subprocess.run([str(installed / "bin" / "python"), "-c", "import grader; print(grader.__file__)"],
                           capture_output=True, text=True, cwd=tmp_path)
    assert str(installed) in where.stdout, "the installed copy, not the source tree, was tested"
