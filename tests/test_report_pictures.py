"""The report's pictures show the graded methods: for a Bézier mistake and for the conjugate
mistake, a strip of the model where the student's own function puts it, over the
reference's, titled with the method; none for a correct file; another mistake of the same
method, another picture. (Broken copies tried: motion_traces sampling the reference for the
submission gives both mistakes the same picture; method_strips ignoring `wrong` gives the
correct file strips too.)"""

from __future__ import annotations

import re

import pytest

from corpus_entries import CORPUS_DIR, REFERENCE, CorpusEntry
from grader.pipeline import grade_submission
from grader.reporters import html_report
from grader.reporters.plots import STUDENT_COLOUR

FIGURE = re.compile(r'<figure data-part="(\w+)" role="img" aria-label="([^"]*)">(<svg.*?</svg>)<figcaption>', re.S)


def strips(source: bytes, assignment, toolchain, sandbox, lang: str = "en") -> dict[str, tuple[str, str]]:
    report = grade_submission(source, assignment=assignment, toolchain=toolchain, sandbox=sandbox, pictures=True,
                              lang=lang)
    return {part: (alt, svg) for part, alt, svg in FIGURE.findall(html_report.render(report, lang))}


def corpus(name: str) -> bytes:
    return CorpusEntry(name, CORPUS_DIR / f"{name}.cpp").source().encode("utf-8")


@pytest.fixture(scope="module")
def pictures(assignment, toolchain, sandbox):
    return {name: strips(corpus(name), assignment, toolchain, sandbox)
            for name in ("bezier_no_third", "bezier_wrong_sign", "slerp_conjugate_instead_of_negated")}


def svg_size(svg: str) -> tuple[int, int]:
    width, height = re.match(r'<svg [^>]*width="(\d+)" height="(\d+)"', svg).groups()
    return int(width), int(height)


@pytest.mark.parametrize("name, part, method", [("bezier_no_third", "bezier", "Bézier"),
                                                ("slerp_conjugate_instead_of_negated", "slerp", "slerp")])
def test_a_mistake_shows_its_own_method(pictures, name, part, method):
    assert list(pictures[name]) == [part], "only the part that lost points"
    alt, svg = pictures[name][part]
    assert method in alt
    width, height = svg_size(svg)
    assert width >= 640 and height >= 480, "views of at least 320 x 240, two a row"
    views = re.findall(r"<text [^>]*>t = (\d+\.\d\d) s</text>", svg)
    assert 1 <= len(views) <= 4 and len(set(views)) == len(views), "a view a moment, each titled with its time"
    assert svg.count(f'stroke="{STUDENT_COLOUR}"') >= len(views), "the student's plane in each view"


def test_the_pictures_are_the_students_function(pictures):
    assert pictures["bezier_no_third"]["bezier"][1] != pictures["bezier_wrong_sign"]["bezier"][1]


def test_a_correct_file_has_no_method_strips(assignment, toolchain, sandbox):
    assert strips(REFERENCE.read_bytes(), assignment, toolchain, sandbox) == {}


def test_the_strip_speaks_japanese(assignment, toolchain, sandbox):
    [(alt, _)] = strips(corpus("bezier_no_third"), assignment, toolchain, sandbox, "ja").values()
    assert "ベジェ曲線補間" in alt and "赤" in alt


def test_a_lost_task_has_a_chart_with_axes_keys_and_a_legend(assignment, toolchain, sandbox):
    """The Bézier mistake's chart: three projections of 32 samples a segment, the keys numbered,
    a legend, its text in the student's language (as SVG text), no script."""
    report = grade_submission(corpus("bezier_no_third"), assignment=assignment, toolchain=toolchain, sandbox=sandbox,
                              pictures=True, lang="ja")
    page = html_report.render(report, "ja")
    [chart] = re.findall(r'<figure class="chart" data-part="bezier">(.*?)</figure>', page, re.S)
    for words in ("ベジェ曲線補間（位置）", "上から（x, z）", "正面から（x, y）", "横から（z, y）", "参照解", "あなたの関数", "キー"):
        assert words in chart, words
    keys = len(assignment.part("playback").playback_scenarios[0].keys)
    assert all(f">{i}<" in chart for i in range(keys)), "every key numbered"
    assert "<script" not in chart, "the report runs no chart's script"
    [motion] = [t for t in report.motion if t.part == "bezier"]
    assert len(motion.times) >= 32 * (keys - 1)
    assert "<figure" not in html_report.render(grade_submission(REFERENCE.read_bytes(), assignment=assignment,
                                                                toolchain=toolchain, sandbox=sandbox, pictures=True), "en")


def test_an_orientation_chart_speaks_the_students_language(assignment, toolchain, sandbox):
    """The long-path slerp's chart of the angle off, in Japanese: its axis, its legend and its
    keys (broken copy tried: the axis label left in English)."""
    report = grade_submission(corpus("slerp_long_path"), assignment=assignment, toolchain=toolchain, sandbox=sandbox,
                              pictures=True, lang="ja")
    [chart] = re.findall(r'<figure class="chart" data-part="slerp">(.*?)</figure>', html_report.render(report, "ja"),
                         re.S)
    assert "ずれの角度（°）" in chart and "キー 1" in chart
    assert "angle off" not in chart and "key 1" not in chart


def test_the_charts_ticks_are_round_numbers_within_the_range():
    from grader.reporters.plots import nice_ticks

    assert nice_ticks(-4.4, 4.4) == [-4, -2, 0, 2, 4]
    assert nice_ticks(0, 198) == [0, 50, 100, 150]
    assert nice_ticks(0, 4.5) == [0, 1, 2, 3, 4]
    assert nice_ticks(1, 1) == [1]
