"""A made-up class, as Moodle's "download all submissions" zip and grading worksheet,
built from the corpus: the test data of the batch."""

from __future__ import annotations

import csv
import io
import zipfile
from pathlib import Path

from corpus_entries import corpus_entries

NAMES = ["Taro Yamada", "山田 花子", "Ken Sato", "佐藤 健", "Yuki Tanaka", "Aiko Suzuki", "Hiro Ito", "Mei Kato"]
FIRST_ID = 12000


class _Cp932Name(zipfile.ZipInfo):
    """A member name as an old Windows zip tool writes it: CP932 bytes, no UTF-8 flag."""

    def _encodeFilenameFlags(self):
        return self.filename.encode("cp932"), self.flag_bits & ~0x800


def _member(z: zipfile.ZipFile, name: str, data: bytes, cp932_name: bool = False) -> None:
    info = (_Cp932Name if cp932_name else zipfile.ZipInfo)(name, date_time=(2026, 12, 1, 12, 0, 0))
    info.compress_type = zipfile.ZIP_DEFLATED
    z.writestr(info, data)


def make_class(path: Path, count: int, awkward: bool = True) -> dict[str, str]:
    """Write the zip; return participant id -> the corpus entry (or awkward case) each got."""
    entries = [e for e in corpus_entries() if not e.name.startswith("compile_")] + \
              [e for e in corpus_entries() if e.name.startswith("compile_")]
    given = {}
    with zipfile.ZipFile(path, "w") as z:
        for i in range(count):
            pid = str(FIRST_ID + i)
            name = NAMES[i % len(NAMES)] + ("" if i < len(NAMES) else f" {i}")
            entry = entries[i % len(entries)]
            source = entry.source().encode("utf-8")
            folder = f"{name}_{pid}_assignsubmission_file"
            case = i % 10 if awkward else 0
            given[pid] = entry.name
            if case == 1:  # before Moodle 4.1
                _member(z, f"{folder}_/keyframe_sample.cpp", source)
            elif case == 2:  # flat mode
                _member(z, f"{folder}_keyframe_sample.cpp", source)
            elif case == 3:  # blind marking
                _member(z, f"Participant_{pid}_assignsubmission_file/KeyFrame_Sample.cpp", source)
            elif case == 4:
                _member(z, f"{folder}/keyframe_sample (1).cpp", source)
            elif case == 5:  # several .cpp files
                _member(z, f"{folder}/keyframe_sample.cpp", source)
                _member(z, f"{folder}/scratch.cpp", b"int scratch() { return 0; }\n")
            elif case == 6:  # a zip inside
                inner = io.BytesIO()
                with zipfile.ZipFile(inner, "w") as iz:
                    iz.writestr("report/keyframe_sample.cpp", source)
                _member(z, f"{folder}/提出物.zip", inner.getvalue(), cp932_name=True)
            elif case == 7 and i >= 10:  # no file at all, only a report
                _member(z, f"{folder}/レポート.pdf", b"%PDF-1.4 not a program", cp932_name=True)
                given[pid] = "missing"
            elif case == 8 and i >= 10:  # a corrupt zip
                _member(z, f"{folder}/keyframe.zip", b"PK\x03\x04 broken")
                given[pid] = "missing"
            else:
                _member(z, f"{folder}/keyframe_sample.cpp", source)
        _member(z, "__MACOSX/._junk", b"junk")
    return given


def make_class_of(path: Path, sources: list[bytes]) -> list[str]:
    """Write a download of these files, one keyframe_sample.cpp a student in Moodle 4.1's
    folder mode; return the participant ids, in order."""
    ids = [str(FIRST_ID + i) for i in range(len(sources))]
    with zipfile.ZipFile(path, "w") as z:
        for i, (pid, source) in enumerate(zip(ids, sources)):
            _member(z, f"{NAMES[i % len(NAMES)]}_{pid}_assignsubmission_file/keyframe_sample.cpp", source)
    return ids


WORKSHEET_HEADERS = {  # as Moodle 4.1 writes them in the downloading teacher's language
    "en": ["Identifier", "Full name", "Email address", "Status", "Grade", "Maximum Grade", "Grade can be changed",
           "Last modified (submission)", "Last modified (grade)", "Feedback comments"],
    "ja": ["ID", "フルネーム", "メールアドレス", "ステータス", "評点", "最大評点", "評点変更可", "最終更新日時 (提出)",
           "最終更新日時 (評定)", "フィードバックコメント"],
}
WORKSHEET_CELLS = {  # hidden user, status, "yes", a submission's date
    "en": ("Participant {pid}", "Submitted for grading", "Yes", "Monday, 30 November 2026, 10:00 AM"),
    "ja": ("参加者{pid}", "評定のために提出済み", "はい", "2026年 11月 30日(月曜日) 10:00"),
}


def make_worksheet(path: Path, participant_ids: list[str], maximum: float = 10.0, lang: str = "en") -> None:
    """Moodle's grading worksheet for those participants (UTF-8 with BOM), as a teacher whose
    Moodle speaks ``lang`` downloads it."""
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\r\n")
    w.writerow(WORKSHEET_HEADERS[lang])
    hidden, status, yes, submitted = WORKSHEET_CELLS[lang]
    for pid in participant_ids:
        w.writerow([hidden.format(pid=pid), f"Student {pid}", f"s{pid}@example.ac.jp", status, "",
                    f"{maximum:.2f}", yes, submitted, "-", ""])
    path.write_bytes(b"\xef\xbb\xbf" + out.getvalue().encode("utf-8"))
