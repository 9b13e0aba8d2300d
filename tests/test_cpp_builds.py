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


def test_the_harness_optimised_answers_as_unoptimised(tmp_path, monkeypatch, assignment):
    """HARNESS_FLAGS builds the harness's own code with -O2: every sample and picture of
    the reference stays the same to the bit as with the harness at -O0."""
    import grader.build as build
    from grader.filmstrip import snapshot_frames
    from grader.rubric import FUNCTION_PARTS
    from grader.run import RUN_ENV, function_input, playback_input

    binaries = {}
    for level in ("-O0", "-O2"):
        monkeypatch.setattr(build, "HARNESS_FLAGS", [level])
        binaries[level] = build.Toolchain(build.Sources(), tmp_path / f"cache{level}").reference_binary()
    assert binaries["-O0"].read_bytes() != binaries["-O2"].read_bytes()
    outputs = {}
    for level, binary in binaries.items():
        work = tmp_path / f"run{level}"
        work.mkdir()
        for part in assignment.parts:
            if part.id in FUNCTION_PARTS:
                (work / f"{part.id}.in").write_text(function_input(part.function_scenarios))
                with open(work / f"{part.id}.out", "wb") as out:
                    subprocess.run([str(binary), "functions", part.id, f"{part.id}.in", str(out.fileno()),
                                    "--all-variants"], cwd=work, check=True, timeout=60, pass_fds=[out.fileno()])
            else:
                for sc in part.playback_scenarios:
                    (work / f"{sc.name}.in").write_text(playback_input(sc, snapshot_frames(sc)))
                    with open(work / f"{sc.name}.out", "wb") as out, open(work / f"{sc.name}.rgb", "wb") as rgb:
                        subprocess.run([str(binary), "playback", f"{sc.name}.in", str(out.fileno()), str(rgb.fileno())],
                                       cwd=work, env=RUN_ENV, check=True, timeout=60,
                                       pass_fds=[out.fileno(), rgb.fileno()])
        outputs[level] = {p.name: p.read_bytes() for p in work.iterdir() if p.suffix in (".out", ".rgb")}
    assert len(outputs["-O0"]) > 10 and all(outputs["-O0"][f"{sc.name}.rgb"].startswith(b"snapshot ")
                                            for p in assignment.parts for sc in p.playback_scenarios)
    assert outputs["-O2"] == outputs["-O0"]
