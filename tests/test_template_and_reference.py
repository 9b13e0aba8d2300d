"""The template and the model answer: what the two must get, that they share the
given code, and that the template builds and draws with the real freeglut."""

from __future__ import annotations

import os
import shutil
import struct
import subprocess
import time

import numpy as np
import pytest

from conftest import PROJECT
from cpp_source import function_spans

TEMPLATE = PROJECT / "student_template"
REFERENCE = PROJECT / "reference" / "keyframe_sample.cpp"
TASKS = {"hermite": "InterpolatePositionHermite", "bezier": "InterpolatePositionBezier",
         "bspline": "InterpolatePositionBSpline", "slerp": "InterpolateOrientationSlerp"}


def test_template_reports_the_four_tasks_not_implemented(grade_json):
    result = grade_json((TEMPLATE / "keyframe_sample.cpp").read_text(encoding="utf-8"))
    assert result["status"] == "graded"
    by_id = {p["id"]: p for p in result["parts"]}
    for part in TASKS:
        assert [d["code"] for d in by_id[part]["diagnoses"]] == [f"{part}.not_implemented"]
        assert by_id[part]["score"] == 0
    for part in ("euler", "linear", "playback"):
        assert by_id[part]["diagnoses"] == [], part
    assert result["score"] == 0


def test_model_answer_gets_exactly_full_marks(grade_json):
    result = grade_json(REFERENCE.read_text(encoding="utf-8"))
    assert (result["status"], result["score"], result["max_score"]) == ("graded", 100, 100)
    assert all(p["score"] == p["max_score"] and not p["diagnoses"] for p in result["parts"])


def test_template_shares_the_given_code_with_the_reference():
    template = (TEMPLATE / "keyframe_sample.cpp").read_text(encoding="utf-8")
    reference = REFERENCE.read_text(encoding="utf-8")
    t_spans, r_spans = function_spans(template), function_spans(reference)
    given = set(t_spans) - set(TASKS.values())
    assert {"InterpolatePositionLinear", "InterpolateOrientationEuler", "ConvMatToEuler", "ConvEulerToMat",
            "Idle", "Display", "Keyboard", "main", "InitKeyframes"} <= given
    for name in given:
        assert template[slice(*t_spans[name])] == reference[slice(*r_spans[name])], name
    for name in TASKS.values():
        assert "TODO" in template[slice(*t_spans[name])]


def read_xwd(path) -> np.ndarray:
    """An XWD screen dump (xwd -root) as an (h, w, 3) array; 24/32-bit TrueColor only."""
    data = path.read_bytes()
    fields = struct.unpack(">25I", data[:100])
    header_size, width, height = fields[0], fields[4], fields[5]
    bits_per_pixel, bytes_per_line, ncolors = fields[11], fields[12], fields[19]
    assert bits_per_pixel in (24, 32), bits_per_pixel
    size = bits_per_pixel // 8
    start = header_size + ncolors * 12
    pixels = np.frombuffer(data, dtype=np.uint8, count=bytes_per_line * height, offset=start)
    pixels = pixels.reshape(height, bytes_per_line)[:, : width * size].reshape(height, width, size)
    lsb_first = fields[7] == 0  # byte_order: B, G, R(, x) in memory
    return pixels[:, :, [2, 1, 0]] if lsb_first else pixels[:, :, [size - 3, size - 2, size - 1]]


@pytest.mark.needs_display
def test_template_builds_with_freeglut_and_draws_the_model(tmp_path):
    for tool in ("make", "Xvfb", "xwd"):
        assert shutil.which(tool), f"{tool} is missing: run ci/setup.sh"
    build = tmp_path / "template"
    shutil.copytree(TEMPLATE, build)
    subprocess.run(["make", "-s"], cwd=build, check=True, timeout=120)
    display = ":%d" % (90 + os.getpid() % 100)
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "800x600x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    env = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE="1")
    program = None
    try:
        time.sleep(1.0)
        program = subprocess.Popen([str(build / "keyframe_sample")], cwd=build, env=env,
                                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        time.sleep(2.0)
        assert program.poll() is None, program.stderr.read().decode()
        shot = tmp_path / "screen.xwd"
        subprocess.run(["xwd", "-root", "-silent", "-out", str(shot)], env=env, check=True, timeout=30)
    finally:
        if program:
            program.kill()
        xvfb.kill()
    image = read_xwd(shot).astype(int)
    # The model's four faces have saturated colours; the background (0.1, 0.1, 0.15) and
    # the white key markers have none.
    saturation = image.max(axis=2) - image.min(axis=2)
    assert (saturation > 80).sum() > 50, "no model pixels on the screen"
    background = np.array([0.1, 0.1, 0.15]) * 255
    assert (np.abs(image - background).max(axis=2) < 8).sum() > 1000, "the program's window is not on the screen"
    # The window says what it shows: the path of the current method (DrawPath's colour) and
    # the lines of text at its top left (white on the background).
    path = np.array([1.0, 0.8, 0.2]) * 255
    assert (np.abs(image - path).max(axis=2) < 30).sum() > 200, "no path drawn"
    assert (image[:100, :300].min(axis=2) > 200).sum() > 300, "no text at the top left"


@pytest.mark.parametrize("drill, function", [("yaw_wrap", "InterpolateOrientationEuler"),
                                             ("conjugate", "InterpolateOrientationSlerp")])
def test_drill_templates_differ_from_the_reference_in_their_blank_only(drill, function):
    text = (TEMPLATE / "drills" / drill / "keyframe_sample.cpp").read_text(encoding="utf-8")
    reference = REFERENCE.read_text(encoding="utf-8")
    d_spans, r_spans = function_spans(text), function_spans(reference)
    assert set(d_spans) == set(r_spans)
    for name in d_spans:
        same = text[slice(*d_spans[name])] == reference[slice(*r_spans[name])]
        assert same == (name != function), name
    assert "TODO" in text[slice(*d_spans[function])]
