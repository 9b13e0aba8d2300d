"""`kfgrade exercises`: the question bank imports through Moodle's XML format (its PHP,
ported in moodle_question_import.py), is the same for a seed and other for another, and
every numerical answer (the reference's) is recomputed here independently with scipy."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy.interpolate import BPoly, BSpline, CubicHermiteSpline
from scipy.spatial.transform import Rotation, Slerp

from conftest import kfgrade
from grader import catalogue
from grader.exercises import CATEGORY_OF, generate, moodle_xml
from moodle_question_import import ImportError_, readquestions


@pytest.fixture(scope="module")
def questions(toolchain):
    return generate(50, 20261213, "ja", toolchain)


def velocities(times, xs):
    """The key velocities the question states: central differences inside, one-sided at the ends."""
    return [(xs[min(i + 1, len(xs) - 1)] - xs[max(i - 1, 0)]) / (times[min(i + 1, len(xs) - 1)] - times[max(i - 1, 0)])
            for i in range(len(xs))]


def rotation(q) -> Rotation:
    w, x, y, z = q
    return Rotation.from_quat([x, y, z, w])  # scipy's order is (x, y, z, w)


def recomputed(q) -> float:
    """The answer from the data the question shows, by scipy's own algorithms."""
    g = q.given
    if q.topic == "slerp":
        r0, r1 = rotation(g["q0"]), rotation(g["q1"])
        between = Slerp([0, 1], Rotation.concatenate([r0, r1]))([g["s"]])[0]  # scipy takes the short way
        return math.degrees((r0.inv() * between).magnitude())
    if q.topic == "euler":
        yaws = Rotation.from_euler("y", [[g["a"]], [g["b"]]], degrees=True)
        at = Slerp([0, 1], yaws)([g["s"]])[0]
        return at.as_euler("YXZ", degrees=True)[0] % 360.0
    if q.topic == "bezier":
        t, x, seg = g["times"], g["xs"], g["seg"]
        v = velocities(t, x)
        # the Hermite segment as a polynomial in Bernstein form over [0, 1]: its inner coefficients
        # are the Bézier control points
        T = t[seg + 1] - t[seg]
        poly = BPoly.from_derivatives([0, 1], [[x[seg], v[seg] * T], [x[seg + 1], v[seg + 1] * T]])
        return float(poly.c[g["which"], 0])
    if q.topic == "bspline":
        basis = BSpline.basis_element([0, 1, 2, 3, 4], extrapolate=False)
        return float(basis(g["s"] + 3 - g["k"]))
    if q.topic == "quaternion":
        x, y, z, w = Rotation.from_matrix(np.array(g["matrix"])).as_quat()
        if w < 0:
            x, y, z, w = -x, -y, -z, -w
        return -x if g["other"] else w
    if q.topic == "hermite":
        t, x = g["times"], g["xs"]
        spline = CubicHermiteSpline(t, x, velocities(t, x))
        return float(spline(t[g["seg"]] + g["s"] * (t[g["seg"] + 1] - t[g["seg"]])))
    raise AssertionError(q.topic)


def test_every_numerical_answer_is_recomputed_independently(questions):
    numerical = [q for q in questions if q.kind == "numerical"]
    assert {q.topic for q in numerical} == {"slerp", "euler", "bezier", "bspline", "quaternion", "hermite"}
    for q in numerical:
        assert abs(q.answer - recomputed(q)) <= q.tolerance / 5, (q.name, q.answer, recomputed(q))
    # the 共役解 trap is in every slerp question: q1 is shown on the far side of q0
    assert all(q.given["dot"] < 0 for q in numerical if q.topic == "slerp")


def test_the_bank_imports_through_moodles_xml_format(questions):
    """Broken copies tried: a multichoice fraction of 33 (not one of Moodle's grades) and a
    numerical answer written with a unit are each refused by the ported importer."""
    text = moodle_xml(questions, "ja")
    imported = readquestions(text)
    categories = [q["category"] for q in imported if q["qtype"] == "category"]
    real = [q for q in imported if q["qtype"] != "category"]
    assert len(real) == 50 and len(categories) == 7 == len(set(categories))
    assert all(c.startswith("$course$/top/キーフレームアニメーション演習問題/") for c in categories)
    assert len({q["name"] for q in real}) == 50  # a name says which question it is
    made_by_name = {q.name: q for q in questions}
    current = None
    for got in imported:  # each question under its topic's category
        if got["qtype"] == "category":
            current = got["category"]
            continue
        made = made_by_name[got["name"]]
        assert current.endswith("/" + catalogue.exercise_word(CATEGORY_OF[made.topic], "ja"))
        assert got["qtype"] == made.kind
        assert made.text in got["questiontext"] and got["generalfeedback"]
        if made.kind == "numerical":
            assert got["answer"] == [f"{made.answer:.4f}"] and got["fraction"] == [1.0]
            assert float(got["tolerance"][0]) == made.tolerance
        else:
            assert sorted(got["fraction"]) == [0.0, 0.0, 0.0, 1.0] and got["single"] == 1
    assert sum(1 for q in real if q["qtype"] == "multichoice") == 4
    with pytest.raises(ImportError_, match="invalidgrade"):
        readquestions(text.replace('fraction="0"', 'fraction="33"', 1))
    with pytest.raises(ImportError_, match="notnumeric"):
        readquestions(re.sub(r"<text>(-?\d+\.\d{4})</text>", r"<text>\1 deg</text>", text, count=1))


def test_the_same_seed_gives_the_same_file_and_another_seed_other_numbers(tmp_path):
    for name, seed in (("a", "5"), ("b", "5"), ("c", "6")):
        assert kfgrade("exercises", "--out", tmp_path / f"{name}.xml", "--count", "20", "--seed", seed).status == 0
    a, b, c = ((tmp_path / f"{n}.xml").read_bytes() for n in "abc")
    assert a == b and a != c
    numbers = lambda data: re.findall(rb"<text>(-?\d+\.\d{4})</text>", data)  # noqa: E731
    assert len(numbers(a)) == 16 and numbers(a) != numbers(c)
    english = kfgrade("exercises", "--out", tmp_path / "en.xml", "--count", "10", "--lang", "en")
    assert english.status == 0 and "Quaternions and slerp" in (tmp_path / "en.xml").read_text(encoding="utf-8")
    assert kfgrade("exercises", "--out", tmp_path / "x.xml", "--count", "0").status == 2
