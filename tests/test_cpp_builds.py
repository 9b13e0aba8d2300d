"""The C++ of the project builds cleanly: the reference, the mutants, the template
and the harness with -Wall -Wextra -Werror, and the reference as a CMake target."""

from __future__ import annotations

import subprocess

import pytest

from conftest import PROJECT

INCLUDES = ["-I", str(PROJECT / "student_template"), "-I", str(PROJECT / "grader" / "harness")]
SOURCES = ["reference/keyframe_sample.cpp", "reference/mutants.cpp", "student_template/keyframe_sample.cpp",
           "student_template/keyframe_framework.cpp", "grader/harness/harness_main.cpp",
           "grader/harness/offscreen_glut.cpp"]


@pytest.mark.parametrize("source", SOURCES)
def test_builds_without_warnings(source):
    proc = subprocess.run(["g++", "-std=c++17", "-fsyntax-only", "-Wall", "-Wextra", "-Werror", *INCLUDES,
                           str(PROJECT / source)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


@pytest.mark.slow
def test_reference_is_a_cmake_target(tmp_path):
    subprocess.run(["cmake", "-S", str(PROJECT / "reference"), "-B", str(tmp_path), "-DCMAKE_BUILD_TYPE=Release"],
                   check=True, capture_output=True, timeout=120)
    proc = subprocess.run(["cmake", "--build", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (tmp_path / "keyframe_reference").is_file()
