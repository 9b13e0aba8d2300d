"""Moodle's "download all submissions": a zip or a folder of it, into one
StudentSubmission per participant, with a plain note for everything awkward.

Naming (FORMATS.md): folder mode `Full Name_12345_assignsubmission_file/FILE`
(before Moodle 4.1 the folder ends in `_`), flat mode
`Full Name_12345_assignsubmission_file_FILE`, blind marking `Participant_12345_...`.
Underscores in names become spaces, so splitting on `_` is safe.

Team submissions (mod_assign's download, `get_student_prefix`: one folder a group, named
by the group) are `Group name_<group id>_assignsubmission_file...`, and
`Default group_assignsubmission_file...` (no id) for the students in no group. Such a
download is read as teams when a folder has no id, or when the caller knows it is one
(the grading worksheet has a Group column): each team is one StudentSubmission whose
participant_id is the group id ("0" for the default group, as Moodle numbers it).
"""

from __future__ import annotations

import io
import re
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from .. import catalogue
from ..ingest import MAX_SOURCE_BYTES

SUBMISSION = "keyframe_sample.cpp"
ENTRY = re.compile(r"^(?P<name>[^_]*)(?:_(?P<id>\d+))?_(?P<plugin>assign(?:submission|feedback)_[a-z]+)"
                   r"(?:_(?P<rest>.*))?$")
DEFAULT_TEAM_ID = "0"  # the group id of Moodle's default team (students in no group)
NUMBERED_COPY = re.compile(r"^keyframe[ _-]?sample[ _-]*(\(\d+\)|-\d+|_\d+|\s\d+)?\.cpp$", re.I)
# The bounds of one download, so that an archive made to explode (a zip bomb, nested
# zips, a million members) costs little. Only the content that can matter is kept: a
# .cpp (read as far as ingest needs to judge it) and a zip inside a submission (opened
# once: a zip inside that is listed, not opened) and the report PDF (as far as its check
# reads); of the rest, the names.
MAX_MEMBER_BYTES = MAX_SOURCE_BYTES + 1  # ingest refuses a bigger file; this much tells it so
KEPT_SUFFIXES = (".cpp", ".zip", ".pdf")
MAX_NESTED_ZIP_BYTES = 16 << 20  # a zip inside a submission, as packed (its directory is parsed whole)
MAX_PDF_BYTES = 16 << 20  # the report PDF (report_pdf.MAX_PDF_BYTES): one byte more says it is bigger
MAX_MEMBERS = 50_000  # of the whole download, nested zips included
MAX_PDFS_READ = 6  # a participant's PDFs whose content is kept (report_pdf reads each: a report, an appendix...)
MAX_KEPT_BYTES = 512 << 20  # all content kept from one download (200 reports of a few MiB fit)
MAX_SKIPPED_NOTES = 20  # files skipped for the bounds, named in the summary; the rest counted as one
MAX_NESTED_KEPT_BYTES = 24 << 20  # kept from a zip inside one submission (its program and its report)


class IntakeError(ValueError):
    """The input as a whole cannot be read (not a zip, a corrupt zip, no such folder)."""


@dataclass(frozen=True)
class StudentSubmission:
    """One participant's files, and the one to grade."""

    participant_id: str
    name: str  # "Participant" under blind marking
    folder: str  # the first path component, as Moodle named it (feedback goes back under it)
    files: dict[str, bytes] = field(default_factory=dict)  # path inside the folder -> content
    chosen: str | None = None  # which of files is graded
    notes: tuple[str, ...] = ()  # what was awkward, for the summary
    team: bool = False  # a group's submission: participant_id is the group id, name the group's

    @property
    def feedback_importable(self) -> bool:
        """Whether Moodle's feedback zip importer can reach this submission's students: the
        default team's folder has no id, and the importer skips students in no group."""
        return not (self.team and self.participant_id == DEFAULT_TEAM_ID)

    @property
    def source(self) -> bytes | None:
        """The bytes to grade, or None if there is nothing to grade."""
        return self.files.get(self.chosen) if self.chosen else None


def _zip_name(info: zipfile.ZipInfo) -> str:
    """A member's name; a zip without the UTF-8 flag made on Japanese Windows holds CP932."""
    if info.flag_bits & 0x800:
        return info.filename
    try:
        return info.filename.encode("cp437").decode("cp932")
    except (UnicodeEncodeError, UnicodeDecodeError):
        return info.filename


@dataclass
class IntakeBudget:
    """What one download may still cost, and what was skipped for it (for the summary)."""

    members: int = field(default_factory=lambda: MAX_MEMBERS)
    kept_bytes: int = field(default_factory=lambda: MAX_KEPT_BYTES)
    skipped: list[str] = field(default_factory=list)
    lang: str = "en"  # the language of the notes (the batch's)

    def take(self, name: str, data_size: int) -> bool:
        """Whether a member of ``data_size`` kept bytes still fits; if not, it is noted as skipped."""
        if self.members <= 0 or data_size > self.kept_bytes:
            self.skip(name)
            return False
        self.members -= 1
        self.kept_bytes -= data_size
        return True

    def skip(self, name: str) -> None:
        """Note a member left out for the download's bounds (the first MAX_SKIPPED_NOTES by name)."""
        if len(self.skipped) < MAX_SKIPPED_NOTES:
            self.skipped.append(catalogue.batch_word("skipped_bounds", self.lang, name=name, members=MAX_MEMBERS,
                                                     mib=MAX_KEPT_BYTES >> 20))
        elif len(self.skipped) == MAX_SKIPPED_NOTES:
            self.skipped.append(catalogue.batch_word("skipped_more", self.lang))

    def share(self, kept_bytes: int) -> "IntakeBudget":
        """A part of this budget, of at most ``kept_bytes`` (settle() gives back what it did not use)."""
        return IntakeBudget(self.members, min(self.kept_bytes, kept_bytes), lang=self.lang)

    def settle(self, part: "IntakeBudget", kept_bytes: int) -> None:
        """Charge this budget with what ``part`` (made by share(kept_bytes)) used."""
        self.kept_bytes -= min(self.kept_bytes, kept_bytes) - part.kept_bytes
        self.members = part.members
        self.skipped += part.skipped


def _kept(name: str) -> bool:
    return name.lower().endswith(KEPT_SUFFIXES)


def _add_member(members: dict[str, bytes], name: str, open_member, limit_of, budget: IntakeBudget) -> None:
    """One member of a download: a kept one read through open_member() only as far as its
    bound, any other by name (b""); skipped (and noted) past the download's bounds."""
    data = b""
    if _kept(name):
        if budget.members <= 0 or budget.kept_bytes <= 0:  # nothing is read (inflated) past the bounds
            budget.skip(name)
            return
        with open_member() as f:
            data = f.read(min(limit_of(name), budget.kept_bytes + 1))
    if budget.take(name, len(data)):
        members[name] = data


def _read_zip(source, what: str, budget: IntakeBudget, limit_of=None) -> dict[str, bytes]:
    """The members of a zip (a path or bytes), streamed: each kept member read only as far
    as its bound, the others by name (b"")."""
    limit_of = limit_of or ReadLimits(by_folder=False)
    try:
        with zipfile.ZipFile(io.BytesIO(source) if isinstance(source, bytes) else source) as archive:
            members: dict[str, bytes] = {}
            for info in archive.infolist():
                if not info.is_dir():
                    _add_member(members, _zip_name(info), lambda info=info: archive.open(info), limit_of, budget)
            return members
    except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, OSError, NotImplementedError, RuntimeError,
            ValueError) as e:
        raise IntakeError(catalogue.batch_word("not_a_zip", budget.lang, what=what, error=e)) from e


@dataclass(frozen=True)
class Download:
    """Every file of a Moodle download by its path inside it, and what was skipped reading it."""

    files: dict[str, bytes]
    budget: IntakeBudget


def read_input(path: Path, lang: str = "en") -> Download:
    """Every file of a Moodle download, zip or folder, by its path inside it (content only for
    what can matter, within the bounds above); what it says, in ``lang``."""
    budget = IntakeBudget(lang=lang)
    limits = ReadLimits()
    if path.is_dir():
        files: dict[str, bytes] = {}
        for p in sorted(path.rglob("*")):
            if p.is_file() and not p.is_symlink():
                _add_member(files, p.relative_to(path).as_posix(), lambda p=p: open(p, "rb"), limits, budget)
        return Download(files, budget)
    if not path.is_file():
        raise IntakeError(catalogue.batch_word("no_such_input", lang, path=path))
    return Download(_read_zip(path, str(path), budget, limits), budget)


class ReadLimits:
    """How far each kept member is read: a source as far as ingest needs, a zip or a PDF one
    byte past the size that is opened (so that a bigger one is seen to be bigger); and of
    PDFs only the first MAX_PDFS_READ of each participant's folder (``pdfs`` of a zip inside
    a submission), so that a folder of many large PDFs costs no more than a few."""

    def __init__(self, pdfs: int = MAX_PDFS_READ, by_folder: bool = True):
        self.pdfs, self.by_folder = pdfs, by_folder
        self.read: dict[str, int] = {}

    def __call__(self, name: str) -> int:
        lower = name.lower()
        if lower.endswith(".zip"):
            return MAX_NESTED_ZIP_BYTES + 1
        if lower.endswith(".pdf"):
            folder = name.split("/", 1)[0] if self.by_folder else ""
            self.read[folder] = self.read.get(folder, 0) + 1
            return MAX_PDF_BYTES + 1 if self.read[folder] <= self.pdfs else 0
        return MAX_MEMBER_BYTES


def group_submissions(files: dict[str, bytes], budget: IntakeBudget | None = None, teams: bool = False,
                      lang: str = "en") -> tuple[list[StudentSubmission], list[str]]:
    """Participants (or teams) and their files; and the paths that fit none (for the summary).
    ``budget`` is what the download may still cost (the zips inside submissions draw on it);
    ``teams`` says the download is of team submissions (else it is so if a folder has no id);
    the notes are in ``lang`` (``budget``'s, when given)."""
    by_id: dict[str, dict] = {}
    stray = []
    for path, data in sorted(files.items()):
        parts = PurePosixPath(path).parts
        # Some tools wrap the download in one more folder: look for Moodle's name at any depth.
        index = next((i for i, p in enumerate(parts) if ENTRY.match(p)), None)
        if index is None:
            stray.append(path)
            continue
        m = ENTRY.match(parts[index])
        inner = "/".join(parts[index + 1:])
        if not inner:  # flat mode: the file name follows the plugin
            inner = m.group("rest") or ""
        if m.group("plugin") != "assignsubmission_file" or not inner:
            continue  # online text and other plugins: nothing to grade
        pid = m.group("id") or DEFAULT_TEAM_ID
        entry = by_id.setdefault(pid, {"name": m.group("name"), "folder": parts[index], "files": {}})
        entry["files"][inner] = data
    teams = teams or DEFAULT_TEAM_ID in by_id
    students = [choose_file(StudentSubmission(pid, e["name"], _folder_name(e["folder"]), e["files"], team=teams),
                            budget or IntakeBudget(lang=lang))
                for pid, e in sorted(by_id.items(), key=lambda kv: int(kv[0]))]
    return students, stray


def _folder_name(first: str) -> str:
    """The 4.1-style folder for a participant's feedback, whatever the download's mode."""
    m = ENTRY.match(first)
    number = f"_{m.group('id')}" if m.group("id") else ""
    return f"{m.group('name')}{number}_{m.group('plugin')}"


def choose_file(student: StudentSubmission, budget: IntakeBudget | None = None) -> StudentSubmission:
    """Pick the file to grade: keyframe_sample.cpp, else a look-alike, else the only .cpp; open
    the zips inside the submission (once: a zip in such a zip is not opened). The notes are
    in the budget's language."""
    budget = budget or IntakeBudget()
    files, notes = dict(student.files), []
    lang = budget.lang

    def note(key: str, **facts) -> None:
        notes.append(catalogue.batch_word(key, lang, **facts))

    for name in [n for n in files if n.lower().endswith(".zip")]:
        if len(files[name]) > MAX_NESTED_ZIP_BYTES:
            note("zip_too_large", name=name, mib=MAX_NESTED_ZIP_BYTES >> 20)
            continue
        part = budget.share(MAX_NESTED_KEPT_BYTES)
        try:
            inner = _read_zip(files.pop(name), name, part)
        except IntakeError as e:
            notes.append(str(e))  # it names the zip
            continue
        finally:
            skipped_before = len(budget.skipped)
            budget.settle(part, MAX_NESTED_KEPT_BYTES)
        note("zip_opened", name=name)
        notes += budget.skipped[skipped_before:]
        nested = [k for k in inner if k.lower().endswith(".zip")]
        if nested:
            note("zip_in_zip", name=name, names=", ".join(sorted(nested)[:5]))
        files[name] = b""
        files.update({f"{name}/{k}": (b"" if k in nested else v) for k, v in inner.items()})
    cpp = [n for n in files if n.lower().endswith(".cpp") and "__MACOSX" not in n]
    base = {n: PurePosixPath(n).name for n in cpp}
    exact = [n for n in cpp if base[n] == SUBMISSION]
    same = [n for n in cpp if base[n].lower() == SUBMISSION]
    copies = [n for n in cpp if NUMBERED_COPY.match(base[n])]
    chosen = None
    if exact:
        chosen = exact[0]
    elif same:
        chosen = same[0]
        note("graded_case", chosen=chosen)
    elif copies:
        chosen = max(copies, key=lambda n: (int(re.sub(r"\D", "", base[n]) or 0), n))  # (10) is after (2)
        note("graded_copy", chosen=chosen)
    elif len(cpp) == 1:
        chosen = cpp[0]
        note("graded_only", chosen=chosen)
    elif cpp:
        defining = [n for n in cpp if b"InterpolateOrientationSlerp" in files[n]]
        chosen = defining[0] if defining else sorted(cpp)[0]
        note("graded_several", names=", ".join(sorted(cpp)), chosen=chosen)
    else:
        note("no_cpp", names=", ".join(sorted(files)) or catalogue.batch_word("no_files", lang))
    if chosen and len(cpp) > 1 and (exact or same or copies):  # else the note above names them all
        note("also_submitted", names=", ".join(sorted(set(cpp) - {chosen})))
    return StudentSubmission(student.participant_id, student.name, student.folder, files, chosen, tuple(notes),
                             student.team)
