"""Moodle's importers of a batch's two uploads, ported from Moodle's PHP line by line, over a
small model of an assignment's grade records, so that a test can upload kfgrade's
worksheet and feedback zip in the order kfgrade prints and see what Moodle would take.

Ported (moodle/moodle, the commits the search index holds):
- `csv_import_reader::load_csv_content`, `get_delimiter`: lib/csvlib.class.php @ 3536435e6ab8
- `assignfeedback_offline_grade_importer` (init, next): mod/assign/feedback/offline/importgradeslib.php
  @ 8d532487fb65
- `assign_feedback_offline::process_import_grades`: mod/assign/feedback/offline/locallib.php @ 8d532487fb65
- `assignfeedback_file_zip_importer` (is_valid_filename_for_import, get_participant_mapping,
  is_file_modified, import_zip_files): mod/assign/feedback/file/importziplib.php @ 3769c65a9703

What the model stands in for: the users and their groups (`list_participants`,
`get_submission_group`, `get_uniqueid_for_user`), grade records (`get_user_grade`,
`update_grade`, `notify_grade_modified`, which dates a record now) and the comments and
feedback files kept per grade. get_string() is the site's language pack, English (`Identifier`,
`Grade`, `Last modified (grade)`, `Feedback comments`, a hidden user `Participant `) or
Japanese (lang/ja/assign.php and moodle.php of Moodle's language packs: `ID`, `評点`,
`最終更新日時 (評定)`, `フィードバックコメント`, `参加者`), as the teacher's language decides.
"""

from __future__ import annotations

import csv
import io
import re
import zipfile
from dataclasses import dataclass, field

from dateutil import parser as date_parser

# get_string('gradenoun'), ('recordid', 'assign'), ('lastmodifiedgrade', 'assign'),
# ('hiddenuser', 'assign') and assignfeedback_comments' editor field description, by language
STRINGS = {
    "en": {"grade": "Grade", "id": "Identifier", "modified": "Last modified (grade)", "hiddenuser": "Participant ",
           "comments": "Feedback comments"},
    "ja": {"grade": "評点", "id": "ID", "modified": "最終更新日時 (評定)", "hiddenuser": "参加者",
           "comments": "フィードバックコメント"},
}
STR_GRADE, STR_ID, STR_MODIFIED, STR_HIDDENUSER, COMMENTS_FIELD = (
    STRINGS["en"][k] for k in ("grade", "id", "modified", "hiddenuser", "comments"))


class ImportError_(Exception):
    """What Moodle's upload page shows instead of importing (invalidgradeimport, csvweirdcolumns)."""


@dataclass
class User:
    id: int
    unique_id: int  # the participant id of the download and the worksheet
    group_id: int | None = None  # the one group a team assignment counts (None: the default team)


@dataclass
class GradeRecord:
    id: int
    grade: float | None = None
    timemodified: float = 0.0
    comment: str = ""
    files: dict[str, bytes] = field(default_factory=dict)


@dataclass
class Assignment:
    """The state the importers read and change; ``now`` is Moodle's time()."""

    users: list[User]
    max_grade: float = 100.0
    teamsubmission: bool = False
    locked: set[int] = field(default_factory=set)  # grading_disabled
    now: float = 1_800_000_000.0
    grades: dict[int, GradeRecord] = field(default_factory=dict)
    submitted: dict[int, dict[str, bytes]] = field(default_factory=dict)  # a (team's first) user's submission files

    def get_user_grade(self, user_id: int, create: bool) -> GradeRecord | None:
        if user_id not in self.grades and create:
            self.grades[user_id] = GradeRecord(id=len(self.grades) + 1, timemodified=self.now)
        return self.grades.get(user_id)

    def notify_grade_modified(self, grade: GradeRecord) -> None:
        grade.timemodified = self.now

    def get_user_id_for_uniqueid(self, unique: str) -> int | None:
        return next((u.id for u in self.users if str(u.unique_id) == unique.strip()), None)


# --- lib/csvlib.class.php -------------------------------------------------------------

def get_delimiter(name: str) -> str:
    return {"colon": ":", "semicolon": ";", "tab": "\t", "comma": ","}.get(name, ",")


def load_csv_content(content: bytes, encoding: str, delimiter_name: str) -> list[list[str]]:
    """The rows, or ImportError_ as load_csv_content's error: a row of another column count
    than the header rejects the whole file."""
    text = content.decode(encoding)  # core_text::convert($content, $encoding, 'utf-8')
    text = text[1:] if text.startswith("\ufeff") else text  # core_text::trim_utf8_bom
    text = re.sub(r"\r\n?", "\n", text)
    text = text.strip(" \n\r\x00\x0b") if delimiter_name == "tab" else text.strip(" \t\n\r\x00\x0b")
    columns = []
    for row in csv.reader(io.StringIO(text), delimiter=get_delimiter(delimiter_name)):
        if row:  # fgetcsv gives [null] for an empty line, which is dropped
            columns.append(row)
    if not columns:
        raise ImportError_("csvemptyfile")
    for row in columns:
        if len(row) != len(columns[0]):
            raise ImportError_("csvweirdcolumns")
    return columns


def strtotime(text: str) -> float | bool:
    """PHP's strtotime for the dates Moodle writes (userdate); False where it gives false."""
    try:
        return date_parser.parse(text).timestamp()
    except (ValueError, OverflowError):
        return False


def unformat_float(text: str):
    """unformat_float($value) as the import calls it (an English site: the decimal point is '.')."""
    text = text.strip()
    if text == "":
        return None
    text = text.replace(" ", "")
    try:
        return float(text)
    except ValueError:
        return 0.0  # (float) of a non-numeric string


# --- mod/assign/feedback/offline -----------------------------------------------------

@dataclass
class ImportCounts:
    grades_updated: int = 0
    feedback_updated: int = 0
    imported: list[int] = field(default_factory=list)  # user ids whose grade was set, in the file's order
    stale: list[int] = field(default_factory=list)  # user ids skipped because Moodle's record is newer


def import_worksheet(assignment: Assignment, content: bytes, encoding: str = "utf-8",
                     separator: str = "comma", ignoremodified: bool = False, lang: str = "en") -> ImportCounts:
    """process_import_grades over the grade importer's init() and next(), get_string() in ``lang``."""
    strings = STRINGS[lang]
    rows = load_csv_content(content, encoding, separator)
    columns = rows[0]
    gradeindex = idindex = modifiedindex = -1
    feedbackindex = None
    for index, column in enumerate(columns):
        if column == strings["comments"]:
            feedbackindex = index
        if column == strings["grade"]:
            gradeindex = index
        if column == strings["id"]:
            idindex = index
        if column == strings["modified"]:
            modifiedindex = index
    if idindex < 0 or gradeindex < 0 or modifiedindex < 0:
        raise ImportError_("invalidgradeimport")
    valid = {u.id: u for u in assignment.users}
    counts = ImportCounts()
    for record in rows[1:]:
        unique = record[idindex][len(strings["hiddenuser"]):]
        user_id = assignment.get_user_id_for_uniqueid(unique)
        if user_id is None or user_id not in valid:
            continue
        grade_text = record[gradeindex]
        modified = strtotime(record[modifiedindex])
        modified = 0 if modified is False else modified
        # `if (!empty($details['index']))`: a comments column at index 0 is never read
        feedback = record[feedbackindex] if feedbackindex else None
        usergrade = assignment.get_user_grade(user_id, False)
        grade = unformat_float(grade_text)
        stale = bool(usergrade and usergrade.timemodified > modified + 60)
        skip = False
        if usergrade and usergrade.grade == grade:
            skip = True
        elif grade is None or grade < 0:
            skip = True
        elif not ignoremodified and stale:
            skip = True
            counts.stale.append(user_id)
        elif user_id in assignment.locked:
            skip = True
        elif assignment.max_grade > -1 and (grade < 0 or grade > assignment.max_grade):
            skip = True
        if not skip:
            record_ = assignment.get_user_grade(user_id, True)
            record_.grade = grade
            assignment.notify_grade_modified(record_)
            counts.grades_updated += 1
            counts.imported.append(user_id)
        if (ignoremodified or not stale) and feedback is not None:
            old = usergrade.comment if usergrade else ""
            if feedback != old:
                counts.feedback_updated += 1
                record_ = assignment.get_user_grade(user_id, True)
                assignment.notify_grade_modified(record_)
                record_.comment = feedback
    return counts


# --- mod/assign/feedback/file/importziplib.php ---------------------------------------

def participant_mapping(assignment: Assignment) -> dict[int, list[User]]:
    participants: dict[int, list[User]] = {}
    for user in assignment.users:
        if assignment.teamsubmission:
            if user.group_id is None:
                continue
            participants.setdefault(user.group_id, []).append(user)
        else:
            participants[user.unique_id] = [user]
    return participants


def valid_filename_for_import(path: str, participants: dict[int, list[User]]):
    """(users, filename) for a file of the zip, or None."""
    name = path.rsplit("/", 1)[-1]
    if path.endswith("/") or name.startswith((".", "~")):
        return None
    pathparts = path.split("/")
    while pathparts:
        info = pathparts.pop(0).split("_", 4)
        if len(info) < 4:
            continue
        participant = info[1]
        if not re.fullmatch(r"\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?", participant):  # is_numeric
            continue
        users = participants.get(int(float(participant)))
        if not users:
            continue
        if f"{info[2]}_{info[3]}" not in ("assignsubmission_file", "assignsubmission_onlinetext",
                                           "assignfeedback_file", "assignfeedback_comments"):
            continue  # get_plugin_by_type found no such plugin
        pathparts.insert(0, info[4] if len(info) > 4 else "")
        return users, f"{info[2]}_{info[3]}", "/".join(pathparts)
    return None


def file_modified(assignment: Assignment, users: list[User], plugin: str, filename: str, data: bytes) -> bool:
    """is_file_modified: compared with the files of the plugin the folder names (a download's
    folder names the submission plugin, so with what the student submitted)."""
    user = users[0]
    if plugin.startswith("assignsubmission"):
        files = assignment.submitted.get(user.id)
    elif plugin.startswith("assignfeedback"):
        grade = assignment.grades.get(user.id)
        files = grade.files if grade else None
    else:
        return False
    if files is None:
        return True
    if filename in files:
        return files[filename] != data
    return True


def import_feedback_zip(assignment: Assignment, zipped: bytes) -> dict[int, list[str]]:
    """import_zip_files: the feedback files each user got, by user id."""
    participants = participant_mapping(assignment)
    given: dict[int, list[str]] = {}
    with zipfile.ZipFile(io.BytesIO(zipped)) as z:
        for info in z.infolist():
            if info.is_dir():
                continue
            found = valid_filename_for_import(info.filename, participants)
            if found is None:
                continue
            users, plugin, filename = found
            data = z.read(info)
            if not file_modified(assignment, users, plugin, filename, data):
                continue
            for user in users:
                grade = assignment.get_user_grade(user.id, True)
                grade.files[filename.rsplit("/", 1)[-1]] = data
                given.setdefault(user.id, []).append(filename)
                assignment.notify_grade_modified(grade)
    return given
