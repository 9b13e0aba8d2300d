"""Moodle's grading worksheet as people save it: re-saved by Excel on Japanese Windows (CP932,
CRLF, no BOM), by European Excel (';'), as UTF-16, or as Moodle wrote it. Each is filled and
written back as Moodle reads it best (UTF-8 with a BOM, the same columns in the same order,
the same separator, the summary saying which separator to choose at upload); a row that
matches no submission is listed; what cannot be read is said, never a crash. (Broken copy
tried: reading only UTF-8 fails the CP932 and UTF-16 cases with UnicodeDecodeError, as the
batch did before.)"""

from __future__ import annotations

import csv
import io

import pytest

from grader.batch.store import StoredResult
from grader.batch.worksheet import fill_worksheet

HEADER = ["Identifier", "Full name", "Email address", "Status", "Grade", "Maximum Grade", "Grade can be changed",
          "Last modified (submission)", "Last modified (grade)", "Feedback comments"]


def result(pid: str, score: float) -> StoredResult:
    parts = [{"id": "hermite", "title": "Hermite", "score": score, "max_score": 100.0, "diagnoses": []}]
    return StoredResult(pid, f"学生 {pid}", f"学生 {pid}_{pid}_assignsubmission_file", "keyframe_sample.cpp", "graded",
                        score, 100.0, (), {"parts": parts, "status": "graded"}, "")


def worksheet_text(separator: str, pids: list[str]) -> str:
    out = io.StringIO()
    w = csv.writer(out, delimiter=separator, lineterminator="\r\n")
    w.writerow(HEADER)
    for pid in pids:
        w.writerow([f"Participant {pid}", f"山田 {pid}", f"s{pid}@example.ac.jp", "提出済み", "", "10,00" if separator == ";"
                    else "10.00", "Yes", "2026年11月30日", "-", ""])
    return out.getvalue()


@pytest.mark.parametrize("name, encoding, separator, bom", [
    ("moodle", "utf-8", ",", b"\xef\xbb\xbf"), ("excel_japanese", "cp932", ",", b""),
    ("excel_european", "utf-8", ";", b""), ("utf16", "utf-16", "\t", b""), ("utf8_no_bom_lf", "utf-8", ",", b"")])
def test_a_worksheet_as_saved_is_filled(name, encoding, separator, bom, tmp_path):
    text = worksheet_text(separator, ["101", "102", "999"])
    if name == "utf8_no_bom_lf":
        text = text.replace("\r\n", "\n")
    source = tmp_path / f"{name}.csv"
    source.write_bytes(bom + text.encode(encoding))
    target = tmp_path / "out.csv"
    notes = fill_worksheet(source, [result("101", 80.0), result("102", 45.5)], target).notes
    raw = target.read_bytes()
    assert raw.startswith(b"\xef\xbb\xbf")
    rows = list(csv.reader(io.StringIO(raw.decode("utf-8-sig")), delimiter=separator))
    assert rows[0] == HEADER
    grades = {row[0]: row[4] for row in rows[1:]}
    assert grades == {"Participant 101": "8.00", "Participant 102": "4.55", "Participant 999": ""}
    assert rows[1][1] == "山田 101" and rows[1][8] == "-", "the rest kept as it was"
    assert any("Participant 999" in n for n in notes), notes
    separator_name = {",": "comma", ";": "semicolon", "\t": "tab"}[separator]
    assert any(f"separator {separator_name}" in n for n in notes), notes


def test_what_is_no_worksheet_is_said_not_a_crash(tmp_path):
    for data, says in ((b"", "empty"), (b"\x81\xff\xfe\x00garbage\xff", "neither"),
                       ("名前,点数\n山田,10\n".encode("cp932"), "not a Moodle grading worksheet")):
        source = tmp_path / "w.csv"
        source.write_bytes(data)
        notes = fill_worksheet(source, [result("101", 80.0)], tmp_path / "out.csv").notes
        assert len(notes) == 1 and says in notes[0] and "not filled" in notes[0], notes


def corpus_comment(grade_json, entry: str, lang: str) -> str:
    """The worksheet comment of a corpus entry graded in ``lang``."""
    from corpus_entries import CORPUS_DIR, CorpusEntry
    from grader.batch.worksheet import feedback_comment

    r = grade_json(CorpusEntry(entry, CORPUS_DIR / f"{entry}.cpp").source(), lang)
    return feedback_comment(StoredResult("101", "x", "x_101_assignsubmission_file", "keyframe_sample.cpp",
                                         r["status"], r["score"], r["max_score"], (), r, ""))


def test_the_feedback_comment_speaks_the_results_language_by_titles(grade_json):
    """What students read in Moodle: the parts and the mistakes by their titles, in the batch's
    language, never 'bezier.no_third' (broken copy tried: the old comment with codes fails)."""
    for lang, words in (("ja", ["ベジェ曲線補間（位置）：制御点に 1/3 がない", "点（", "kfgrade_report.html を見て"]),
                        ("en", ["Bézier position interpolation: Control points lack the 1/3", "kfgrade 75/100"])):
        comment = corpus_comment(grade_json, "bezier_no_third", lang)
        assert all(w in comment for w in words), comment
        assert "bezier.no_third" not in comment and "graded" not in comment


def test_a_compile_errors_comment_says_it_did_not_compile_not_seven_zeros(grade_json):
    """A file that does not compile: its worksheet comment says so, with the line, in the
    batch's language, without a row of parts at 0 (broken copy tried: the graded comment,
    'エルミート補間（位置） 0/25、…', is refused)."""
    for lang, words in (("ja", ["コンパイルできなかった（", "行目）", "kfgrade_report.html"]),
                        ("en", ["did not compile (line ", "kfgrade_report.html"])):
        comment = corpus_comment(grade_json, "compile_error_missing_semicolon", lang)
        assert all(w in comment for w in words), comment
        assert "0/25" not in comment and "Hermite" not in comment and "エルミート" not in comment, comment
