"""The filmstrip: real OSMesa pictures of the drawn model, the submission's and the reference's."""

from __future__ import annotations

import os
import struct
import tracemalloc
import zlib

import pytest

from conftest import PROJECT
from corpus_entries import CORPUS_DIR, corpus_entries
from cpp_source import replace_functions
from grader.pipeline import grade_submission


def decode_png(png: bytes):
    """(width, height, RGB rows) of the PNGs filmstrip.rgb_to_png writes."""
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


def test_nothing_to_film_when_nothing_went_wrong(assignment, toolchain, sandbox):
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    good = grade_submission(reference, assignment=assignment, toolchain=toolchain, sandbox=sandbox, pictures=True)
    assert good.filmstrip == () and good.filmed == ()


@pytest.mark.parametrize("name, filmed", [("slerp_long_path", ("linear", "slerp")),
                                          ("hermite_unscaled_tangents", ("hermite", "euler")),
                                          ("playback_transposed", ("linear", "euler"))])
def test_the_filmstrip_plays_the_method_that_went_wrong(assignment, toolchain, sandbox, tmp_path, name, filmed):
    """The program is driven to the method that lost points with its own keyboard callback, as a
    student presses the keys, and so is the reference, at the moments that method differs most:
    a slerp mistake is filmed playing slerp, a Hermite one playing Hermite (broken copies tried:
    the harness pressing '1' and 'e' whatever it is asked films the given methods, alike in
    both rows, and fails "the mistake shows"; frames spread over the first graded scenario,
    as before, miss slerp's long turn at 3.75 s and fail it too)."""
    from grader.filmstrip import film_scenario, frames_where_they_differ, method_keys, reference_pictures

    wrong = next(e for e in corpus_entries() if e.name == name).source().encode()
    bad = grade_submission(wrong, assignment=assignment, toolchain=toolchain, sandbox=sandbox, pictures=True)
    assert bad.filmed == filmed
    assert len(bad.filmstrip) == 4 and all(model_pixels(mine) > 5 for _, mine, _ in bad.filmstrip)
    assert any(mine != theirs for _, mine, theirs in bad.filmstrip), "the mistake shows in the drawing"
    scenario = film_scenario(assignment.part("playback").playback_scenarios[0].keys)
    frames = frames_where_they_differ(scenario, bad.motion, filmed)
    assert [t for t, _, _ in bad.filmstrip] == [scenario.expected_times()[f] for f in frames]
    theirs = [b for _, _, b in bad.filmstrip]
    given = reference_pictures(toolchain, scenario, frames, tmp_path / "given")
    assert theirs == reference_pictures(toolchain, scenario, frames, tmp_path / "asked", method_keys(filmed))
    if filmed != ("linear", "euler"):
        assert theirs != given, "the reference row plays the method asked for, not the given ones"


def test_a_lying_picture_header_costs_nothing_it_claims(assignment, toolchain, sandbox):
    """A header claiming 1 x 20,000,000 pixels once cost 14 s and 900 MiB, linear in the claim.
    Now the pictures channel is bounded by what was asked and each header is checked before
    its bytes are taken (broken copy tried: a Channel.read without the size check, and
    headers parsed for their numbers, allocate the claim and fail this test)."""
    from corpus_entries import HOSTILE_DIR
    from grader.channels import Channel, ChannelOverflow
    from grader.run import PICTURE_SIZE, parse_pictures, picture_bound

    lie = b"snapshot 3 1 20000000\n" + bytes(64)
    assert parse_pictures(lie, (3,)) == {}
    truthful = f"snapshot 3 {PICTURE_SIZE[0]} {PICTURE_SIZE[1]}\n".encode() + bytes(PICTURE_SIZE[0] * PICTURE_SIZE[1] * 3)
    assert list(parse_pictures(truthful, (3,))) == [3]
    channel = Channel(picture_bound(1))
    os.truncate(channel.fd, 20_000_000 * 3)  # a sparse file as big as the claim: nothing is read of it
    tracemalloc.start()
    try:
        with pytest.raises(ChannelOverflow):
            channel.read()
        entry = next(e for e in corpus_entries(HOSTILE_DIR) if e.name == "run_lying_picture_header")
        # with a slerp mistake, so that the filmstrip is drawn (nothing is filmed of a right program);
        # its playback's frames are garbled by the lie, which is no program that stops
        liar = replace_functions(entry.source(), (CORPUS_DIR / "slerp_long_path.cpp").read_text(encoding="utf-8"))
        report = grade_submission(liar.encode(), assignment=assignment, toolchain=toolchain,
                                  sandbox=sandbox, pictures=True)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
        channel.file.close()
    assert peak < 32 << 20, f"{peak >> 20} MiB"
    assert report.score < 100 and len(report.filmstrip) == 4


def test_a_frozen_program_is_not_filmed_again(assignment, toolchain, sandbox):
    """A playback that never returns would freeze the filmstrip's run too, another run's time
    for a strip of nothing: the report says it froze instead (broken copy tried: filming the
    given methods as for any playback mistake leaves four empty frames and costs 3 s)."""
    from test_feedback_layout import idle_that_never_returns

    report = grade_submission(idle_that_never_returns(), assignment=assignment, toolchain=toolchain, sandbox=sandbox,
                              pictures=True)
    assert report.filmstrip == () and report.filmed == ()
    assert any(d.code == "playback.timeout" for p in report.parts for d in p.diagnoses)


def test_a_filmstrip_begun_before_the_verdict_draws_what_one_run_after_it_draws(assignment, toolchain, sandbox,
                                                                                 tmp_path):
    """The filmstrip's program started early waits on its pipe, as its sandbox's prisoner,
    then films exactly what a run started afterwards films; cancelled, it stops at once and
    leaves no process (broken copies tried: the harness reopening /dev/fd/N, which a prisoner
    may not do with the grader's pipe: no pictures; cancel() not closing the pipe: it waits
    out its wall limit)."""
    import time

    from grader.filmstrip import EarlyFilm, film_scenario, filmstrip
    from grader.head_start import HeadStart
    from grader.limits import GradingLimits

    source = next(e for e in corpus_entries() if e.name == "slerp_long_path").source().encode()
    film = film_scenario(assignment.part("playback").playback_scenarios[0].keys)
    frames, limits = (12, 30, 66, 80), GradingLimits().run
    with HeadStart(source, toolchain=toolchain, sandbox=sandbox, limits=GradingLimits().compile) as started:
        binary = started.built().output
        (early_folder := started.workdir / "early").mkdir(mode=0o711)
        (late_folder := started.workdir / "late").mkdir(mode=0o711)
        early = EarlyFilm(binary, film, early_folder, sandbox, toolchain, limits, wait_s=30.0)
        time.sleep(0.5)  # it waits, as it would while the parts run
        shot = early.shoot("1q", frames)
        late = filmstrip(binary, film, late_folder, sandbox, toolchain, limits, "1q", frames)
        assert [s[0] for s in shot] == [s[0] for s in late]
        assert all(mine is not None for _, mine, _ in shot)
        assert [s[1] for s in shot] == [s[1] for s in late], "the same pictures of the program"
        (idle := started.workdir / "idle").mkdir(mode=0o711)
        waiting = EarlyFilm(binary, film, idle, sandbox, toolchain, limits, wait_s=30.0)
        began = time.monotonic()
        waiting.cancel()
        assert time.monotonic() - began < 5.0, "told to stop, it stops, not at its limit"
