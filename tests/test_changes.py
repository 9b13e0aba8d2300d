"""`kfgrade changes`: what a student changed against the template, as listings for the
report; the LaTeX compiled into a report with Debian's upLaTeX and LuaLaTeX, and the PDF
read back by the report PDF's own check."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from conftest import PROJECT, kfgrade
from grader.batch.report_pdf import check, pdf_text
from grader.changes import changes, definitions

TEMPLATE_FILE = PROJECT / "student_template" / "keyframe_sample.cpp"
TEMPLATE = TEMPLATE_FILE.read_text(encoding="utf-8")
MODEL_FILE = PROJECT / "reference" / "keyframe_sample.cpp"
MODEL = MODEL_FILE.read_text(encoding="utf-8")
TASKS = ["InterpolatePositionHermite", "InterpolatePositionBezier", "InterpolatePositionBSpline",
         "InterpolateOrientationSlerp"]


def with_changed_idle() -> str:
    idle = next(d for d in definitions(TEMPLATE) if d.name == "Idle")
    return TEMPLATE.replace(idle.text, idle.text.replace("{", "{\n    glutPostRedisplay();  // 追加", 1), 1)


def test_the_model_answer_lists_the_four_tasks_and_its_helper_in_the_files_order():
    found = changes(MODEL, TEMPLATE)
    assert [c.definition.name for c in found] == ["KeyVelocity"] + TASKS
    assert [c.added for c in found] == [True, False, False, False, False]
    lines = [c.definition.line for c in found]
    assert lines == sorted(lines)
    out = kfgrade("changes", MODEL_FILE, "--format", "text", "--lang", "en")
    assert out.status == 0 and "5 definitions changed or added." in out.stdout
    assert "== InterpolatePositionHermite (changed, lines 54–62) ==" in out.stdout
    assert "== KeyVelocity (added, lines 45–52) ==" in out.stdout
    # the comment right above a function is its explanation, and goes with it
    assert "// Task 1 / 課題1: Hermite interpolation" in out.stdout


def test_the_template_changes_nothing_and_a_changed_idle_is_listed(tmp_path):
    out = kfgrade("changes", TEMPLATE_FILE, "--format", "markdown")
    assert out.status == 0 and "変更箇所はありません" in out.stdout and "```" not in out.stdout
    changed = tmp_path / "keyframe_sample.cpp"
    changed.write_text(with_changed_idle(), encoding="utf-8")
    out = kfgrade("changes", changed, "--format", "markdown", "--lang", "en")
    assert "## Idle (changed, lines" in out.stdout and "glutPostRedisplay();  // 追加" in out.stdout
    assert out.stdout.count("## ") == 1
    commented = tmp_path / "commented.cpp"
    commented.write_text(TEMPLATE.replace("void Idle()", "// メモ\nvoid   Idle( )", 1), encoding="utf-8")
    assert "変更箇所はありません" in kfgrade("changes", commented).stdout  # comments and spacing are no change


@pytest.mark.parametrize("encoding, bom, newline", [("cp932", b"", "\r\n"), ("utf-16", b"", "\n"),
                                                   ("utf-8", b"\xef\xbb\xbf", "\r\n")])
def test_any_encoding_the_grader_takes_comes_out_as_utf8(encoding, bom, newline, tmp_path):
    plain = kfgrade("changes", MODEL_FILE, "--format", "latex").stdout
    submitted = tmp_path / "keyframe_sample.cpp"
    submitted.write_bytes(bom + MODEL.replace("\n", newline).encode(encoding))
    out = kfgrade("changes", submitted, "--format", "latex")
    assert out.status == 0 and out.stdout == plain
    assert "キー i での速度" in out.stdout and "\r" not in out.stdout


def test_code_that_would_end_a_listing_or_a_fence_cannot(tmp_path):
    tricky = MODEL.replace('#include <cstdio>', '#include <cstdio>\nconst char* kNote = "\\\\end{lstlisting} ``` % _";',
                           1) if '#include <cstdio>' in MODEL else None
    assert tricky, "the model answer includes <cstdio>"
    path = tmp_path / "keyframe_sample.cpp"
    path.write_text(tricky, encoding="utf-8")
    latex = kfgrade("changes", path, "--format", "latex").stdout
    assert latex.count("\\end{lstlisting}") == latex.count("\\begin{lstlisting}") == 6
    markdown = kfgrade("changes", path, "--format", "markdown").stdout
    assert "````cpp" in markdown  # a fence longer than the code's own backticks


def compile_report(tmp_path, engine: str, fragment: str) -> bytes:
    """A report of the course's kind around the fragment, compiled: upLaTeX + dvipdfmx, or LuaLaTeX."""
    (tmp_path / "changes.tex").write_text(fragment, encoding="utf-8")
    if engine == "uplatex":
        preamble = "\\documentclass[uplatex,dvipdfmx]{jsarticle}"
        commands = [["uplatex", "-interaction=nonstopmode", "-halt-on-error", "report.tex"],
                    ["dvipdfmx", "-q", "report.dvi"]]
    else:
        preamble = "\\documentclass{ltjsarticle}"
        commands = [["lualatex", "-interaction=nonstopmode", "-halt-on-error", "report.tex"]]
    (tmp_path / "report.tex").write_text(
        preamble + "\n\\usepackage{listings}\n\\begin{document}\n\\section{変更箇所}\n"
        "課題で変更した関数を示す。\n\\input{changes}\n\\end{document}\n", encoding="utf-8")
    for command in commands:
        assert shutil.which(command[0]), f"{command[0]} is missing: run ci/setup.sh"
        done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stdout[-3000:]
    return (tmp_path / "report.pdf").read_bytes()


@pytest.mark.parametrize("engine", ["uplatex", "lualatex"])
def test_the_latex_compiles_into_a_report_whose_pdf_quotes_the_submission(engine, tmp_path):
    """The listings typeset with Japanese comments, and the PDF they make is what the report
    PDF's check calls `matches`: the two commands agree on what was changed."""
    fragment = kfgrade("changes", MODEL_FILE, "--format", "latex").stdout
    pdf = compile_report(tmp_path, engine, fragment)
    result = check({"report.pdf": pdf}, MODEL, TEMPLATE)
    assert result["status"] == "matches", result
    assert result["functions_found"] == ["KeyVelocity"] + TASKS
    if engine == "lualatex":  # its PDF maps its Japanese glyphs back to text
        assert "キー i での速度" in pdf_text(pdf)
    # the same PDF handed in with another program: what that one changed is not quoted
    assert check({"report.pdf": pdf}, with_changed_idle(), TEMPLATE)["status"] == "incomplete"


def test_a_typeset_report_of_a_program_without_the_tangents_times_t_differs(tmp_path):
    """The issue's case typeset for real: the listings of a Hermite whose tangents lack
    "* T", compiled by upLaTeX (a listing's line numbers, its Japanese comments as the
    PDF's garbled text), handed in with the model answer: `differs`, with the program's
    line and the PDF's (without the listing's line number)."""
    without_t = tmp_path / "keyframe_sample.cpp"
    without_t.write_text(MODEL.replace(") * T;", ");"), encoding="utf-8")
    fragment = kfgrade("changes", without_t, "--format", "latex").stdout
    pdf = compile_report(tmp_path, "uplatex", fragment)
    result = check({"report.pdf": pdf}, MODEL, TEMPLATE)
    assert result["status"] == "differs", result
    submitted = "const glm::vec3 m0 = KeyVelocity(keys, seg) * T;"
    assert result["differences"] == [{
        "function": "InterpolatePositionHermite", "submitted_line": submitted,
        "submitted_line_number": MODEL[:MODEL.index(submitted)].count("\n") + 1,
        "quoted_line": "const glm::vec3 m0 = KeyVelocity(keys, seg);", "quoted_page": 1, "file": "report.pdf"}]
