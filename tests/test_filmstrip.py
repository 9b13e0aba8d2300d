"""The filmstrip: real OSMesa pictures of the drawn model, the submission's and the reference's."""

from __future__ import annotations

import struct
import zlib

from conftest import PROJECT
from corpus_entries import corpus_entries
from grader.pipeline import grade_submission


def decode_png(png: bytes):
    """(width, height, RGB rows) of the PNGs filmstrip.ppm_to_png writes."""
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    width, height = struct.unpack(">II", png[16:24])
    idat = png[png.index(b"IDAT") + 4: png.index(b"IEND") - 8]
    raw = zlib.decompress(idat)
    stride = 1 + 3 * width
    return width, height, [raw[y * stride + 1:(y + 1) * stride] for y in range(height)]


def model_pixels(png: bytes) -> int:
    """Pixels of the model's saturated face colours."""
    _, _, rows = decode_png(png)
    return sum(1 for row in rows for i in range(0, len(row), 3)
               if max(row[i:i + 3]) - min(row[i:i + 3]) > 80)


def test_filmstrip_shows_the_model_and_tells_a_transposed_drawing(assignment, toolchain, sandbox):
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    good = grade_submission(reference, assignment=assignment, toolchain=toolchain, sandbox=sandbox, pictures=True)
    assert len(good.filmstrip) == 4
    for _, mine, theirs in good.filmstrip:
        assert model_pixels(mine) > 5 and mine == theirs  # the same drawing, pixel for pixel
    wrong = next(e for e in corpus_entries() if e.name == "playback_transposed").source().encode()
    bad = grade_submission(wrong, assignment=assignment, toolchain=toolchain, sandbox=sandbox, pictures=True)
    assert any(mine != theirs for _, mine, theirs in bad.filmstrip)
