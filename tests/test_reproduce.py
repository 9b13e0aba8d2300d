"""A diagnosis's C++ (its `reproduce`) shows a student the same numbers in their own program:
pasted into main, it prints the expected values with the model answer and other values with
the mistaken file, built the way the template's Makefile builds it, with a real g++.
(Broken copy tried: the keys' yaw and pitch swapped in reproduction() prints other numbers
for the model answer and fails here.)"""

from __future__ import annotations

import re
import subprocess

import pytest

from conftest import PROJECT
from grader.ingest import decode_source

TEMPLATE = PROJECT / "student_template"
MISTAKES = PROJECT / "tests" / "holdout" / "bom_crlf_three_mistakes.cpp"


def run_pasted(source: str, snippet: str, folder) -> list[float]:
    """``source`` with ``snippet`` pasted at the start of its main, built and run: the numbers it printed."""
    pasted = re.sub(r"(int main\([^)]*\)\s*\{)", lambda m: m[1] + "\n" + snippet + "\nreturn 0;\n", source, count=1)
    (folder / "keyframe_sample.cpp").write_text("#include <cstdio>\n" + pasted, encoding="utf-8")
    subprocess.run(["g++", "-std=c++17", "-w", "-I", str(TEMPLATE), str(folder / "keyframe_sample.cpp"),
                    str(TEMPLATE / "keyframe_framework.cpp"), "-lglut", "-lGLU", "-lGL", "-lm", "-o",
                    str(folder / "program")], check=True, capture_output=True)
    out = subprocess.run([str(folder / "program")], check=True, capture_output=True, text=True, timeout=30).stdout
    return [float(x) for x in out.split()]


@pytest.mark.parametrize("code", ["bezier.no_third", "slerp.long_path"])
def test_the_pasted_code_prints_the_expected_numbers_with_the_model_answer(code, grade_json, tmp_path):
    result = grade_json(MISTAKES.read_bytes(), "ja")
    [diagnosis] = [d for p in result["parts"] for d in p["diagnoses"] if d["code"] == code]
    snippet = diagnosis["reproduce"]
    expected = [float(x) for x in snippet.rsplit("：", 1)[1].split()]
    (tmp_path / "model").mkdir()
    (tmp_path / "student").mkdir()
    model = run_pasted((PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8"), snippet,
                       tmp_path / "model")
    assert model == pytest.approx(expected, abs=2e-3)
    student = run_pasted(decode_source(MISTAKES.read_bytes()).text, snippet, tmp_path / "student")
    assert student != pytest.approx(expected, abs=2e-3)
