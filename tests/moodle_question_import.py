"""Moodle's import of an XML question bank, ported from its PHP, so that a test can import
kfgrade's exercises as Moodle would and see every question, its answers and its category.

Ported (moodle/moodle):
- `qformat_xml` (readquestions, import_question, import_headers, import_answer,
  import_text_with_files, import_numerical with its units and unit options, import_multichoice,
  import_category, trans_single, getpath): question/format/xml/format.php @ ec6b8d5c5152
- `xmlize` (lib/xmlize.php): each element as ['@' => attributes, '#' => text or
  [tag => [element, ...]]], here from Python's own XML parser, as xmlize has PHP's.
- the checks of `qformat_default::importprocess` (question/format.php) that the grade of
  every answer is one of `question_bank::fraction_options_full()` (match_grade_options,
  'error'), and the save-time checks of qtype_multichoice (at least two answers; a
  single-answer question needs an answer of 100%) and of qtype_numerical (each answer a
  number or '*', a numeric tolerance).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

RAW_FRACTIONS = (0.9, 0.8333333, 0.8, 0.75, 0.7, 0.6666667, 0.6, 0.5, 0.4, 0.3333333, 0.3, 0.25, 0.2, 0.1666667,
                 0.1428571, 0.125, 0.1111111, 0.1, 0.05)
FRACTION_OPTIONS_FULL = (1.0, *RAW_FRACTIONS, 0.0, *(-f for f in reversed(RAW_FRACTIONS)), -1.0)


class ImportError_(Exception):
    """What Moodle's import page reports instead of importing a question (or the file)."""


def xmlize(text: str) -> dict:
    """lib/xmlize.php's tree of the document: {root tag: element}."""
    root = ET.fromstring(text.encode("utf-8"))
    return {root.tag: _element(root)}


def _element(node: ET.Element) -> dict:
    children = list(node)
    if not children:
        return {"@": dict(node.attrib), "#": node.text or ""}
    grouped: dict[str, list] = {}
    for child in children:
        grouped.setdefault(child.tag, []).append(_element(child))
    return {"@": dict(node.attrib), "#": grouped}


def getpath(xml, path, default, istext=False, error=""):
    for index in path:
        if isinstance(xml, dict) and index in xml:
            xml = xml[index]
        elif isinstance(xml, list) and isinstance(index, int) and index < len(xml):
            xml = xml[index]
        else:
            if error:
                raise ImportError_(error)
            return default
    if istext:
        if not isinstance(xml, str):
            raise ImportError_("invalidxml")
        xml = xml.strip()
    return xml


def trans_single(name: str) -> int:
    name = name.strip()
    return 0 if name == "false" or not name else 1


def import_text_with_files(data, path, default="", default_format="html") -> dict:
    return {"text": getpath(data, [*path, "#", "text", 0, "#"], default, True),
            "format": getpath(data, [*path, "@", "format"], default_format)}


def import_headers(question: dict) -> dict:
    qo = {"name": getpath(question, ["#", "name", 0, "#", "text", 0, "#"], "", True, "xmlimportnoname"),
          "defaultmark": 1, "penalty": 0.3333333}
    text = import_text_with_files(question, ["#", "questiontext", 0])
    qo["questiontext"], qo["questiontextformat"] = text["text"], text["format"]
    feedback = import_text_with_files(question, ["#", "generalfeedback", 0], "", qo["questiontextformat"])
    qo["generalfeedback"] = feedback["text"]
    qo["defaultmark"] = float(getpath(question, ["#", "defaultgrade", 0, "#"], qo["defaultmark"]))
    qo["penalty"] = float(getpath(question, ["#", "penalty", 0, "#"], qo["penalty"]))
    if not qo["name"]:
        raise ImportError_("xmlimportnoname")
    return qo


def import_answer(answer: dict, with_answer_files: bool, default_format="html") -> dict:
    if with_answer_files:
        text = import_text_with_files(answer, [], "", default_format)
    else:
        text = {"text": getpath(answer, ["#", "text", 0, "#"], "", True), "format": "plain_text"}
    return {"answer": text, "feedback": import_text_with_files(answer, ["#", "feedback", 0], "", default_format),
            "fraction": float(getpath(answer, ["@", "fraction"], 0)) / 100}


def import_multichoice(question: dict) -> dict:
    qo = import_headers(question)
    qo["qtype"] = "multichoice"
    qo["single"] = trans_single(getpath(question, ["#", "single", 0, "#"], "true"))
    qo["shuffleanswers"] = trans_single(getpath(question, ["#", "shuffleanswers", 0, "#"], "false"))
    qo["answernumbering"] = getpath(question, ["#", "answernumbering", 0, "#"], "abc") or "abc"
    qo["answer"], qo["fraction"], qo["feedback"] = [], [], []
    for answer in question["#"].get("answer", []):
        ans = import_answer(answer, True, qo["questiontextformat"])
        qo["answer"].append(ans["answer"])
        qo["fraction"].append(ans["fraction"])
        qo["feedback"].append(ans["feedback"])
    return qo


def import_numerical(question: dict) -> dict:
    qo = import_headers(question)
    qo["qtype"] = "numerical"
    qo["answer"], qo["feedback"], qo["fraction"], qo["tolerance"] = [], [], [], []
    for answer in question["#"].get("answer", []):
        obj = import_answer(answer, False, qo["questiontextformat"])
        qo["answer"].append(obj["answer"]["text"])
        qo["feedback"].append(obj["feedback"])
        qo["tolerance"].append(getpath(answer, ["#", "tolerance", 0, "#"], 0))
        fraction = float(getpath(answer, ["@", "fraction"], 0)) / 100
        qo["fraction"].append(float(getpath(answer, ["#", "fraction", 0, "#"], fraction)))
    qo["unit"] = []
    units = getpath(question, ["#", "units", 0, "#", "unit"], [])
    if units:
        qo["multiplier"] = []
        for unit in units:
            qo["multiplier"].append(getpath(unit, ["#", "multiplier", 0, "#"], 1))
            qo["unit"].append(getpath(unit, ["#", "unit_name", 0, "#"], "", True))
    qo["unitgradingtype"] = getpath(question, ["#", "unitgradingtype", 0, "#"], 0)
    qo["unitpenalty"] = getpath(question, ["#", "unitpenalty", 0, "#"], 0.1)
    qo["showunits"] = getpath(question, ["#", "showunits", 0, "#"], None)
    qo["unitsleft"] = getpath(question, ["#", "unitsleft", 0, "#"], 0)
    if qo["showunits"] is None:  # format.php's default: units optional where there are units, else not used
        qo["showunits"] = 3 if not qo["unit"] else 0
    return qo


def import_category(question: dict) -> dict:
    return {"qtype": "category", "category": question["#"]["category"][0]["#"]["text"][0]["#"].strip()}


def import_question(question: dict) -> dict:
    kind = question["@"]["type"]
    if kind == "multichoice":
        return import_multichoice(question)
    if kind == "numerical":
        return import_numerical(question)
    if kind == "category":
        return import_category(question)
    raise ImportError_(f"xmltypeunsupported: {kind}")


def _is_numeric(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def validate(qo: dict) -> None:
    """importprocess's grade check, and the question type's own checks at saving."""
    if qo["qtype"] == "category":
        return
    for fraction in qo["fraction"]:
        if not any(abs(fraction - option) < 0.00001 for option in FRACTION_OPTIONS_FULL):
            raise ImportError_(f"invalidgrade: {fraction}")
    if qo["qtype"] == "multichoice":
        if len([a for a in qo["answer"] if a["text"].strip()]) < 2:
            raise ImportError_("notenoughanswers")
        if qo["single"] and max(qo["fraction"]) < 0.999:
            raise ImportError_("fractionsnomax")
    if qo["qtype"] == "numerical":
        for answer, tolerance in zip(qo["answer"], qo["tolerance"]):
            if answer != "*" and not _is_numeric(answer):
                raise ImportError_(f"notnumeric answer: {answer}")
            if not _is_numeric(str(tolerance)):
                raise ImportError_(f"notnumeric tolerance: {tolerance}")


def readquestions(text: str) -> list[dict]:
    """Every question of the file in its order, categories included, each checked as at import."""
    xml = xmlize(text)
    questions = [import_question(q) for q in xml["quiz"]["#"]["question"]]
    for qo in questions:
        validate(qo)
    return questions
