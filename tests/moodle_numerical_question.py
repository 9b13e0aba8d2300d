"""Moodle's numerical question as it is saved at import and answered in a quiz, ported from its
PHP, so that a test can type what a student types into an imported question and see what
Moodle says (its validation message) and gives (the fraction of the mark).

Ported (Moodle 4.1):
- `qtype_numerical::save_units`, `save_unit_options`, `save_question_options` (the answers and
  tolerances through `apply_unit`), `initialise_question_instance`, `make_answer_processor`,
  and `qtype_numerical_answer_processor` (`apply_units`, `contains_thousands_seaparator`,
  `is_known_unit`): question/type/numerical/questiontype.php of Moodle 4.1.1+ (Build:
  20230203, version 2022112801.04) as mirrored in devlionco/moodle @ 61f1e2421a2a, the fork's
  own "autocomplete" lines left out; the same code is in Moodle 4.5.10+ (ziegenberg/moodle
  @ 9a81c7c021eb). moodle/moodle's own stored copy (@ 81b24b17cf05) is older: there a single
  comma always became the decimal point, where 4.1 first removes the thousands separator.
- `qtype_numerical_question` (`is_gradable_response`, `get_validation_error`,
  `get_matching_answer`, `apply_unit_penalty`, `grade_response`) and `qtype_numerical_answer`
  (`get_tolerance_interval` for the nominal type, `within_tolerance`):
  question/type/numerical/question.php, moodle/moodle @ 3536435e6ab8, the same as in the
  4.1.1+ mirror above.
- The separators an attempt uses (`start_attempt` stores the processor's, which come from
  `get_string('decsep' | 'thousandssep', 'langconfig')` in the student's language):
  lang/en/langconfig.php (moodle/moodle @ 001b299eb287) and Moodle's Japanese pack
  (lang/ja/langconfig.php, mirrored in projectestac/agora @ 84d751a688b9): "." and "," in both.

What the source settles: PHP's regular expressions here have no /u flag, so they run on the
bytes of the UTF-8 answer and \\d is [0-9] only: a full-width digit (４) or the sign "−"
(U+2212) is not part of a number, whatever the question's settings. The port runs on bytes
for the same reason (Python's \\d would match ４). The answer box is read with
PARAM_RAW_TRIMMED, PHP's trim(), which does not remove a full-width space.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

UNITINPUT, UNITRADIO, UNITSELECT, UNITNONE = 0, 1, 2, 3
UNITGRADEDOUTOFMARK, UNITGRADEDOUTOFMAX = 1, 2
LANGCONFIG = {"en": (".", ","), "ja": (".", ",")}  # decsep, thousandssep
PHP_PRECISION = 14  # php.ini's default `precision`, which get_tolerance_interval reads

EXPONENT = re.compile(rb"(?:e|E|(?:x|\*|\xc3\x97)10(?:\^|\*\*))([+-]?[0-9]+)")  # \xc3\x97: "×" in UTF-8
NUMBER = rb"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:e[-+]?[0-9]+)?"


def php_trim(text: str) -> str:
    """PHP's trim(): only " \\t\\n\\r\\0\\x0B", not Python's idea of white space."""
    return text.strip(" \t\n\r\0\x0b")


def php_empty(value) -> bool:
    """PHP's empty() for the values an import gives: None, "", "0", 0 and an empty list."""
    return value is None or value in ("", "0", 0, 0.0, False) or value == []


class AnswerProcessor:
    """qtype_numerical_answer_processor: a number, possibly with a unit, in a given locale."""

    def __init__(self, units: dict[str, float], unitsbefore: bool, decsep: str, thousandssep: str):
        self.units, self.unitsbefore = units, unitsbefore
        self.decsep, self.thousandssep = decsep, thousandssep

    def contains_thousands_seaparator(self, value: str) -> bool:
        if self.thousandssep not in (".", ","):
            return False
        return self.thousandssep in value

    def is_known_unit(self, unit: str) -> bool:
        return unit in self.units

    def apply_units(self, response: str | None, separateunit: str | None = None):
        """(value, unit, multiplier); (None, None, None) where Moodle finds no number."""
        if response is None or php_trim(response) == "":
            return None, None, None
        text = response.encode("utf-8").replace(b" ", b"")
        text = EXPONENT.sub(rb"e\1", text)
        if b"." in text or text.count(b",") > 1:
            text = text.replace(b",", b"")
        else:  # str_replace with arrays: each pair in turn, on the result of the one before
            for search, replace in ((self.thousandssep, ""), (self.decsep, "."), (",", ".")):
                if search:
                    text = text.replace(search.encode(), replace.encode())
        found = re.search(NUMBER + rb"$", text) if self.unitsbefore else re.match(NUMBER, text)
        if not found:
            return None, None, None
        number = found.group(0)
        unit = text[:-len(number)] if self.unitsbefore else text[len(number):]
        unit = unit.decode("utf-8") if separateunit is None else separateunit
        multiplier = 1 / self.units[unit] if self.is_known_unit(unit) else None
        return float(number), unit, multiplier


@dataclass
class NumericalAnswer:
    """qtype_numerical_answer with the nominal tolerance (the only type the numerical question uses)."""

    answer: float | str  # '*' matches anything
    fraction: float
    tolerance: float

    def within_tolerance(self, value: float) -> bool:
        if self.answer == "*":
            return True
        epsilon = 10.0 ** -PHP_PRECISION
        tolerance = self.tolerance + epsilon * max(abs(self.tolerance), abs(self.answer), epsilon)
        return self.answer - tolerance <= value <= self.answer + tolerance


@dataclass
class NumericalQuestion:
    """qtype_numerical_question as a quiz attempt has it: answers, unit options, the processor."""

    answers: list[NumericalAnswer]
    unitdisplay: int
    unitgradingtype: int
    unitpenalty: float
    ap: AnswerProcessor

    def has_separate_unit_field(self) -> bool:
        return self.unitdisplay in (UNITRADIO, UNITSELECT)

    @staticmethod
    def is_gradable_response(answer: str | None) -> bool:
        return answer is not None and (not php_empty(answer) or answer == "0")

    def validation_error(self, answer: str) -> str:
        """The key of the qtype_numerical string Moodle shows under the box, or "" if the response is complete."""
        if not self.is_gradable_response(answer):
            return "pleaseenterananswer"
        value, unit, _ = self.ap.apply_units(answer)
        if value is None:
            return "invalidnumber"
        if self.unitdisplay != UNITINPUT and not php_empty(unit):
            return "invalidnumbernounit"
        if self.has_separate_unit_field():
            return "unitnotselected"  # the quiz's unit menu is never filled in here
        if self.ap.contains_thousands_seaparator(answer):
            return "pleaseenteranswerwithoutthousandssep"
        return ""

    def grade_response(self, answer: str) -> float:
        """The fraction of the mark for a response typed in the answer box."""
        value, _, multiplier = self.ap.apply_units(answer)
        matched, unit_is_right = self.matching_answer(value, multiplier)
        if matched is None:
            return 0.0
        return self.apply_unit_penalty(matched.fraction, unit_is_right)

    def matching_answer(self, value, multiplier) -> tuple[NumericalAnswer | None, bool]:
        if value is None:
            return None, False
        scaled = value * multiplier if multiplier is not None else value
        for answer in self.answers:
            if answer.within_tolerance(scaled):
                return answer, multiplier is not None
            if answer.within_tolerance(value):
                return answer, False
        return None, False

    def apply_unit_penalty(self, fraction: float, unit_is_right: bool) -> float:
        if unit_is_right:
            return fraction
        if self.unitgradingtype == UNITGRADEDOUTOFMARK:
            fraction -= self.unitpenalty * fraction
        elif self.unitgradingtype == UNITGRADEDOUTOFMAX:
            fraction -= self.unitpenalty
        return max(fraction, 0.0)

    def respond(self, typed: str) -> tuple[str, float]:
        """What a student who types `typed` sees: (the validation message key or "", the fraction)."""
        answer = php_trim(typed)  # get_expected_data: PARAM_RAW_TRIMMED
        return self.validation_error(answer), self.grade_response(answer)


def apply_unit(raw: str, units: dict[str, float], unitsleft: bool, separators: tuple[str, str]) -> float | None:
    """qtype_numerical::apply_unit: a number as the question editor or the importer wrote it."""
    value, _, multiplier = make_answer_processor(units, unitsleft, separators).apply_units(raw)
    return value * multiplier if value is not None and multiplier is not None else value


def make_answer_processor(units: dict[str, float], unitsleft: bool, separators: tuple[str, str]) -> AnswerProcessor:
    return AnswerProcessor(dict(units), bool(units) and unitsleft, *separators)


def save_units(qo: dict, separators: tuple[str, str]) -> dict[str, float]:
    """qtype_numerical::save_units: a unit needs a name and a multiplier, the first of a name wins."""
    units: dict[str, float] = {}
    for multiplier, name in zip(qo.get("multiplier", []), qo.get("unit", [])):
        if not php_empty(multiplier) and not php_empty(name) and name not in units:
            units[name] = apply_unit(multiplier, {}, False, separators)
    return units


def saved_question(qo: dict, teacher: str, student: str) -> NumericalQuestion:
    """An imported question (moodle_question_import's dict) as Moodle saves it with the importing
    teacher's separators, then loads it into the attempt of a student with their language's."""
    separators = LANGCONFIG[teacher]
    units = save_units(qo, separators)
    unitsleft = not php_empty(qo.get("unitsleft"))
    answers = []
    for answer, tolerance, fraction in zip(qo["answer"], qo["tolerance"], qo["fraction"]):
        value = "*" if php_trim(answer) == "*" else apply_unit(answer, units, unitsleft, separators)
        tolerance = 0.0 if php_trim(str(tolerance)) == "" else apply_unit(str(tolerance), units, unitsleft, separators)
        answers.append(NumericalAnswer(value, float(fraction), abs(float(tolerance or 0.0))))
    unitgradingtype, showunits = 0, qo.get("showunits")  # save_unit_options, "updated import" branch
    if showunits is not None:
        if qo.get("unitgradingtype") is not None:
            unitgradingtype = int(qo["unitgradingtype"])
    else:  # legacy import: units optional where there is a unit of multiplier 1
        showunits = UNITINPUT if any(abs(m - 1.0) < 10.0 ** -PHP_PRECISION for m in units.values()) else UNITNONE
    unitpenalty = float(qo["unitpenalty"]) if qo.get("unitpenalty") is not None else 1.0
    return NumericalQuestion(answers, int(showunits), unitgradingtype, unitpenalty,
                             make_answer_processor(units, unitsleft, LANGCONFIG[student]))
