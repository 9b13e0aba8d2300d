"""The report PDF's check: real PDFs, made with fpdf2 in a Japanese font the way a report
of the changed parts looks (prose, listings with line numbers and Japanese comments),
read back by pypdf; and the batch recording the check in results/<id>.json."""

from __future__ import annotations

import io
import json
import zipfile

import pytest
from fpdf import FPDF
from PIL import Image, ImageDraw

from conftest import PROJECT, kfgrade
from corpus_entries import corpus_entries
from grader.batch.report_pdf import check, compare, pdf_text
from grader.changes import changed_definitions, definitions

FONT = "/usr/share/fonts/opentype/ipafont-gothic/ipag.ttf"  # fonts-ipafont-gothic, from ci/setup.sh
TEMPLATE = (PROJECT / "student_template" / "keyframe_sample.cpp").read_text(encoding="utf-8")
MODEL = (PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8")
ENTRIES = {e.name: e for e in corpus_entries()}


def report(listings: list[str], prose: str = "変更箇所のみを抜き出したレポート。") -> bytes:
    """A report PDF: a title, prose, and each listing numbered line by line, as jlisting's
    `numbers=left` prints it, with a Japanese comment on top."""
    pdf = FPDF()
    pdf.add_page()
    pdf.add_font("ipag", fname=FONT)
    pdf.set_font("ipag", size=14)
    pdf.cell(0, 10, "キーフレームアニメーション 課題レポート", new_x="LMARGIN", new_y="NEXT")
    pdf.set_font("ipag", size=10)
    pdf.multi_cell(0, 5, prose, new_x="LMARGIN", new_y="NEXT")
    pdf.set_font("ipag", size=8)
    for listing in listings:
        numbered = "\n".join(f"{i:3d}  {line}" for i, line in enumerate(("// 変更した関数" + "\n" + listing)
                                                                       .splitlines(), 1))
        pdf.multi_cell(0, 3.6, numbered, new_x="LMARGIN", new_y="NEXT")
        pdf.ln(3)
    return bytes(pdf.output())


def scanned() -> bytes:
    """A PDF of a picture of a page: what a scanner or a phone camera makes."""
    page = Image.new("RGB", (600, 800), "white")
    ImageDraw.Draw(page).text((40, 40), "glm::vec3 InterpolatePositionHermite(...)", fill="black")
    png = io.BytesIO()
    page.save(png, format="PNG")
    pdf = FPDF()
    pdf.add_page()
    pdf.image(png, x=10, y=10, w=180)
    return bytes(pdf.output())


def changed_texts(source: str) -> list[str]:
    return [d.text for d in changed_definitions(source, TEMPLATE)]


def test_the_changed_definitions_are_the_four_tasks_and_their_helper():
    """The model answer changes the four report tasks and adds a tangent helper; the
    template changes nothing; a changed Idle is listed too, and a comment alone is no change."""
    assert [d.name for d in changed_definitions(MODEL, TEMPLATE)] == [
        "KeyVelocity", "InterpolatePositionHermite", "InterpolatePositionBezier", "InterpolatePositionBSpline",
        "InterpolateOrientationSlerp"]
    assert changed_definitions(TEMPLATE, TEMPLATE) == []
    idle = next(d for d in definitions(TEMPLATE) if d.name == "Idle")
    commented = TEMPLATE.replace(idle.text, "// 自分のメモ\n" + idle.text.replace("{", "{ /* 説明 */", 1), 1)
    assert changed_definitions(commented, TEMPLATE) == []
    changed_idle = TEMPLATE.replace(idle.text, idle.text.replace("{", "{ glutPostRedisplay();", 1), 1)
    assert [d.name for d in changed_definitions(changed_idle, TEMPLATE)] == ["Idle"]


def test_a_pdf_that_quotes_the_submitted_functions_matches():
    result = check({"report.pdf": report(changed_texts(MODEL))}, MODEL, TEMPLATE)
    assert result["status"] == "matches", result
    assert len(result["functions_found"]) == 5 and result["functions_missing"] == []


def test_a_pdf_that_quotes_other_code_differs():
    """The student submitted a Hermite with s reversed but the report shows the right one:
    the PDF is not of this program. Broken copy tried: with SAME_CODE at 0.5, it matches."""
    mistaken = ENTRIES["hermite_reversed_s"].source()
    result = check({"report.pdf": report(changed_texts(MODEL))}, mistaken, TEMPLATE)
    assert result["status"] == "differs", result
    assert result["functions_differing"] == ["InterpolatePositionHermite"]


def test_a_pdf_that_quotes_part_of_the_changes_is_incomplete():
    texts = changed_texts(MODEL)
    result = check({"レポート.pdf": report(texts[:2])}, MODEL, TEMPLATE)
    assert result["status"] == "incomplete"
    assert result["functions_found"] == ["KeyVelocity", "InterpolatePositionHermite"]
    assert result["functions_missing"] == ["InterpolatePositionBezier", "InterpolatePositionBSpline",
                                           "InterpolateOrientationSlerp"]


def test_a_scan_a_damaged_file_and_no_pdf():
    assert check({"scan.pdf": scanned()}, MODEL, TEMPLATE)["status"] == "unreadable"
    assert "scan" in check({"scan.pdf": scanned()}, MODEL, TEMPLATE)["reason"]
    assert check({"broken.pdf": b"%PDF-1.4 not really"}, MODEL, TEMPLATE)["status"] == "unreadable"
    assert check({"keyframe_sample.cpp": MODEL.encode()}, MODEL, TEMPLATE) == {"status": "missing"}
    assert check({"report.pdf": report(["int x = 1;"])}, None, TEMPLATE)["status"] == "not_compared"


def test_the_text_is_read_with_its_japanese_and_a_hostile_pdf_costs_its_child_only():
    text = pdf_text(report(["int x = 1; // 日本語のコメント"]))
    assert "キーフレームアニメーション" in text and "日本語のコメント" in text
    # a page stream that inflates to 1 GiB of zeros: the child's memory limit ends it
    import zlib

    bomb = zlib.compress(bytes(64 << 20), 9) * 16
    pdf = (b"%PDF-1.4\n1 0 obj<</Type/Catalog/Pages 2 0 R>>endobj\n2 0 obj<</Type/Pages/Kids[3 0 R]/Count 1>>endobj\n"
           b"3 0 obj<</Type/Page/Parent 2 0 R/Contents 4 0 R/MediaBox[0 0 612 792]>>endobj\n"
           b"4 0 obj<</Length " + str(len(bomb)).encode() + b"/Filter/FlateDecode>>stream\n" + bomb +
           b"\nendstream endobj\ntrailer<</Root 1 0 R>>\n%%EOF\n")
    assert check({"bomb.pdf": pdf}, MODEL, TEMPLATE)["status"] == "unreadable"


def test_a_listing_as_a_typesetter_prints_it_still_matches():
    """listings prints '*' as U+2217 and '-' as U+2212, and curly quotes; NFKC folds full-width."""
    texts = changed_texts(MODEL)
    typeset = [t.replace("*", "\u2217").replace("-", "\u2212") for t in texts]
    assert compare(changed_definitions(MODEL, TEMPLATE), "\n".join(typeset))["functions_differing"] == []


@pytest.mark.slow
def test_the_batch_records_the_check_for_each_participant(tmp_path):
    mistaken = ENTRIES["hermite_reversed_s"].source()
    with zipfile.ZipFile(tmp_path / "download.zip", "w") as z:
        z.writestr("Taro Yamada_12000_assignsubmission_file/keyframe_sample.cpp", MODEL)
        z.writestr("Taro Yamada_12000_assignsubmission_file/report.pdf", report(changed_texts(MODEL)))
        z.writestr("Ken Sato_12001_assignsubmission_file/keyframe_sample.cpp", mistaken)
        z.writestr("Ken Sato_12001_assignsubmission_file/report.pdf", report(changed_texts(MODEL)))
        z.writestr("Aiko Suzuki_12002_assignsubmission_file/keyframe_sample.cpp", MODEL)
    result = kfgrade("batch", tmp_path / "download.zip", "--out", tmp_path / "out")
    assert result.status == 0, result.stderr
    checks = {pid: json.loads((tmp_path / "out" / "results" / f"{pid}.json").read_text())["report_pdf"]
              for pid in ("12000", "12001", "12002")}
    assert [checks[p]["status"] for p in ("12000", "12001", "12002")] == ["matches", "differs", "missing"]
    assert checks["12000"]["file"] == "report.pdf"


def text_pdf(lines: list[str]) -> bytes:
    """A PDF of one page whose text is ``lines`` (ASCII; parentheses only in pairs, no backslash), made by hand."""
    import zlib

    content = zlib.compress(b"BT /F1 8 Tf 10 780 Td " + b"".join(
        b"(" + line.encode() + b") Tj 0 -9 Td " for line in lines) + b"ET", 9)
    objects = [b"<</Type/Catalog/Pages 2 0 R>>", b"<</Type/Pages/Kids[3 0 R]/Count 1>>",
               b"<</Type/Page/Parent 2 0 R/Contents 4 0 R/MediaBox[0 0 612 792]/Resources<</Font<</F1 5 0 R>>>>>>",
               b"<</Length " + str(len(content)).encode() + b"/Filter/FlateDecode>>stream\n" + content + b"\nendstream",
               b"<</Type/Font/Subtype/Type1/BaseFont/Helvetica>>"]
    pdf, offsets = bytearray(b"%PDF-1.4\n"), []
    for i, body in enumerate(objects, 1):
        offsets.append(len(pdf))
        pdf += f"{i} 0 obj".encode() + body + b"endobj\n"
    xref = len(pdf)
    pdf += f"xref\n0 {len(objects) + 1}\n0000000000 65535 f \n".encode()
    pdf += b"".join(f"{o:010d} 00000 n \n".encode() for o in offsets)
    pdf += f"trailer<</Size {len(objects) + 1}/Root 1 0 R>>\nstartxref\n{xref}\n%%EOF\n".encode()
    return bytes(pdf)


def stalling_pdf(repeats: int) -> bytes:
    """A PDF of a few hundred bytes whose text opens the same function ``repeats`` times and
    never closes it: compared naively, every opening's body runs to the end of the text."""
    return text_pdf(["glm::vec3 InterpolatePositionHermite(const std::vector<Keyframe>& keys, int seg, float s) {"]
                    * repeats)


@pytest.mark.slow
def test_a_pdf_made_to_stall_the_comparison_costs_a_moment(tmp_path):
    """The issue's 806-byte PDF, with 2,000 unclosed openings: the batch finishes in under a
    minute (broken copy: the comparison before its bounds took 6 s at 200 openings, growing
    faster than the square, and ran in the batch's own worker, without a limit)."""
    import time

    stall = stalling_pdf(2000)
    assert len(stall) < 2000
    assert pdf_text(stall).count("InterpolatePositionHermite(") == 2000
    with zipfile.ZipFile(tmp_path / "download.zip", "w") as z:
        z.writestr("Taro Yamada_12000_assignsubmission_file/keyframe_sample.cpp", MODEL)
        z.writestr("Taro Yamada_12000_assignsubmission_file/report.pdf", stall)
    start = time.monotonic()
    result = kfgrade("batch", tmp_path / "download.zip", "--out", tmp_path / "out")
    assert time.monotonic() - start < 60
    assert result.status == 0, result.stderr
    checked = json.loads((tmp_path / "out" / "results" / "12000.json").read_text())["report_pdf"]
    assert checked["status"] == "differs" and checked["functions_differing"] == ["InterpolatePositionHermite"]


def test_a_huge_function_quoted_shuffled_is_compared_within_the_childs_time():
    """The review's PDF: a 4,000-line function of the program, quoted 16 times with its lines
    shuffled. difflib's alignment of each quote ran the child out of its 30 s, and the check
    said "damaged, or locked"; now each alignment has a deadline and the quote is told as
    other code (broken copy tried: with difflib's SequenceMatcher, "unreadable")."""
    import random

    body = [f"    total += {i} * table[{i % 97}];" for i in range(4000)]
    big = "int Huge(const int* table) {\n    int total = 0;\n" + "\n".join(body) + "\n    return total;\n}\n"
    source = MODEL + "\n" + big
    rng = random.Random(4)
    quoted = []
    for _ in range(16):
        shuffled = body[:]
        rng.shuffle(shuffled)
        quoted += ["int Huge(const int* table) {", "    int total = 0;", *shuffled, "    return total;", "}"]
    result = check({"report.pdf": text_pdf(quoted)}, source, TEMPLATE)
    assert result["status"] == "differs" and "Huge" in result["functions_differing"], result
