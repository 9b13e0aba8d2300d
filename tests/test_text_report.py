"""The terminal report: every line fits the terminal by display width (a CJK character
takes two columns), in both languages, whatever the grading ended as; no word or character
is lost to the wrapping; statuses and diagnoses are shown by title, the code beside it.
(Broken copies tried: width() counting characters lets Japanese lines run to 150
columns; wrap() without the hard break leaves an 85-character path on one line.)"""

from __future__ import annotations

import pytest

from conftest import PROJECT, kfgrade
from grader.reporters.wrapping import width, wrap

HOLDOUT = PROJECT / "tests" / "holdout"
CASES = {
    "three mistakes": HOLDOUT / "bom_crlf_three_mistakes.cpp",
    "printf debugging": HOLDOUT / "cp932_printf_debugging.cpp",
    "compile error": PROJECT / "tests" / "corpus" / "compile_error_missing_semicolon.cpp",
}


def test_wrapping_keeps_every_character_and_fits():
    text = ("最後の区間で、Bスプラインが最後のキーの先を読んでいます。" * 4 + " /a/very/long/path/" + "x" * 85
            + " and then some English words that go on.")
    for columns in (20, 40, 80):
        lines = wrap(text, columns, "  ")
        assert all(width(line) <= columns for line in lines), lines
        assert "".join(line[2:] for line in lines).replace(" ", "") == text.replace(" ", "")
    assert width("エルミート") == 10 and width("abc") == 3


def test_japanese_breaks_between_phrases_not_inside_words():
    lines = wrap("キーの四元数の内積が負の区間だけが誤りです。そこでの処理を確認してください。", 30)
    assert len(lines) > 1 and not any(line.startswith(("。", "、", "）")) for line in lines), lines
    assert not any(line.endswith(("（", "「")) for line in lines), lines


@pytest.mark.parametrize("lang", ["en", "ja"])
@pytest.mark.parametrize("case", list(CASES))
def test_the_report_fits_80_columns(case, lang, tmp_path, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")
    source = CASES[case]
    if case == "compile error":
        from corpus_entries import CorpusEntry
        (tmp_path / "keyframe_sample.cpp").write_text(CorpusEntry(case, source).source(), encoding="utf-8")
        source = tmp_path / "keyframe_sample.cpp"
    result = kfgrade("grade", source, "--lang", lang)
    lines = result.stdout.splitlines()
    assert len(lines) > 5 and max(width(line) for line in lines) <= 80, max(lines, key=width)


def test_titles_not_codes_and_no_english_status_in_japanese(monkeypatch):
    monkeypatch.setenv("COLUMNS", "100")
    out = kfgrade("grade", CASES["three mistakes"], "--lang", "ja").stdout
    assert "採点済み" in out and "graded" not in out
    assert "* ベジェ曲線補間（位置）：制御点に 1/3 がない  [bezier.no_third]" in out
    assert "模型" not in out and "モデル" in out
    out = kfgrade("grade", CASES["three mistakes"], "--lang", "en").stdout
    assert "* Bézier position interpolation: Control points lack the 1/3  [bezier.no_third]" in out


def test_a_wider_terminal_is_used():
    lines = wrap("word " * 60, 120)
    assert max(width(line) for line in lines) > 100


def test_html_headings_break_only_between_phrases():
    from grader.reporters.wrapping import phrases_html

    text = "ベジェ曲線補間（位置）：制御点に 1/3 がない <b>"
    marked = phrases_html(text)
    assert "<wbr>" in marked and "&lt;b&gt;" in marked
    assert marked.replace("<wbr>", "") == text.replace("<b>", "&lt;b&gt;")
    assert "補<wbr>間" not in marked and "制御<wbr>点" not in marked
