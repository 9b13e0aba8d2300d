"""`kfgrade exercises`: the 演習問題 as a Moodle XML question bank, generated from the
scenario generator's kind of keys and answered by the reference.

Numerical questions (one category a topic): the angle slerp turns at s between two
orientations given as quaternions on opposite sides (the 共役解 trap), the yaw that
20° → 340°-like keys pass through at s, a Bézier control point from the Hermite
tangents, a uniform cubic B-spline basis weight, the quaternion of a rotation matrix
and its other solution, and a Hermite position. Each is answered by the reference
program itself, run once a part on every question's keys (the interpolated value, or
the Bézier control points solved from two of its samples, or a basis weight as the
curve of a single unit control point); only the quaternion of a matrix is computed
here (geometry.quat_cast, glm::quat_cast's own algorithm). Multiple-choice questions
(once each) cover the classic mistakes; the distractor "the conjugate q1*" has feedback of
its own (it is not the 共役解 −q1). Every question has general feedback that explains the
answer. The same seed gives the same file; another seed, other numbers.

How an answer is typed (Moodle 4.1's qtype_numerical, read from its source; ported in
tests/moodle_numerical_question.py): the number must be in ASCII digits, with "." as the
decimal point and "-" as the minus sign. Full-width digits and the sign "−" are not a number
to it (its regular expressions match [0-9] only), and a comma is refused whatever the
question says (the site's thousands separator, "," in English and Japanese). A unit after
the number is the one thing a question can allow: the angles list ° and 度 as optional
units (each × 1), so "49.2°" counts as 49.2. Each numerical question says all this, and how
many decimals to give, in its own text.
"""

from __future__ import annotations

import math
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import catalogue, geometry
from .build import Toolchain
from .run import STUDENT, RunStatus, run_functions, trusted_runner
from .scenarios import FunctionScenario, make_key

NUMERIC_TOPICS = ("slerp", "euler", "bezier", "bspline", "quaternion", "hermite")
CHOICES = ("slerp", "tangent", "yaw", "clock")  # the multiple-choice questions, each once
EXPLAINED_CHOICES = ("mc_slerp_conj",)  # distractors with feedback of their own (catalogue key + "_f")
PENALTY = "0.3333333"
DEGREES = ("°", "度")  # an angle's optional units; the first is the one Moodle shows in "the correct answer is"


@dataclass(frozen=True)
class AnswerForm:
    """How a numerical answer is written and checked."""

    tolerance: float  # Moodle's nominal tolerance around the answer
    decimals: int  # the decimals the question asks for: a correct value rounded so is well inside the tolerance
    units: tuple[str, ...] = ()  # optional units after the number, each × 1; none: Moodle refuses any unit


ANSWER_FORMS = {"slerp": AnswerForm(0.5, 1, DEGREES), "euler": AnswerForm(0.1, 2, DEGREES),
                "bezier": AnswerForm(0.01, 3), "bspline": AnswerForm(0.001, 4), "quaternion": AnswerForm(0.002, 3),
                "hermite": AnswerForm(0.01, 3)}


@dataclass
class Question:
    """One question of the bank: what Moodle needs, and what the tests recompute from."""

    topic: str  # the category key
    kind: str  # "numerical" or "multichoice"
    name: str
    text: str
    feedback: str
    answer: float | None = None  # numerical
    form: AnswerForm | None = None  # numerical: tolerance, decimals, units
    instruction: str = ""  # numerical: how to type the answer, shown after the text
    choices: list[tuple[str, int, str]] = field(default_factory=list)  # multichoice: text, fraction %, feedback
    given: dict = field(default_factory=dict)  # the data shown, for an independent check
    pending: tuple | None = None  # (part, scenario index) of the reference's answer, until it is filled

    @property
    def tolerance(self) -> float:
        """Moodle's tolerance of a numerical answer."""
        return self.form.tolerance if self.form else 0.0


def _round(x: float, places: int = 4) -> float:
    return float(f"{x:.{places}f}")


def _quat_text(q: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:.4f}" for v in q) + ")"


def _keys_text(times, xs) -> str:
    return ", ".join(f"({t:g}, {x:g})" for t, x in zip(times, xs))


def _key_velocity(times, xs, i: int) -> float:
    """The sample program's velocity at a key: a central difference inside, one-sided at the ends."""
    a, b = max(i - 1, 0), min(i + 1, len(xs) - 1)
    return (xs[b] - xs[a]) / (times[b] - times[a])


class Bank:
    """The questions being made, and the reference scenarios that will answer them."""

    def __init__(self, rng: np.random.Generator, lang: str):
        self.rng, self.lang = rng, lang
        self.questions: list[Question] = []
        self.scenarios: dict[str, list[FunctionScenario]] = {}
        self.counter: dict[str, int] = {}

    def word(self, key: str, **facts) -> str:
        return catalogue.exercise_word(key, self.lang, **facts)

    def _ask(self, part: str, keys, queries) -> tuple[str, int]:
        """Have the reference's `part` run on these keys at these queries; where its answer will be."""
        book = self.scenarios.setdefault(part, [])
        book.append(FunctionScenario(f"q{len(book)}", "exercise", tuple(keys), tuple(queries)))
        return part, len(book) - 1

    def number(self, topic: str) -> int:
        self.counter[topic] = self.counter.get(topic, 0) + 1
        return self.counter[topic]

    def numerical(self, topic: str, name: str, text: str, **rest) -> Question:
        """A numerical question of `topic`, with its answer form and the sentence on how to type it."""
        form = ANSWER_FORMS[topic]
        places = self.word("places_one" if form.decimals == 1 else "places", n=form.decimals, next=form.decimals + 1)
        instruction = self.word("answer_form", places=places,
                                unit=self.word("unit_degrees" if form.units else "unit_none"))
        return Question(topic, "numerical", name, text, rest.pop("feedback", ""), form=form,
                        instruction=instruction, **rest)

    # --- the numerical topics ------------------------------------------------------

    def slerp(self) -> Question:
        rng, n = self.rng, self.number("slerp")
        m0 = geometry.euler_to_matrix(*(math.radians(float(a)) for a in rng.integers(-60, 61, 3)))
        axis = rng.normal(size=3)
        theta = float(rng.integers(40, 150))
        m1 = m0 @ geometry.axis_angle(axis / np.linalg.norm(axis), theta)
        q0, q1 = geometry.quat_cast(m0), geometry.quat_cast(m1)
        if q0 @ q1 > 0:
            q1 = -q1  # shown on the other side: the check is needed
        s = float(rng.choice([0.25, 0.4, 0.5, 0.6, 0.75]))
        where = self._ask("slerp", [make_key(0.0, (0, 0, 0), m0), make_key(1.0, (0, 0, 0), m1)], [(0, s)])
        return self.numerical("slerp", self.word("name_slerp", n=n, s=s),
                              self.word("q_slerp", q0=_quat_text(q0), q1=_quat_text(q1), s=s),
                              given={"q0": q0.tolist(), "q1": q1.tolist(), "s": s, "dot": float(q0 @ q1)},
                              pending=where)

    def euler(self) -> Question:
        rng, n = self.rng, self.number("euler")
        low, high = float(rng.integers(5, 70)), float(rng.integers(290, 356))
        a, b = (low, high) if rng.random() < 0.5 else (high, low)
        while True:
            s = float(rng.choice([0.2, 0.25, 0.4, 0.6, 0.75, 0.8]))
            short = (b - a + 180.0) % 360.0 - 180.0
            if min(abs((a + s * short) % 360.0), abs((a + s * short) % 360.0 - 360.0)) > 2.0:
                break  # an answer near 0/360 could be written either way: not asked
            a = min(a + 7.0, 80.0) if a < 180 else a
        keys = [make_key(0.0, (0, 0, 0), geometry.euler_to_matrix(math.radians(y), 0.0, 0.0)) for y in (a, b)]
        where = self._ask("euler", keys, [(0, s)])
        return self.numerical("euler", self.word("name_yaw", n=n, a=a, b=b, s=s), self.word("q_yaw", a=a, b=b, s=s),
                              given={"a": a, "b": b, "s": s}, pending=where)

    def _line_keys(self, count: int) -> tuple[list[float], list[float]]:
        """Key times (uneven) and x positions (whole numbers), for a question on one coordinate."""
        steps = self.rng.choice([0.5, 1.0, 1.5, 2.0], size=count - 1)
        times = [0.0] + [float(t) for t in np.cumsum(steps)]
        xs = [float(x) for x in self.rng.integers(-5, 6, count)]
        return times, xs

    def bezier(self) -> Question:
        n = self.number("bezier")
        times, xs = self._line_keys(4)
        seg, which = 1, int(self.rng.choice([1, 2]))
        keys = [make_key(t, (x, 0, 0), np.eye(3)) for t, x in zip(times, xs)]
        where = self._ask("bezier", keys, [(seg, 1 / 3), (seg, 2 / 3)])
        return self.numerical("bezier", self.word("name_bezier", n=n, seg=seg, which=which),
                              self.word("q_bezier", keys=_keys_text(times, xs), seg=seg, next=seg + 1, which=which),
                              given={"times": times, "xs": xs, "seg": seg, "which": which}, pending=where)

    def bspline(self) -> Question:
        n = self.number("bspline")
        k, s = int(self.rng.integers(0, 4)), float(self.rng.choice([0.2, 0.3, 0.5, 0.7, 0.8]))
        seg = 2
        unit = seg - 1 + k  # the control point whose weight is asked: all others are 0
        keys = [make_key(float(i), (1.0 if i == unit else 0.0, 0, 0), np.eye(3)) for i in range(6)]
        where = self._ask("bspline", keys, [(seg, s)])
        return self.numerical("bspline", self.word("name_bspline", n=n, k=k, s=s), self.word("q_bspline", k=k, s=s),
                              given={"k": k, "s": s}, pending=where)

    def quaternion(self) -> Question:
        n = self.number("quaternion")
        while True:  # a rotation of less than about 155°: w is not so small that the division is fragile
            angles = [float(a) for a in self.rng.integers(-80, 81, 3)]
            shown = np.round(geometry.euler_to_matrix(*(math.radians(a) for a in angles)), 4)
            q = geometry.quat_cast(shown)
            q = q / np.linalg.norm(q)
            q = q if q[0] >= 0 else -q
            if q[0] > 0.2:
                break
        other = bool(self.rng.random() < 0.5)
        answer = -q[1] if other else q[0]
        matrix = "[" + "; ".join(", ".join(f"{v:.4f}" for v in row) for row in shown) + "]"
        feedback = self.word("f_quaternion", w=q[0], x=q[1], q=_quat_text(q), negq=_quat_text(-q), answer=answer)
        return self.numerical("quaternion",
                              self.word("name_quaternion", n=n, which=self.word("which_other" if other else "which_w")),
                              self.word("q_quaternion", matrix=matrix,
                                        what=self.word("what_other" if other else "what_w")),
                              feedback=feedback, answer=_round(answer),
                              given={"matrix": shown.tolist(), "other": other})

    def hermite(self) -> Question:
        n = self.number("hermite")
        times, xs = self._line_keys(3)
        seg, s = int(self.rng.integers(0, 2)), float(self.rng.choice([0.25, 0.5, 0.75]))
        keys = [make_key(t, (x, 0, 0), np.eye(3)) for t, x in zip(times, xs)]
        where = self._ask("hermite", keys, [(seg, s)])
        return self.numerical("hermite", self.word("name_hermite", n=n, seg=seg, s=s),
                              self.word("q_hermite", keys=_keys_text(times, xs), seg=seg, s=s),
                              given={"times": times, "xs": xs, "seg": seg, "s": s}, pending=where)

    # --- the reference's answers ---------------------------------------------------

    def answer(self, toolchain: Toolchain) -> None:
        """Run the reference once a part on every question's keys and fill in the answers."""
        binary = toolchain.reference_binary()
        samples = {}
        with tempfile.TemporaryDirectory(prefix="kfgrade-exercises-") as tmp:
            for part, book in self.scenarios.items():
                folder = Path(tmp) / part
                folder.mkdir()
                run = run_functions(binary, part, tuple(book), folder, trusted_runner)
                if run.status is not RunStatus.OK:
                    raise RuntimeError(f"the reference failed on {part}: {run.detail}")
                samples[part] = run.samples[STUDENT]
        for q in self.questions:
            if q.pending is not None:
                part, index = q.pending
                self._finish(q, samples[part][index], self.scenarios[part][index])
                q.pending = None

    def _finish(self, q: Question, got: np.ndarray, scenario: FunctionScenario) -> None:
        g, w = q.given, self.word
        if q.topic == "slerp":
            m0, m = scenario.keys[0].matrix, geometry.from_glm(got[0])
            answer = math.degrees(float(geometry.rotation_angle_between(m0[None], m[None])[0]))
            theta = math.degrees(2 * math.acos(min(1.0, abs(g["dot"]))))
            q.feedback = w("f_slerp", dot=g["dot"], theta=theta, answer=answer)
        elif q.topic == "euler":
            yaw = math.degrees(geometry.matrix_to_euler(geometry.from_glm(got[0]))[0])
            answer = yaw % 360.0
            diff = g["b"] - g["a"]
            short = (diff + 180.0) % 360.0 - 180.0
            q.feedback = w("f_yaw", a=g["a"], b=g["b"], s=g["s"], diff=diff, short=short,
                           raw=g["a"] + g["s"] * short, answer=answer)
        elif q.topic == "bezier":
            b0, b3 = scenario.keys[g["seg"]].pos[0], scenario.keys[g["seg"] + 1].pos[0]
            # B(1/3) and B(2/3) of the reference's curve give its two inner control points
            rhs = np.array([got[0][0] * 27 - 8 * b0 - b3, got[1][0] * 27 - b0 - 8 * b3])
            b1, b2 = np.linalg.solve(np.array([[12.0, 6.0], [6.0, 12.0]]), rhs)
            answer = float(b1 if g["which"] == 1 else b2)
            i = g["seg"] if g["which"] == 1 else g["seg"] + 1
            T = g["times"][g["seg"] + 1] - g["times"][g["seg"]]
            v = _key_velocity(g["times"], g["xs"], i)
            q.feedback = w("f_bezier", T=T, v=v, m=v * T, which=g["which"], answer=answer)
        elif q.topic == "bspline":
            answer = float(got[0][0])
            q.feedback = w("f_bspline", k=g["k"], s=g["s"], answer=answer)
        elif q.topic == "hermite":
            answer = float(got[0][0])
            T = g["times"][g["seg"] + 1] - g["times"][g["seg"]]
            m0 = _key_velocity(g["times"], g["xs"], g["seg"]) * T
            m1 = _key_velocity(g["times"], g["xs"], g["seg"] + 1) * T
            q.feedback = w("f_hermite", m0=m0, m1=m1, answer=answer)
        else:
            raise ValueError(q.topic)
        q.answer = _round(answer)

    # --- the multiple-choice questions ----------------------------------------------

    def choice(self, topic: str) -> Question:
        w = self.word
        wrong = {"slerp": ("conj", "clamp", "norm"), "tangent": ("unit", "pass", "time"),
                 "yaw": ("long", "abs", "clamp"), "clock": ("frame", "total", "sleep")}[topic]
        options = [(w(f"mc_{topic}_right"), 100, "")] + [(w(key), 0, w(key + "_f") if key in EXPLAINED_CHOICES else "")
                                                         for key in (f"mc_{topic}_{k}" for k in wrong)]
        order = self.rng.permutation(len(options))
        return Question("mistakes", "multichoice", w(f"mc_{topic}_name"), w(f"mc_{topic}_q"), w(f"mc_{topic}_f"),
                        choices=[options[i] for i in order])


def generate(count: int, seed: int, lang: str, toolchain: Toolchain) -> list[Question]:
    """``count`` questions: the numerical topics in turn (other numbers each round), with
    each multiple-choice question once, after the first round."""
    bank = Bank(np.random.default_rng(seed), lang)
    plan: list[tuple[str, str]] = []
    rounds = 0
    while len(plan) < count:
        plan += [("numerical", t) for t in NUMERIC_TOPICS]
        if rounds == 0:
            plan += [("multichoice", c) for c in CHOICES]
        rounds += 1
    for kind, topic in plan[:count]:
        bank.questions.append(getattr(bank, topic)() if kind == "numerical" else bank.choice(topic))
    bank.answer(toolchain)
    return bank.questions


CATEGORY_OF = {"slerp": "cat_slerp", "euler": "cat_euler", "bezier": "cat_bezier", "bspline": "cat_bspline",
               "quaternion": "cat_quaternion", "hermite": "cat_hermite", "mistakes": "cat_mistakes"}


def _text(parent: ET.Element, tag: str, text: str, **attrs) -> ET.Element:
    node = ET.SubElement(parent, tag, attrs)
    ET.SubElement(node, "text").text = text
    return node


def _html(text: str) -> str:
    return "<p>" + text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;") + "</p>"


def _units(question: ET.Element, units: tuple[str, ...]) -> None:
    """Moodle's unit handling: with units, "units are optional" (showunits 0, the unit typed in the
    answer box; unitgradingtype 0, no penalty), each unit × 1; without, "units are not used at all"
    (showunits 3: Moodle refuses an answer with a unit)."""
    ET.SubElement(question, "unitgradingtype").text = "0"
    ET.SubElement(question, "unitpenalty").text = "0.1000000"
    ET.SubElement(question, "showunits").text = "0" if units else "3"
    ET.SubElement(question, "unitsleft").text = "0"
    if units:
        listed = ET.SubElement(question, "units")
        for name in units:
            unit = ET.SubElement(listed, "unit")
            ET.SubElement(unit, "multiplier").text = "1"
            ET.SubElement(unit, "unit_name").text = name


def moodle_xml(questions: list[Question], lang: str) -> str:
    """The bank in Moodle's XML question format: a category question before each topic's
    questions (`$course$/top/<bank>/<topic>`), then the questions in their order."""
    quiz = ET.Element("quiz")
    bank = catalogue.exercise_word("bank", lang)
    for topic in [t for t in CATEGORY_OF if any(q.topic == t for q in questions)]:
        category = ET.SubElement(quiz, "question", {"type": "category"})
        _text(category, "category", f"$course$/top/{bank}/{catalogue.exercise_word(CATEGORY_OF[topic], lang)}")
        _text(category, "info", "", format="html")
        for q in (q for q in questions if q.topic == topic):
            node = ET.SubElement(quiz, "question", {"type": q.kind})
            _text(node, "name", q.name)
            _text(node, "questiontext", _html(q.text) + (_html(q.instruction) if q.instruction else ""), format="html")
            _text(node, "generalfeedback", _html(q.feedback), format="html")
            ET.SubElement(node, "defaultgrade").text = "1.0000000"
            ET.SubElement(node, "penalty").text = PENALTY
            ET.SubElement(node, "hidden").text = "0"
            if q.kind == "numerical":
                answer = _text(node, "answer", f"{q.answer:.4f}", fraction="100", format="moodle_auto_format")
                ET.SubElement(answer, "tolerance").text = f"{q.tolerance:g}"
                _text(answer, "feedback", "", format="html")
                _units(node, q.form.units)
            else:
                ET.SubElement(node, "single").text = "true"
                ET.SubElement(node, "shuffleanswers").text = "true"
                ET.SubElement(node, "answernumbering").text = "abc"
                ET.SubElement(node, "showstandardinstruction").text = "0"
                for text, fraction, feedback in q.choices:
                    answer = _text(node, "answer", _html(text), fraction=str(fraction), format="html")
                    _text(answer, "feedback", _html(feedback) if feedback else "", format="html")
    ET.indent(quiz)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(quiz, encoding="unicode") + "\n"
