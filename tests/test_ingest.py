"""Reading submissions as submitted: encodings, line ends, and refusals."""

from __future__ import annotations

import codecs

import pytest

from conftest import PROJECT
from grader.ingest import Refusal, Submission, decode_source

REFERENCE = (PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8")
# A comment ending in 表 (0x95 0x5C in CP932), then a line the program needs: read as
# bytes, the trailing 0x5C would splice that line into the comment.
SPLICE_TRAP = REFERENCE.replace("    const float s2 = s * s, s3 = s2 * s;\n",
                                "    // エルミート基底の表\n    const float s2 = s * s, s3 = s2 * s;\n", 1)


def test_cp932_trap_really_hides_a_backslash():
    assert SPLICE_TRAP != REFERENCE
    assert b"\x95\\\n" in SPLICE_TRAP.encode("cp932")


@pytest.mark.parametrize("encode", [
    lambda t: t.encode("cp932"),
    lambda t: codecs.BOM_UTF8 + t.encode("utf-8"),
    lambda t: t.replace("\n", "\r\n").encode("cp932"),
    lambda t: t.encode("utf-16"),
], ids=["cp932", "utf8-bom", "cp932-crlf", "utf16"])
def test_awkward_encodings_decode_to_the_same_text(encode):
    decoded = decode_source(encode(SPLICE_TRAP))
    assert isinstance(decoded, Submission)
    # CP932 maps a few characters to look-alikes (the wave dash 〜 comes back as ～).
    same = SPLICE_TRAP.encode("cp932").decode("cp932") if decoded.encoding == "cp932" else SPLICE_TRAP
    assert decoded.text == same


@pytest.mark.slow
def test_cp932_file_grades_like_the_utf8_file(grade_json):
    assert grade_json(SPLICE_TRAP.replace("\n", "\r\n").encode("cp932"))["score"] == 100


@pytest.mark.parametrize("data, words", [
    (b"", "empty"),
    (b"   \n\n", "empty"),
    (b"PK\x03\x04" + b"\0" * 40, "binary"),
    (b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR", "binary"),
    (b"\x7fELF\x02\x01\x01\0" * 10, "binary"),
    (b"int main() {}\n" + b"x" * (2 << 20), "MB"),
    (b"\xff\xfe\xfd garbage \x81\x00", "binary"),
    (b"\xff\xfe" + "漢字ばかり".encode("utf-16-le") * 20, "C++ source"),
])
def test_not_a_source_file_is_refused_with_reason(data, words):
    refusal = decode_source(data)
    assert isinstance(refusal, Refusal)
    assert words in refusal.reason_en and refusal.reason_ja


def test_a_50_mb_file_is_refused_without_being_read_whole(tmp_path):
    from conftest import kfgrade

    path = tmp_path / "keyframe_sample.cpp"
    with open(path, "wb") as f:
        f.write(b"// " + b"x" * 100 + b"\n")
        f.seek(50 << 20)
        f.write(b"\n")
    result = kfgrade("grade", path, "--format", "json")
    assert result.status == 0
    data = result.json()
    assert data["status"] == "rejected" and "50 MB" in data["message"]


def test_rejected_submission_is_a_result(grade_json):
    result = grade_json(b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR")
    assert result["status"] == "rejected" and result["score"] == 0 and len(result["parts"]) == 7
