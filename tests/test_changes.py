"""`kfgrade changes`: what a student changed against the template, as listings for the
report; the LaTeX compiled into a report with Debian's upLaTeX and LuaLaTeX, and the PDF
read back by the report PDF's own check and by pdftotext, line by line."""

from __future__ import annotations

import re
import shutil
import subprocess
import unicodedata

import pytest

from conftest import PROJECT, kfgrade
from grader.batch.report_pdf import check, pdf_text
from grader.changes import changes, definitions
from grader.reporters.listing_tex import MISREAD

TEMPLATE_FILE = PROJECT / "student_template" / "keyframe_sample.cpp"
TEMPLATE = TEMPLATE_FILE.read_text(encoding="utf-8")
MODEL_FILE = PROJECT / "reference" / "keyframe_sample.cpp"
MODEL = MODEL_FILE.read_text(encoding="utf-8")
TASKS = ["InterpolatePositionHermite", "InterpolatePositionBezier", "InterpolatePositionBSpline",
         "InterpolateOrientationSlerp"]


TASK1_COMMENT = "// Task 1 / 課題1: Hermite interpolation with tangents m0 = v_i T, m1 = v_{i+1} T."
# Comments as Japanese students write them: what the issue saw misplaced under upLaTeX
# (`(-180°, 180°]` as `° (-180, ° 180]`, the `s` of `u = 1 - s（` after 係数は, `~` and `^`
# next to Japanese), every character that is drawn but read back as another (MISREAD),
# and what LaTeX or listings would take for their own.
TYPED_COMMENTS = [
    "    // ヨー角の差は (-180°, 180°] に収める（±180° をまたぐとき近い方）",
    "    //   m0 = v_i T,    m1 = v_{i+1} T   (aligned as in the template's TODO)",
    "    // ~q0 は q0 の共役、s^3 は s の3乗、約~0.5、2^n 個、x~y と x^y",
    "    /* 範囲外 ~ ^ のブロックコメント、１～４番、“引用”、Łódź と Ðð、ﾊﾝｶｸ ｶﾅ",
    "       -- '' `` << >> ,, !` ?` | \" \\ { } $ & # _ % \\end{lstlisting} */",
    "    // 読み違えられる文字: " + "".join(map(chr, sorted(MISREAD))),
]
TYPED_CODE = "    int bits = 1 << 2, shifted = bits >> 1; bits--; shifted -= --bits;"  # what T1 would join
ISSUE_LINE = "    const float u = 1 - s;  // u = 1 - s（「１－ｓ」）、係数は 3*s*u^2"  # in the Bezier task
TYPED_STRING = 'static const char* kNote = "\\end{lstlisting} ``` % _ ~ ^ 補間：「１－ｓ」";'


def with_changed_idle() -> str:
    idle = next(d for d in definitions(TEMPLATE) if d.name == "Idle")
    return TEMPLATE.replace(idle.text, idle.text.replace("{", "{\n    glutPostRedisplay();  // 追加", 1), 1)


def with_helper_between_comment_and_function(own_comment: bool = True) -> str:
    """The model answer with its tangent helper moved in between task 1's comment (the
    template's) and the task's signature: KeyVelocity now stands right below that comment."""
    helper = next(d for d in definitions(MODEL) if d.name == "KeyVelocity")
    moved = helper.text if own_comment else helper.text[helper.text.index("static"):]
    return MODEL.replace(helper.text + "\n\n", "", 1).replace(TASK1_COMMENT + "\n", f"{TASK1_COMMENT}\n{moved}\n\n", 1)


def with_japanese_comments() -> str:
    """The helper moved as above, TYPED_COMMENTS in the Hermite task, a Japanese comment on
    the Bezier task's `u = 1 - s` (the issue's line) and TYPED_STRING as a global."""
    source = with_helper_between_comment_and_function()
    hermite_body = "glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {\n"
    source = source.replace(hermite_body, hermite_body + "\n".join(TYPED_COMMENTS + [TYPED_CODE]) + "\n", 1)
    source = source.replace("    const float u = 1 - s;\n", ISSUE_LINE + "\n", 1)
    return source.replace("#include <cstdio>\n", "#include <cstdio>\n" + TYPED_STRING + "\n", 1)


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
    assert "での速度（内側は中心差分、両端は片側差分）。" in out.stdout and "\r" not in out.stdout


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


@pytest.mark.parametrize("own_comment", [True, False])
def test_a_helper_put_between_a_functions_comment_and_its_signature_does_not_take_the_comment(own_comment, tmp_path):
    source = with_helper_between_comment_and_function(own_comment)
    found = {c.definition.name: c.definition for c in changes(source, TEMPLATE)}
    helper, hermite = found["KeyVelocity"], found["InterpolatePositionHermite"]
    assert TASK1_COMMENT not in helper.text
    assert helper.text.startswith("// Velocity at key i" if own_comment else "static glm::vec3 KeyVelocity(")
    assert source.split("\n")[helper.line - 1] == helper.text.split("\n")[0]
    assert hermite.comment == TASK1_COMMENT and source.split("\n")[hermite.comment_line - 1] == TASK1_COMMENT
    assert hermite.text.startswith("glm::vec3 InterpolatePositionHermite(")
    path = tmp_path / "keyframe_sample.cpp"
    path.write_text(source, encoding="utf-8")
    for fmt in ("text", "markdown"):
        out = kfgrade("changes", path, "--format", fmt, "--lang", "en").stdout
        assert out.count(TASK1_COMMENT) == 1, out
        helper_at, task_at = out.index("KeyVelocity (added"), out.index("InterpolatePositionHermite (changed")
        assert helper_at < task_at < out.index(TASK1_COMMENT)
    # where the template's comment stays right above its function, it is that function's as before
    model = {c.definition.name: c.definition for c in changes(MODEL, TEMPLATE)}
    assert model["InterpolatePositionHermite"].text.startswith(TASK1_COMMENT + "\n")
    assert not model["InterpolatePositionHermite"].comment


def squeezed(text: str) -> str:
    """Text without whitespace, what pdftotext may add or drop between words, and composed
    (NFC: OT1 makes ó of o and an accent, which reads back as o and U+0301, the same text)."""
    return unicodedata.normalize("NFC", re.sub(r"\s", "", text))


def pdftotext(pdf: bytes, tmp_path) -> str:
    """The PDF's text as poppler's pdftotext reads it, its lines as laid out (a listing's
    line numbers on their lines)."""
    assert shutil.which("pdftotext"), "pdftotext is missing: run ci/setup.sh (poppler-utils)"
    (tmp_path / "read.pdf").write_bytes(pdf)
    done = subprocess.run(["pdftotext", "-layout", "-enc", "UTF-8", "read.pdf", "-"], cwd=tmp_path,
                          capture_output=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return done.stdout.decode("utf-8")


def compile_report(tmp_path, engine: str, fragment: str, packages: str = "") -> bytes:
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
        preamble + "\n" + packages + "\\usepackage{listings}\n\\begin{document}\n\\section{変更箇所}\n"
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


@pytest.mark.parametrize("engine, packages", [("uplatex", ""), ("lualatex", ""),
                                              ("uplatex", "\\usepackage[T1]{fontenc}\\usepackage{lmodern}\n")])
def test_every_line_of_the_listings_comes_out_of_the_pdf_as_typed_japanese_comments_included(engine, packages,
                                                                                            tmp_path):
    """Each line of each listing, comments, literals and code, is in pdftotext's reading of
    the report under its own line number, as typed but for whitespace; the helper put
    between task 1's comment and its function leaves the comment to the function. Also in
    a report in T1 (fonts that make – of --), as many students' templates are."""
    source = with_japanese_comments()
    path = tmp_path / "keyframe_sample.cpp"
    path.write_text(source, encoding="utf-8")
    fragment = kfgrade("changes", path, "--format", "latex").stdout
    laid_out = pdftotext(compile_report(tmp_path, engine, fragment, packages), tmp_path)
    assert "m0 = v_i T,    m1 = v_{i+1} T   (aligned" in laid_out  # runs of spaces keep their width
    typed = squeezed(laid_out)
    found = [c.definition for c in changes(source, TEMPLATE)]
    assert [d.name for d in found] == ["kNote", "KeyVelocity"] + TASKS
    for d in found:
        for number, line in enumerate(d.text.split("\n"), start=d.line):
            assert squeezed(f"{number} {line}") in typed, f"line {number} is not as typed: {line}"
    for line in TYPED_COMMENTS + [TYPED_STRING, ISSUE_LINE]:
        assert squeezed(line) in typed, line
    # task 1's comment is in the Hermite listing, once, with its own line number, before the signature
    number = source.split("\n").index(TASK1_COMMENT) + 1
    comment_at = typed.index(squeezed(f"{number} {TASK1_COMMENT}"))
    signature = next(d for d in found if d.name == "InterpolatePositionHermite").text.split("\n")[0]
    assert typed.count(squeezed(TASK1_COMMENT)) == 1
    assert typed.index("InterpolatePositionHermite（変更") < comment_at < typed.index(squeezed(signature))
