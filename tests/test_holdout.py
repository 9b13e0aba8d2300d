"""Whole programs written the way students write them (tests/holdout), not the model answer
with a function replaced as in the corpus: other styles and names, Visual Studio's headers
and _tmain, CP932 / UTF-16 / BOM and CRLF, helper functions, changed user interfaces (text
overlays, curves drawn, extra keys, pause), printf and cout debugging, their own keyframes.
Each NAME.cpp has NAME.expected.json beside it, with the encoding the file is in (so that an
editor re-saving it as UTF-8 cannot quietly make the test easier)."""

from __future__ import annotations

import codecs
import json
from pathlib import Path

import pytest

from corpus_entries import summary

HOLDOUT_DIR = Path(__file__).parent / "holdout"
FILES = sorted(HOLDOUT_DIR.glob("*.cpp"))


def expectation(path: Path) -> dict:
    return json.loads(path.with_suffix(".expected.json").read_text(encoding="utf-8"))


def test_there_are_correct_and_wrong_programs():
    scores = [expectation(p)["result"]["score"] for p in FILES]
    assert len(FILES) >= 4 and 100.0 in scores and min(scores) < 100.0


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_the_file_is_in_its_encoding(path):
    data, want = path.read_bytes(), expectation(path)
    encoding, crlf = want["encoding"], want["crlf"]
    if encoding == "utf-16":
        assert data[:2] in (codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)
    elif encoding == "utf-8-sig":
        assert data.startswith(codecs.BOM_UTF8)
    text = data.decode(encoding)
    assert any(ord(c) > 0x3000 for c in text), "a Japanese comment or string"
    if encoding == "cp932":
        with pytest.raises(UnicodeDecodeError):
            data.decode("utf-8")
    assert ("\r\n" in text) == crlf


@pytest.mark.slow
@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_the_program_grades_as_expected(path, grade_json, update_goldens):
    got = summary(grade_json(path.read_bytes()))
    want = expectation(path)
    if update_goldens:
        want["result"] = got
        path.with_suffix(".expected.json").write_text(json.dumps(want, indent=1, ensure_ascii=False) + "\n",
                                                      encoding="utf-8")
    assert got == want["result"]
