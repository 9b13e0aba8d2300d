"""`kfgrade exercises`: the question bank imports through Moodle's XML format (its PHP,
ported in moodle_question_import.py), is the same for a seed and other for another, and
every numerical answer (the reference's) is recomputed here independently with scipy.
What a student types into each imported numerical question (half-width, full-width, a
comma, a unit) is answered by Moodle's numerical question type, ported in
moodle_numerical_question.py: the text says what Moodle accepts, and Moodle accepts it."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy.interpolate import BPoly, BSpline, CubicHermiteSpline
from scipy.spatial.transform import Rotation, Slerp

from conftest import kfgrade
from grader import catalogue
from grader.exercises import ANSWER_FORMS, CATEGORY_OF, DEGREES, generate, moodle_xml
from moodle_numerical_question import AnswerProcessor, saved_question
from moodle_question_import import ImportError_, readquestions


@pytest.fixture(scope="module")
def questions(toolchain):
    return generate(50, 20261213, "ja", toolchain)


@pytest.fixture(scope="module")
def english(toolchain):
    return generate(20, 20261214, "en", toolchain)


def banks(questions, english):
    """Each bank as made and as Moodle imports it: (language, made questions, imported questions)."""
    return [(lang, made, readquestions(moodle_xml(made, lang))) for lang, made in (("ja", questions), ("en", english))]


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


FULL_WIDTH = str.maketrans("0123456789.-", "０１２３４５６７８９．－")

# What Moodle 4.1's qtype_numerical_answer_processor::apply_units gives, with the units ° and 度
# and English or Japanese separators: measured with PHP 8.2 on the function's statements
# (questiontype.php of the 4.1.1+ mirror named in moodle_numerical_question.py)
PHP_APPLY_UNITS = [("49.2", 49.2, ""), ("49.2°", 49.2, "°"), ("49.2 °", 49.2, "°"), ("49.2度", 49.2, "度"),
                   ("49,2", 492.0, ""), ("12,5°", 125.0, "°"), ("1,234.5", 1234.5, ""), ("４９．２", None, None),
                   ("４９.２", None, None), ("49．2", 49.0, "．2"), ("−0.25", None, None), ("ー0.25", None, None),
                   ("-0.25", -0.25, ""), ("3×10^2", 300.0, ""), (".5", 0.5, ""), ("5.", 5.0, ""), ("e5", None, None),
                   ("12.5\u3000", 12.5, "\u3000"), ("49.2rad", 49.2, "rad"), ("", None, None)]


@pytest.mark.parametrize("typed,value,unit", PHP_APPLY_UNITS)
def test_the_ported_answer_processor_reads_a_number_as_php_does(typed, value, unit):
    """Broken copy tried: the port reading the number with Python's Unicode \\d (４９．２ became 49)."""
    got_value, got_unit, multiplier = AnswerProcessor({"°": 1.0, "度": 1.0}, False, ".", ",").apply_units(typed)
    assert (got_value, got_unit) == (value, unit)
    assert multiplier == (1.0 if unit in ("°", "度") else None)


def test_every_numerical_question_says_how_to_type_its_answer(questions, english):
    """Broken copies tried: the sentence left out of the question text; slerp asking for no
    decimals (0.5 × 10⁰ is as wide as its tolerance)."""
    for lang, made, imported in banks(questions, english):
        by_name = {q.name: q for q in made}
        for got in (q for q in imported if q["qtype"] == "numerical"):
            q = by_name[got["name"]]
            assert q.instruction and q.instruction in got["questiontext"]
            assert ("半角数字" if lang == "ja" else "half-width digits") in q.instruction
            d = q.form.decimals
            assert (f"小数第 {d} 位まで" if lang == "ja" else f"{d} decimal place") in q.instruction
            assert all(unit in q.instruction for unit in q.form.units)
            # the decimals asked for are enough: the exact value so rounded is inside the tolerance, with room
            assert abs(round(recomputed(q), d) - q.answer) <= q.tolerance / 2, (q.name, d)


def test_what_moodle_makes_of_what_a_student_types(questions, english):
    """Each imported numerical question through Moodle's own numerical question type (the
    port names the files and commits). Broken copies tried: showunits 3 on the angles (Moodle
    then refuses "49.2°"); the units left out (Moodle still takes "49.2°", as an unknown
    optional unit, but the fields say what is missing); the port reading the number with
    Python's Unicode \\d (it then takes full-width digits)."""
    negative = 0
    for lang, made, imported in banks(questions, english):
        by_name = {q.name: q for q in made}
        for got in (q for q in imported if q["qtype"] == "numerical"):
            q = by_name[got["name"]]
            for student in ("ja", "en"):
                moodle = saved_question(got, teacher=lang, student=student)
                stated = f"{round(recomputed(q), q.form.decimals):.{q.form.decimals}f}"
                assert moodle.respond(stated) == ("", 1.0), (q.name, stated)
                assert moodle.respond(f"{q.answer:.4f}") == ("", 1.0)
                assert moodle.respond(f"{q.answer + 3 * q.tolerance:.4f}") == ("", 0.0)
                for unit in q.form.units:
                    assert moodle.respond(stated + unit) == ("", 1.0), (q.name, unit)
                    assert moodle.respond(f"{stated} {unit}") == ("", 1.0)
                if not q.form.units:
                    assert moodle.respond(stated + "°")[0] == "invalidnumbernounit"
                # what the text says Moodle does not read as a number
                assert moodle.respond(stated.translate(FULL_WIDTH))[0] == "invalidnumber", (q.name, stated)
                assert moodle.respond(stated.replace(".", ","))[0] == "pleaseenteranswerwithoutthousandssep"
                if stated.startswith("-"):
                    negative += 1
                    assert moodle.respond("−" + stated[1:])[0] == "invalidnumber"
            # the XML fields that make it so: optional units (showunits 0, no penalty) for the angles,
            # each × 1 (Moodle's editing form, edit_numerical_form.php, also wants a unit 1 wherever
            # units are used); no units (showunits 3) for the rest
            if q.form.units:
                assert q.form.units == DEGREES and q.topic in ("slerp", "euler")
                assert (got["unit"], got.get("multiplier"), got["showunits"], got["unitgradingtype"]) == \
                    (list(DEGREES), ["1"] * len(DEGREES), "0", "0")
            else:
                assert (got["unit"], got["showunits"]) == ([], "3")
    assert negative > 0  # the sign "−" was tried on some answer


def test_the_conjugate_distractor_says_it_is_not_the_other_solution(questions, english):
    """Broken copy tried: the distractor's feedback left empty."""
    for lang, _, imported in banks(questions, english):
        slerp = next(q for q in imported if q.get("name") == catalogue.exercise_word("mc_slerp_name", lang))
        feedback = {a["text"]: f["text"] for a, f in zip(slerp["answer"], slerp["feedback"])}
        conjugate = feedback[f"<p>{catalogue.exercise_word('mc_slerp_conj', lang)}</p>"]
        assert "q1*" in conjugate and "−q1" in conjugate and "共役解" in conjugate
        assert ("共役四元数" if lang == "ja" else "conjugate") in conjugate
        assert sum(1 for text in feedback.values() if text) == 1  # the other choices keep the general feedback
