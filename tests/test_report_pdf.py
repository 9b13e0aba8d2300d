"""The report PDF's check: real PDFs, made with fpdf2 in a Japanese font the way a report
of the changed parts looks (prose, listings with line numbers and Japanese comments),
read back by pypdf; and the batch recording the check in results/<id>.json."""

from __future__ import annotations

import html
import io
import json
import zipfile

import pytest
from fpdf import FPDF
from PIL import Image, ImageDraw

from conftest import PROJECT, kfgrade
from corpus_entries import corpus_entries
from grader.batch.report_pdf import check, compare, pdf_text
from grader.batch.store import StoredResult
from grader.batch.summary import summarise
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


def test_full_width_characters_in_a_literal_match_as_the_pdf_folds_them():
    """A literal with a full-width colon and a minus sign: the PDF's text is folded (NFKC, the
    look-alikes undone), and so is the program's (broken copy tried: only the PDF's side
    folded: `differs`, "s：%f" against "s:%f")."""
    program = MODEL.replace("    const float T = keys[seg + 1].time - keys[seg].time;",
                            '    const float T = keys[seg + 1].time - keys[seg].time;\n    std::printf("s：%f −１\\n", s);', 1)
    assert program != MODEL
    result = check({"report.pdf": report(changed_texts(program))}, program, TEMPLATE)
    assert result["status"] == "matches", result


def test_a_pdf_that_quotes_other_code_differs():
    """The student submitted a Hermite with s reversed but the report shows the right one:
    the PDF is not of this program. Broken copy tried: counting any quoted body of the
    function's name as found, it matches."""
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


def line_of(source: str, text: str) -> int:
    """The line (from 1) of ``source`` where ``text`` is."""
    return source[:source.index(text)].count("\n") + 1


TANGENT_M0 = "const glm::vec3 m0 = KeyVelocity(keys, seg) * T;"


@pytest.mark.parametrize("change, submitted, quoted", [
    # the PDF: Hermite's two tangents quoted without "* T", four characters each
    ((") * T;", ");"), TANGENT_M0, "const glm::vec3 m0 = KeyVelocity(keys, seg);"),
    # one operator: s3 - s2 made s3 + s2
    (("(s3 - s2) * m1", "(s3 + s2) * m1"), "(s3 - s2) * m1;", "(s3 + s2) * m1;"),
], ids=["without_times_T", "changed_operator"])
def test_a_pdf_quoting_a_function_a_few_characters_off_differs_and_shows_both_lines(change, submitted, quoted):
    """The submission has Hermite as the model answer writes it; the PDF quotes it with a
    few characters changed. That is other code: `differs`, naming Hermite, with the
    program's line (and its number) and the PDF's line, and the summary says so in the
    batch's language. Broken copy tried: the comparison before this change (bodies 90%
    alike count as the same) calls both PDFs `matches`."""
    quoting = [t.replace(*change) for t in changed_texts(MODEL)]
    assert quoting != changed_texts(MODEL)
    result = check({"report.pdf": report(quoting)}, MODEL, TEMPLATE)
    assert result["status"] == "differs", result
    assert result["functions_differing"] == ["InterpolatePositionHermite"]
    assert result["functions_found"] == ["KeyVelocity", "InterpolatePositionBezier", "InterpolatePositionBSpline",
                                         "InterpolateOrientationSlerp"]
    assert result["differences"] == [{"function": "InterpolatePositionHermite", "submitted_line": submitted,
                                      "submitted_line_number": line_of(MODEL, submitted), "quoted_line": quoted,
                                      "quoted_page": 1, "file": "report.pdf"}]
    stored = StoredResult("12001", "佐藤 健", "x_12001_assignsubmission_file", "keyframe_sample.cpp", "graded", 100,
                          100, (), {"status": "graded", "score": 100, "max_score": 100, "parts": [],
                                    "report_pdf": result}, "")
    number = line_of(MODEL, submitted)
    for lang, words in (("en", [f"line {number} of the program, “{submitted}”, reads “{quoted}” on page 1 of report.pdf",
                                "quotes other code"]),
                        ("ja", [f"プログラムの {number} 行目「{submitted}」が、report.pdf の 1 ページでは「{quoted}」",
                                "提出と異なるコード"])):
        summary = summarise([stored], {}, TEMPLATE, [], lang)
        text, page = summary.text(), summary.html()
        assert "InterpolatePositionHermite" in text and words[0] in text
        assert html.escape(words[0]) in page and words[1] in page


def aes_256(pdf: bytes, user_password: str) -> bytes:
    """The PDF encrypted with AES-256 the way "restrict editing" does it: an owner password,
    and ``user_password`` to open it ("" for none)."""
    from pypdf import PdfReader, PdfWriter

    writer = PdfWriter(clone_from=io.BytesIO(pdf))
    writer.encrypt(user_password=user_password, owner_password="先生だけ-teacher", algorithm="AES-256")
    out = io.BytesIO()
    writer.write(out)
    encrypted = out.getvalue()
    encryption = PdfReader(io.BytesIO(encrypted)).trailer["/Encrypt"]
    assert (encryption["/V"], encryption["/R"], encryption["/CF"]["/StdCF"]["/CFM"]) == (5, 6, "/AESV3")
    return encrypted


def test_an_aes_256_pdf_with_only_an_owner_password_opens_and_matches():
    """Word's and Acrobat's "restrict editing" make an AES-256 PDF with an owner password
    only: it opens without a password, and so it is read (pypdf needs `cryptography` for AES:
    pypdf[crypto]). One with a password to open it is `unreadable`, and says it is locked.
    Broken copy tried: with `cryptography` uninstalled, the first is `unreadable`."""
    restricted = aes_256(report(changed_texts(MODEL)), user_password="")
    result = check({"report.pdf": restricted}, MODEL, TEMPLATE)
    assert result["status"] == "matches", result
    assert len(result["functions_found"]) == 5
    locked = check({"report.pdf": aes_256(report(changed_texts(MODEL)), user_password="yamada")}, MODEL, TEMPLATE)
    assert locked["status"] == "unreadable" and "password" in locked["reason"]


def big_scan(pages: int) -> bytes:
    """A scanned appendix: pages of noise pictures (a photograph compresses no better), far
    larger than a report of text."""
    import random

    rng = random.Random(7)
    pdf = FPDF()
    for _ in range(pages):
        page = Image.frombytes("L", (500, 700), bytes(rng.getrandbits(8) for _ in range(500 * 700)))
        png = io.BytesIO()
        page.save(png, format="PNG")
        pdf.add_page()
        pdf.image(png, x=10, y=10, w=180)
    return bytes(pdf.output())


def test_every_pdf_is_read_and_the_one_holding_the_code_is_named():
    """A small report and a scanned appendix several times its size: the check reads both
    and judges by the report (`file` names it; the appendix is listed as unreadable). Code
    split over two PDFs is found in both. Broken copy tried: judging only the largest PDF
    (as before), the first is `unreadable`."""
    texts = changed_texts(MODEL)
    small, appendix = report(texts), big_scan(2)
    assert len(appendix) > 3 * len(small)
    result = check({"report.pdf": small, "appendix.pdf": appendix}, MODEL, TEMPLATE)
    assert result["status"] == "matches", result
    assert result["file"] == "report.pdf" and result["also_submitted"] == ["appendix.pdf"]
    assert result["pdfs"] == [{"file": "appendix.pdf", "status": "unreadable", "why": "no_text",
                               "reason": "no text in it (a scan or a picture of the pages)"},
                              {"file": "report.pdf", "status": "matches"}]
    split = check({"report.pdf": report(texts[:2]), "listings.pdf": report(texts[2:] + [texts[0]])}, MODEL, TEMPLATE)
    assert split["status"] == "matches" and split["file"] == "listings.pdf", split
    assert [p["status"] for p in split["pdfs"]] == ["incomplete", "incomplete"]
    other = [t.replace(") * T;", ");") for t in texts[:2]]
    both = check({"old.pdf": report(other), "final.pdf": report(texts[2:])}, MODEL, TEMPLATE)
    assert both["status"] == "differs" and both["functions_differing"] == ["InterpolatePositionHermite"]
    assert both["differences"][0]["file"] == "old.pdf" and both["file"] == "final.pdf"


def test_a_submissions_pdfs_share_one_time_bound(monkeypatch):
    """Eight slow PDFs cost one bound, not eight: past CHECK_SECONDS the rest are not read, and
    said so (broken copy tried: a bound for each PDF, every one read)."""
    from grader.batch import report_pdf

    monkeypatch.setattr(report_pdf, "CHECK_SECONDS", 0.0)
    files = {f"part{i}.pdf": report(changed_texts(MODEL)) for i in range(3)}
    result = check(files, MODEL, TEMPLATE)
    assert [p.get("why") for p in result["pdfs"]] == ["no_time"] * 3, result["pdfs"]


def test_listing_and_page_numbers_go_and_code_that_starts_with_a_number_stays():
    """A listing's line numbers and the page numbers around a page break are not code; a
    line of code that starts with a number is (a wrapped expression's second line, in a
    report without line numbers). Broken copy tried: dropping every leading number (as
    before) makes the second `differs`."""
    changed_model = changed_definitions(MODEL, TEMPLATE)
    hermite = changed_texts(MODEL)[1]
    numbered = [f"{i:3d}  {line}" for i, line in enumerate(hermite.splitlines(), 54)]
    pages = ["\n".join(["課題レポート", *numbered[:4], "- 3 -"]), "\n".join(["4", *numbered[4:]])]
    assert compare(changed_model, pages)["functions_found"] == ["InterpolatePositionHermite"]
    wrapped = MODEL.replace("(-2 * s3 + 3 * s2) * keys[seg + 1].pos +\n           (s3 - s2) * m1;",
                            "(s3 - s2) * m1 +\n           2 * keys[seg + 1].pos * (1.5f * s2 - s3);")
    assert wrapped != MODEL
    changed = changed_definitions(wrapped, TEMPLATE)
    plain = "\n".join(d.text for d in changed)
    assert compare(changed, plain)["functions_differing"] == []
    assert compare(changed, plain)["functions_found"] == [d.name for d in changed]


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
        # three PDFs, the report last in the zip: the intake keeps the content of each
        for name, pdf in (("scan1.pdf", scanned()), ("scan2.pdf", scanned()), ("レポート.pdf", report(changed_texts(MODEL)))):
            z.writestr(f"Mai Ito_12003_assignsubmission_file/{name}", pdf)
        z.writestr("Mai Ito_12003_assignsubmission_file/keyframe_sample.cpp", MODEL)
    result = kfgrade("batch", tmp_path / "download.zip", "--out", tmp_path / "out")
    assert result.status == 0, result.stderr
    ids = ("12000", "12001", "12002", "12003")
    checks = {pid: json.loads((tmp_path / "out" / "results" / f"{pid}.json").read_text())["report_pdf"] for pid in ids}
    assert [checks[p]["status"] for p in ids] == ["matches", "differs", "missing", "matches"]
    assert checks["12000"]["file"] == "report.pdf" and checks["12003"]["file"] == "レポート.pdf"
    assert {p["file"]: p["status"] for p in checks["12003"]["pdfs"]} == {
        "scan1.pdf": "unreadable", "scan2.pdf": "unreadable", "レポート.pdf": "matches"}
    summary = (tmp_path / "out" / "summary.html").read_text(encoding="utf-8")
    assert "レポート.pdf" in summary and "InterpolatePositionHermite: line" in summary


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


def test_a_pdf_of_two_million_brackets_is_compared_in_a_moment():
    """An 8 KB PDF whose text is 2,000,000 braces (or parentheses): Pygments' lexer, given the
    whole text, takes 15 s of the child's 30 (and longer on a busy machine); only the parts
    near a changed definition's name are lexed, so this text costs next to nothing (measured:
    2 s with the PDF's reading, against 36 s; broken copy tried: lexing the whole text)."""
    import time

    for line in ("{" * 100, "()" * 50):
        pdf = text_pdf([line] * 20_000)
        assert len(pdf) < 10_000
        start = time.monotonic()
        result = check({"report.pdf": pdf}, MODEL, TEMPLATE)
        assert time.monotonic() - start < 12
        assert result["status"] == "incomplete" and len(result["functions_missing"]) == 5, result


def test_the_summary_says_why_a_pdf_failed_and_what_it_leaves_out():
    """A locked PDF is said to be locked, not "a scan?"; an incomplete report names the
    functions it does not quote; in both languages (broken copy tried: the status word
    alone, as before, names neither)."""
    locked = check({"report.pdf": aes_256(report(changed_texts(MODEL)), user_password="secret")}, MODEL, TEMPLATE)
    partial = check({"report.pdf": report(changed_texts(MODEL)[:2])}, MODEL, TEMPLATE)
    assert (locked["status"], locked["why"], partial["status"]) == ("unreadable", "locked", "incomplete")
    results = [StoredResult(pid, "佐藤 健", f"x_{pid}_assignsubmission_file", "keyframe_sample.cpp", "graded", 100, 100,
                            (), {"status": "graded", "score": 100, "max_score": 100, "parts": [], "report_pdf": pdf}, "")
               for pid, pdf in (("1", locked), ("2", partial))]
    for lang, words in (("en", ["unreadable (a scan?): locked with a password",
                                "not quoted: InterpolatePositionBezier, InterpolatePositionBSpline"]),
                        ("ja", ["読み取れない（スキャン？）：パスワードで保護されている",
                                "載っていない関数：InterpolatePositionBezier, InterpolatePositionBSpline"])):
        page = html.unescape(summarise(results, {}, TEMPLATE, [], lang).html())
        assert all(w in page for w in words), [w for w in words if w not in page]
