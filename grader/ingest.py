"""Reading a submission as submitted: any encoding, any line ends, or a clear refusal."""

from __future__ import annotations

import codecs
import os
from dataclasses import dataclass

MAX_SOURCE_BYTES = 1 << 20


@dataclass(frozen=True)
class Submission:
    """A source file decoded to text with LF line ends."""

    text: str
    encoding: str


@dataclass(frozen=True)
class Refusal:
    """Why a file is not gradable, in English and Japanese."""

    reason_en: str
    reason_ja: str


def read_source_file(path) -> tuple[bytes, int]:
    """A submitted file's first MAX_SOURCE_BYTES + 1 bytes (enough to judge it: a huge upload
    is refused unread) and its real size, for decode_source."""
    with open(path, "rb") as f:
        return f.read(MAX_SOURCE_BYTES + 1), os.fstat(f.fileno()).st_size


def _looks_binary(data: bytes) -> bool:
    return b"\0" in data or sum(b < 9 or 13 < b < 32 for b in data[:4096]) > 8


def decode_source(data: bytes, size: int | None = None) -> Submission | Refusal:
    """The text of a C++ source file, or why it is not one.

    ``size`` is the file's real size when ``data`` is only its start (a reader
    need not read a 5 GB upload to refuse it: MAX_SOURCE_BYTES + 1 are enough).
    """
    size = len(data) if size is None else size
    if size > MAX_SOURCE_BYTES:
        return Refusal(f"the file is {size / (1 << 20):.0f} MB; a keyframe_sample.cpp is a few kB of C++ source.",
                       f"ファイルが {size / (1 << 20):.0f} MB あります。keyframe_sample.cpp は数 kB の C++ ソースです。")
    if not data.strip():
        return Refusal("the file is empty; expected the C++ source keyframe_sample.cpp.",
                       "ファイルが空です。C++ のソース keyframe_sample.cpp を提出してください。")
    for encoding, bom in (("utf-8", codecs.BOM_UTF8), ("utf-16", codecs.BOM_UTF16_LE), ("utf-16", codecs.BOM_UTF16_BE)):
        if data.startswith(bom):
            try:
                return _normalised(data.decode(encoding).lstrip("\ufeff"), encoding)
            except UnicodeDecodeError:
                break
    if data.startswith(b"PK\x03\x04") or _looks_binary(data):
        return Refusal("this is a binary file (an archive, an image or a program?), not the C++ source keyframe_sample.cpp.",
                       "バイナリファイル（圧縮ファイル・画像・実行ファイルなど）です。C++ のソース keyframe_sample.cpp を提出してください。")
    for encoding in ("utf-8", "cp932"):
        try:
            return _normalised(data.decode(encoding), encoding)
        except UnicodeDecodeError:
            continue
    return Refusal("the file is neither UTF-8 nor Shift_JIS (CP932) text.",
                   "ファイルが UTF-8 でも Shift_JIS（CP932）でもありません。")


def _normalised(text: str, encoding: str) -> Submission | Refusal:
    # C++ is mostly ASCII even with Japanese comments; a "text" that is not is a
    # binary file that happened to decode (e.g. after a UTF-16 byte-order mark).
    if sum(c.isascii() for c in text) < 0.5 * len(text):
        return Refusal("this does not look like C++ source text (it may be a binary file).",
                       "C++ のソースコードではないようです（バイナリファイルの可能性があります）。")
    return Submission(text.replace("\r\n", "\n").replace("\r", "\n"), encoding)
