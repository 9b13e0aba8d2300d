"""Moodle's "download all submissions": a zip or a folder of it, into one
StudentSubmission per participant, with a plain note for everything awkward.

Naming (FORMATS.md): folder mode `Full Name_12345_assignsubmission_file/FILE`
(before Moodle 4.1 the folder ends in `_`), flat mode
`Full Name_12345_assignsubmission_file_FILE`, blind marking `Participant_12345_...`.
Underscores in names become spaces, so splitting on `_` is safe.
"""

from __future__ import annotations

import io
import re
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

SUBMISSION = "keyframe_sample.cpp"
ENTRY = re.compile(r"^(?P<name>[^_]*)_(?P<id>\d+)_(?P<plugin>assign(?:submission|feedback)_[a-z]+)(?:_(?P<rest>.*))?$")
NUMBERED_COPY = re.compile(r"^keyframe[ _-]?sample[ _-]*(\(\d+\)|-\d+|_\d+|\s\d+)?\.cpp$", re.I)
MAX_MEMBER_BYTES = 16 << 20  # more than any source file; a bigger member is read only this far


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


def _read_zip(data: bytes, what: str) -> dict[str, bytes]:
    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
        members = {}
        for info in archive.infolist():
            if info.is_dir():
                continue
            with archive.open(info) as f:
                members[_zip_name(info)] = f.read(MAX_MEMBER_BYTES + 1)
        return members
    except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, OSError, NotImplementedError) as e:
        raise IntakeError(f"{what} is not a readable zip file ({e})") from e


def read_input(path: Path) -> dict[str, bytes]:
    """Every file of a Moodle download, zip or folder, by its path inside it."""
    if path.is_dir():
        return {p.relative_to(path).as_posix(): p.read_bytes()[: MAX_MEMBER_BYTES + 1]
                for p in sorted(path.rglob("*")) if p.is_file()}
    if not path.is_file():
        raise IntakeError(f"{path} does not exist")
    return _read_zip(path.read_bytes(), str(path))


def group_submissions(files: dict[str, bytes]) -> tuple[list[StudentSubmission], list[str]]:
    """Participants and their files; and the paths that fit no participant (for the summary)."""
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
        entry = by_id.setdefault(m.group("id"), {"name": m.group("name"), "folder": parts[index], "files": {}})
        entry["files"][inner] = data
    students = [choose_file(StudentSubmission(pid, e["name"], _folder_name(e["folder"]), e["files"]))
                for pid, e in sorted(by_id.items(), key=lambda kv: int(kv[0]))]
    return students, stray


def _folder_name(first: str) -> str:
    """The 4.1-style folder for a participant's feedback, whatever the download's mode."""
    m = ENTRY.match(first)
    return f"{m.group('name')}_{m.group('id')}_{m.group('plugin')}"


def choose_file(student: StudentSubmission) -> StudentSubmission:
    """Pick the file to grade: keyframe_sample.cpp, else a look-alike, else the only .cpp; open nested zips."""
    files, notes = dict(student.files), []
    for name in [n for n in files if n.lower().endswith(".zip")]:
        try:
            inner = _read_zip(files[name], name)
        except IntakeError as e:
            notes.append(f"{name}: {e}")
            continue
        notes.append(f"{name}: opened the zip inside the submission")
        files.update({f"{name}/{k}": v for k, v in inner.items()})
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
        notes.append(f"graded {chosen} (the name's case differs from keyframe_sample.cpp)")
    elif copies:
        chosen = sorted(copies)[-1]
        notes.append(f"graded {chosen} (not named keyframe_sample.cpp)")
    elif len(cpp) == 1:
        chosen = cpp[0]
        notes.append(f"graded {chosen}, the only .cpp file (not named keyframe_sample.cpp)")
    elif cpp:
        defining = [n for n in cpp if b"InterpolateOrientationSlerp" in files[n]]
        chosen = defining[0] if defining else sorted(cpp)[0]
        notes.append(f"several .cpp files ({', '.join(sorted(cpp))}); graded {chosen}")
    else:
        notes.append("no .cpp file in the submission (" + (", ".join(sorted(files)) or "empty") + ")")
    if chosen and len(cpp) > 1 and not any("several" in n for n in notes):
        notes.append(f"also submitted: {', '.join(sorted(set(cpp) - {chosen}))}")
    return StudentSubmission(student.participant_id, student.name, student.folder, files, chosen, tuple(notes))
