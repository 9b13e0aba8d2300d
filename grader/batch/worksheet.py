"""Moodle's grading worksheet: read as people save it (any encoding and separator
Moodle's upload form offers), filled with each participant's grade and feedback comment,
written as Moodle reads it best."""

from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass
from pathlib import Path

from .. import catalogue
from .intake import DEFAULT_TEAM_ID
from .outputs import REPORT_NAME
from .store import StoredResult


def feedback_comment(r: StoredResult) -> str:
    """The short feedback text for the worksheet's comments column, in the result's language:
    the score, each part's, and what went wrong by its titles (never the codes); first, a
    program that freezes or crashes when run (the result's ``warning``)."""
    result = r.result
    lang = result.get("lang", "en") if result.get("lang") in catalogue.LANGS else "en"
    if r.status == "compile_error":  # every part is 0 for one reason: say it, not seven zeros
        line = (result.get("compile_error") or {}).get("line") if isinstance(result.get("compile_error"), dict) else None
        return catalogue.phrase("feedback_compile", lang, score=r.score, max_score=r.max_score, report=REPORT_NAME,
                                where=catalogue.phrase("feedback_compile_line", lang, line=line) if line else "")
    parts = [f"{p['title']} {p['score']:g}/{p['max_score']:g}" for p in result["parts"] if p["max_score"]]
    found = [str(result["stubs_message"]).rstrip("。.")] if result.get("stubs_message") else []  # the stubs, in one line
    stubs = set(result.get("stub_parts") or ())
    for p in result["parts"]:
        for d in p["diagnoses"] if p.get("id") not in stubs else ():
            title = catalogue.phrase("diagnosis_heading", lang, part=p["title"], title=d.get("title", d["code"]))
            if title not in found:
                found.append(title)
    comment = catalogue.phrase("feedback_comment", lang, score=r.score, max_score=r.max_score,
                               parts=("、" if lang == "ja" else ", ").join(parts),
                               status="" if r.status == "graded" else catalogue.phrase(
                                   "feedback_status", lang, status=catalogue.status_title(r.status, lang)),
                               found="".join(catalogue.phrase("feedback_found", lang, title=f) for f in found),
                               report=REPORT_NAME)
    warning = str(result.get("warning") or "")
    return f"{warning}{'' if lang == 'ja' else ' '}{comment}" if warning else comment


WORKSHEET_SEPARATORS = (",", ";", "\t", ":")  # those Moodle's upload form offers (csv_import_reader)


@dataclass(frozen=True)
class WorksheetWords:
    """A worksheet's headers and its hidden users' prefix, in the language of the teacher who
    downloaded it: Moodle writes them, and matches them on upload, with get_string() in that
    user's language (assign's recordid, gradenoun, maxgrade, lastmodifiedgrade, feedback
    comments, editgrade-locked, hiddenuser; Moodle 4.1's en and ja language packs)."""

    identifier: str
    grade: str
    maximum: str
    modified: str
    comments: str
    changeable: str
    participant: str

    @property
    def needed(self) -> set[str]:
        """The headers a worksheet must have to be filled."""
        return {self.identifier, self.grade, self.maximum, self.modified}


MOODLE_WORDS = (
    WorksheetWords("Identifier", "Grade", "Maximum Grade", "Last modified (grade)", "Feedback comments",
                   "Grade can be changed", "Participant"),
    WorksheetWords("ID", "評点", "最大評点", "最終更新日時 (評定)", "フィードバックコメント", "評点変更可", "参加者"),
)


@dataclass(frozen=True)
class Worksheet:
    """A grading worksheet as a person saved it: its rows, and how it was written."""

    rows: list[list[str]]
    encoding: str  # what it was read as: utf-8, utf-16 or cp932
    separator: str
    newline: str
    words: WorksheetWords = MOODLE_WORDS[0]  # the language of its headers


def _decoded(raw: bytes) -> tuple[str, str] | None:
    """(text, encoding): UTF-8 (with or without BOM), UTF-16 (with BOM), else CP932 (Excel on
    Japanese Windows); None if it is none of them."""
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        try:
            return raw.decode("utf-16"), "utf-16"
        except UnicodeDecodeError:
            return None
    for encoding in ("utf-8-sig", "cp932"):
        try:
            return raw.decode(encoding), encoding.replace("-sig", "")
        except UnicodeDecodeError:
            continue
    return None


def read_worksheet(raw: bytes, lang: str = "en") -> Worksheet | str:
    """The worksheet, or why it cannot be one (a sentence for the summary, in ``lang``): any
    encoding and separator Moodle's upload form offers, CRLF or LF; its separator is the one
    whose header has Moodle's columns."""
    decoded = _decoded(raw)
    if decoded is None:
        return catalogue.batch_word("sheet_not_text", lang)
    text, encoding = decoded
    newline = "\r\n" if "\r\n" in text else "\n"
    first = text.split("\n", 1)[0]
    for separator in WORKSHEET_SEPARATORS:
        header = {h.strip() for h in next(csv.reader([first], delimiter=separator), [])}
        words = next((w for w in MOODLE_WORDS if w.needed <= header), None)
        if words is not None:
            rows = [[cell for cell in row] for row in csv.reader(io.StringIO(text), delimiter=separator)]
            rows[0] = [h.strip() for h in rows[0]]
            return Worksheet(rows, encoding, separator, newline, words)
    if not text.strip():
        return catalogue.batch_word("sheet_empty", lang)
    needed = MOODLE_WORDS[catalogue.LANGS.index(lang)].needed  # as a Moodle in the batch's language heads them
    return catalogue.batch_word("sheet_not_moodle", lang, columns=", ".join(sorted(needed)))


SEPARATOR_WORDS = {",": "sep_comma", ";": "sep_semicolon", "\t": "sep_tab", ":": "sep_colon"}  # batch words
# A team assignment's worksheet has the member's group in a column of its own (gradingtable.php,
# col_team), headed by the site's 'submissionteam' string; a member in no group reads
# 'defaultteam'. Both in the languages the course's Moodle is likely in.
GROUP_COLUMNS = ("Group", "グループ")
DEFAULT_TEAM_NAMES = ("Default group", "デフォルトグループ")
FILE_NAME_UNSAFE = re.compile(r"[\x00-\x1f\x7f&<>\"`|':\\/]")  # clean_param(PARAM_FILE), moodlelib.php


def group_folder_name(group: str) -> str:
    """A group's name as its download folder spells it (mod_assign's get_student_prefix:
    underscores become spaces, then clean_filename)."""
    return FILE_NAME_UNSAFE.sub("", group.replace("_", " "))


def group_column(header: list[str]) -> str | None:
    """The header of the worksheet's Group column, if it is a team assignment's worksheet."""
    return next((h for h in GROUP_COLUMNS if h in header), None)


def worksheet_has_teams(source: Path) -> bool:
    """Whether the worksheet is a team assignment's (so the download's folders are groups)."""
    sheet = read_worksheet(source.read_bytes())
    return not isinstance(sheet, str) and group_column(sheet.rows[0]) is not None


def _team_results(results: list[StoredResult]) -> dict[str, StoredResult | None]:
    """A team's result by its folder's group name (None where two groups share a name)."""
    by_name: dict[str, StoredResult | None] = {}
    for r in results:
        if r.team:
            by_name[r.name] = None if r.name in by_name else r
    return by_name


@dataclass(frozen=True)
class FilledWorksheet:
    """What filling a worksheet did: the lines for the summary, and the separator the copy was
    written with (None if none was written)."""

    notes: list[str]
    separator: str | None


def fill_worksheet(source: Path, results: list[StoredResult], target: Path, lang: str = "en") -> FilledWorksheet:
    """A copy of Moodle's grading worksheet with Grade and Feedback comments filled.

    Read as it was saved (read_worksheet: any encoding and separator, never a crash: what
    cannot be read is said), written as Moodle reads it best: UTF-8 with a BOM, the same
    columns in the same order and the same separator (the summary says which to choose at
    upload). Everything else is kept, notably `Last modified (grade)`: Moodle skips a row
    whose grade was changed in Moodle after that time (+60 s), which protects a later manual
    grade. The grade is scaled to the row's `Maximum Grade`. Rows that match no submission
    are listed. The lines for the summary are in ``lang``.
    """
    def word(key: str, **facts) -> str:
        return catalogue.batch_word(key, lang, **facts)

    sheet = read_worksheet(source.read_bytes(), lang)
    if isinstance(sheet, str):
        return FilledWorksheet([word("sheet_not_filled", name=source.name, why=sheet)], None)
    rows, header, words = sheet.rows, sheet.rows[0], sheet.words
    col = {name: header.index(name) for name in header}
    by_id = {r.participant_id: r for r in results if not r.team}
    teams, team_column = _team_results(results), group_column(header)
    default_team = next((r for r in results if r.team and r.participant_id == DEFAULT_TEAM_ID), None)
    if teams and team_column is None:
        return FilledWorksheet([word("sheet_no_group", name=source.name)], None)
    notes, filled, unmatched = [], 0, []
    for number, row in enumerate(rows[1:], 2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) < len(header):
            notes.append(word("sheet_short_row", name=source.name, number=number, count=len(row), header=len(header)))
            continue
        identifier = row[col[words.identifier]]
        pid = identifier.replace(words.participant, "").strip()
        if teams:  # each member's row takes the group's result
            group = row[col[team_column]].strip()
            r = default_team if group in DEFAULT_TEAM_NAMES else teams.get(group_folder_name(group))
            if r is None and group_folder_name(group) in teams:
                notes.append(word("sheet_two_groups", identifier=identifier.strip(), group=group))
                continue
        else:
            r = by_id.get(pid)
        if r is None or not r.is_a_grade:
            unmatched.append(identifier.strip() or word("sheet_line", number=number))
            continue  # nothing gradable was submitted: the row stays as it was (no grade), for the marker
        try:
            maximum = float(row[col[words.maximum]].replace(",", "."))
        except ValueError:
            notes.append(word("sheet_no_maximum", pid=pid, maximum=words.maximum))
            continue
        grade = round(r.score / r.max_score * maximum, 2) if r.max_score else 0.0
        row[col[words.grade]] = f"{grade:.2f}"
        if words.comments in col:
            row[col[words.comments]] = feedback_comment(r)
        if col.get(words.changeable) is not None and row[col[words.changeable]].strip().lower() in ("no", "いいえ"):
            notes.append(word("sheet_locked", pid=pid))
        filled += 1
    out = io.StringIO()
    csv.writer(out, delimiter=sheet.separator, lineterminator=sheet.newline).writerows(rows)
    target.write_bytes(b"\xef\xbb\xbf" + out.getvalue().encode("utf-8"))
    notes.append(word("sheet_written", name=target.name, encoding=sheet.encoding.upper(),
                      separator=word(SEPARATOR_WORDS[sheet.separator])))
    if unmatched:
        notes.append(word("sheet_unmatched", count=len(unmatched),
                          rows=", ".join(unmatched[:20]) + (", ..." if len(unmatched) > 20 else "")))
    return FilledWorksheet(notes, sheet.separator)
