"""The batch's worksheet and feedback zip uploaded through Moodle's own importers
(tests/moodle_importers.py, ported from Moodle's PHP with the files and commits named
there), in the order the batch prints: every graded row is imported, every feedback file
reaches its student; and team submissions, graded once a group, reach every member."""

from __future__ import annotations

import csv
import io
import re
import zipfile

import pytest

from conftest import PROJECT, kfgrade
from corpus_entries import corpus_entries
from moodle_importers import Assignment, ImportError_, User, import_feedback_zip, import_worksheet, load_csv_content

SEPARATOR_WORDS = {"comma": "comma", "semicolon": "semicolon", "tab": "tab", "colon": "colon"}


def printed_steps(stdout: str) -> list[str]:
    """The numbered upload steps the batch printed, in their order."""
    block = stdout[stdout.index("To put these into Moodle, in this order:"):]
    return re.findall(r"^\s+\d+\. (.*)$", block, flags=re.M)


def upload(assignment: Assignment, out, stdout: str, steps: list[str], ignoremodified: bool = False):
    """Do the printed steps (or others given) through Moodle's importers, as the page's form
    would be set from what the batch printed (encoding UTF-8, its separator)."""
    separator = re.search(r"separator (\w+)", stdout).group(1)
    done = {}
    for step in steps:
        assignment.now += 30  # a person at a browser
        if "worksheet.csv" in step:
            assert "encoding UTF-8" in step
            done["worksheet"] = import_worksheet(assignment, (out / "worksheet.csv").read_bytes(), "utf-8",
                                                 SEPARATOR_WORDS[separator], ignoremodified)
        elif "feedback.zip" in step:
            done["zip"] = import_feedback_zip(assignment, (out / "feedback.zip").read_bytes())
    return done


def worksheet_rows(out) -> list[dict]:
    return list(csv.DictReader(io.StringIO((out / "worksheet.csv").read_bytes().decode("utf-8-sig"))))


@pytest.mark.slow
def test_the_printed_order_imports_every_graded_row_and_every_report(class_of_200):
    """Broken copies tried: with the steps printed the other way round, 0 of the graded
    rows import (each is stale); with a header renamed, the import is refused."""
    folder, given, result = class_of_200
    out = folder / "out"
    steps = printed_steps(result.stdout)
    assert [("worksheet.csv" in s, "feedback.zip" in s) for s in steps] == [(True, False), (False, True)]
    users = [User(id=1000 + i, unique_id=int(pid)) for i, pid in enumerate(given)]
    moodle = Assignment(users, max_grade=10.0)
    done = upload(moodle, out, result.stdout, steps)

    rows = worksheet_rows(out)
    graded = [r for r in rows if r["Grade"]]
    assert len(graded) == sum(1 for e in given.values() if e != "missing") > 150
    by_unique = {u.unique_id: u.id for u in users}
    # every graded row imported, in the worksheet's order, with its grade and its comment
    assert done["worksheet"].imported == [by_unique[int(r["Identifier"].split()[1])] for r in graded]
    for r in graded:
        record = moodle.grades[by_unique[int(r["Identifier"].split()[1])]]
        assert record.grade == pytest.approx(float(r["Grade"])) and record.comment == r["Feedback comments"]
    # and every participant's report reached that participant
    assert sorted(done["zip"]) == sorted(u.id for u in users)
    # (the importer's filename keeps the folder's empty tail: "/kfgrade_report.html")
    assert all([f.rsplit("/", 1)[-1] for f in files] == ["kfgrade_report.html"] for files in done["zip"].values())
    assert all(moodle.grades[u.id].files["kfgrade_report.html"].startswith(b"<!DOCTYPE html>") for u in users)

    # the other way round is what the steps warn against: every row is stale, and "ignore
    # modified" (the printed remedy) imports them all
    reversed_moodle = Assignment([User(u.id, u.unique_id) for u in users], max_grade=10.0)
    wrong = upload(reversed_moodle, out, result.stdout, steps[::-1])
    assert wrong["worksheet"].imported == [] and len(wrong["worksheet"].stale) == len(graded)
    again = upload(reversed_moodle, out, result.stdout, steps[:1], ignoremodified=True)
    assert len(again["worksheet"].imported) == len(graded)
    assert "tick 'Allow updating records that have been modified more recently" in result.stdout


def test_the_ported_reader_refuses_what_moodle_refuses():
    """The port is Moodle's and not a copy of kfgrade's reader: a ragged row rejects the file,
    a header in another language is not a worksheet."""
    good = "\ufeffIdentifier,Grade,Last modified (grade),Feedback comments\nParticipant 5,7.00,-,ok\n"
    assert load_csv_content(good.encode(), "utf-8", "comma")[1] == ["Participant 5", "7.00", "-", "ok"]
    with pytest.raises(ImportError_, match="csvweirdcolumns"):
        load_csv_content((good + "Participant 6,1.00\n").encode(), "utf-8", "comma")
    moodle = Assignment([User(1, 5)], max_grade=10.0)
    with pytest.raises(ImportError_, match="invalidgradeimport"):
        import_worksheet(moodle, good.replace("Grade,", "評点,").encode(), "utf-8", "comma")
    assert import_worksheet(moodle, good.encode()).imported == [1]


def _team_download(path, sources: dict[str, bytes]) -> None:
    with zipfile.ZipFile(path, "w") as z:
        for folder, source in sources.items():
            info = zipfile.ZipInfo(f"{folder}/keyframe_sample.cpp", date_time=(2026, 12, 1, 12, 0, 0))
            info.flag_bits |= 0x800
            z.writestr(info, source)


TEAM_MEMBERS = [  # unique id, name, the Group column as Moodle writes it (the group's own name)
    (3001, "Taro Yamada", "Team_Red"), (3002, "Ken Sato", "Team_Red"), (3003, "山田 花子", "班 B"),
    (3004, "Yuki Tanaka", "Default group"), (3005, "Aiko Suzuki", "Default group"), (3006, "Hiro Ito", "Team Empty"),
]
GROUP_IDS = {"Team_Red": 57, "班 B": 58, "Team Empty": 59}


def _team_worksheet(path) -> None:
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["Identifier", "Full name", "Email address", "Status", "Group", "Grade", "Maximum Grade",
                "Grade can be changed", "Last modified (submission)", "Last modified (grade)", "Feedback comments"])
    for unique, name, group in TEAM_MEMBERS:
        w.writerow([f"Participant {unique}", name, f"s{unique}@example.ac.jp", "Submitted for grading", group, "",
                    "100.00", "Yes", "Monday, 30 November 2026, 10:00 AM", "-", ""])
    path.write_bytes(b"\xef\xbb\xbf" + out.getvalue().encode("utf-8"))


@pytest.mark.slow
def test_a_team_download_is_graded_once_a_group_and_reaches_every_member(tmp_path):
    """Broken copy tried: with the worksheet's Group column ignored (every row matched by its
    own participant id), no member's row is filled and the import gives no one a grade."""
    entries = {e.name: e for e in corpus_entries()}
    model = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    _team_download(tmp_path / "download.zip", {
        "Team Red_57_assignsubmission_file": model,  # Moodle's folder: '_' in the name became ' '
        "班 B_58_assignsubmission_file": entries["hermite_reversed_s"].source().encode(),
        "Default group_assignsubmission_file": entries["slerp_conjugate_instead_of_negated"].source().encode(),
    })
    _team_worksheet(tmp_path / "worksheet.csv")
    result = kfgrade("batch", tmp_path / "download.zip", "--out", tmp_path / "out", "--worksheet",
                     tmp_path / "worksheet.csv")
    assert result.status == 0, result.stderr
    grades = {r["participant_id"]: r for r in csv.DictReader(io.StringIO(
        (tmp_path / "out" / "grades.csv").read_text(encoding="utf-8")))}
    assert sorted(grades) == ["0", "57", "58"]  # each group graded once
    assert float(grades["57"]["score"]) == 100 and float(grades["58"]["score"]) < 100
    assert float(grades["0"]["score"]) < 100
    rows = {r["Identifier"]: r for r in worksheet_rows(tmp_path / "out")}
    assert rows["Participant 3001"]["Grade"] == rows["Participant 3002"]["Grade"] == "100.00"
    assert float(rows["Participant 3003"]["Grade"]) == pytest.approx(float(grades["58"]["score"]), abs=0.006)
    assert rows["Participant 3004"]["Grade"] == rows["Participant 3005"]["Grade"] != ""
    assert rows["Participant 3006"]["Grade"] == ""  # a group that submitted nothing: left, and said
    assert "Participant 3006" in result.stdout and "3 groups" in result.stdout
    assert "students in no group" in result.stdout  # the default team's report cannot go by the zip

    users = [User(id=u, unique_id=u, group_id=GROUP_IDS.get(group)) for u, _, group in TEAM_MEMBERS]
    moodle = Assignment(users, max_grade=100.0, teamsubmission=True)
    done = upload(moodle, tmp_path / "out", result.stdout, printed_steps(result.stdout))
    assert done["worksheet"].imported == [3001, 3002, 3003, 3004, 3005]
    assert sorted(done["zip"]) == [3001, 3002, 3003]  # a group's report reaches each of its members
    assert moodle.grades[3001].files["kfgrade_report.html"] == moodle.grades[3002].files["kfgrade_report.html"]


@pytest.fixture(scope="module")
def japanese_batch(tmp_path_factory):
    """A batch with --lang ja of a class of 19 with every awkward case of tests/moodle_class.py
    (a folder with only a PDF, a corrupt zip, a zip inside, several .cpp files, a stray
    file...) and the worksheet of a teacher whose Moodle is in Japanese."""
    from moodle_class import make_class, make_worksheet

    folder = tmp_path_factory.mktemp("japanese_batch")
    given = make_class(folder / "download.zip", 19)
    with zipfile.ZipFile(folder / "download.zip", "a") as z:
        z.writestr("メモ.txt", "not a submission")  # a stray file: the summary notes it
    make_worksheet(folder / "worksheet.csv", list(given), lang="ja")
    result = kfgrade("batch", folder / "download.zip", "--out", folder / "out", "--worksheet",
                     folder / "worksheet.csv", "--lang", "ja", "--jobs", "2")
    assert result.status == 0, result.stderr
    return folder, given, result


@pytest.mark.slow
def test_a_japanese_moodles_worksheet_is_filled_and_imported(japanese_batch):
    """A teacher whose Moodle is in Japanese downloads a worksheet with Japanese headers and
    identifiers (参加者12345); the batch fills it, keeping its headers, and the Japanese steps it
    prints, done through Moodle's importers in Japanese, take every grade and comment and
    every feedback file (broken copy: the English headers only, as before, leave it
    unfilled: 'not a Moodle grading worksheet')."""
    from moodle_class import WORKSHEET_HEADERS

    folder, given, result = japanese_batch
    out = folder / "out"
    rows = list(csv.reader(io.StringIO((out / "worksheet.csv").read_bytes().decode("utf-8-sig"))))
    assert rows[0] == WORKSHEET_HEADERS["ja"]
    graded = [r for r in rows[1:] if r[4]]
    assert len(graded) == sum(1 for e in given.values() if e != "missing") > 0
    steps = re.findall(r"^\s+\d+\. (.*)$", result.stdout[result.stdout.index("Moodle への取り込みは"):], flags=re.M)
    assert [("worksheet.csv" in s, "feedback.zip" in s) for s in steps] == [(True, False), (False, True)]
    assert "「評定ワークシートをアップロードする」" in steps[0] and "「カンマ」" in steps[0] and "UTF-8" in steps[0]
    users = [User(id=1000 + i, unique_id=int(pid)) for i, pid in enumerate(given)]
    moodle = Assignment(users, max_grade=10.0)
    counts = import_worksheet(moodle, (out / "worksheet.csv").read_bytes(), "utf-8", "comma", lang="ja")
    by_unique = {u.unique_id: u.id for u in users}
    assert counts.imported == [by_unique[int(r[0].removeprefix("参加者"))] for r in graded]
    for r in graded:
        record = moodle.grades[by_unique[int(r[0].removeprefix("参加者"))]]
        assert record.grade == pytest.approx(float(r[4])) and record.comment == r[9] and "kfgrade" in r[9]
    assert sorted(import_feedback_zip(moodle, (out / "feedback.zip").read_bytes())) == sorted(u.id for u in users)


@pytest.mark.slow
def test_a_japanese_batch_says_nothing_in_english(japanese_batch):
    """With --lang ja every sentence the batch prints or writes is Japanese: its output and
    its progress, the summary's notes and not-graded reasons, the worksheet's comments and
    grades.csv's notes, every feedback file a student opens (file names, codes and Moodle's
    English menu names in quotes aside: tests/language_check.py). Broken copy tried: the
    English upload steps and notes, as before, are found."""
    from language_check import english_phrases, visible_text
    from moodle_class import NAMES

    folder, given, result = japanese_batch
    out = folder / "out"
    texts = {"stdout": result.stdout, "stderr": result.stderr,
             "summary.html": visible_text((out / "summary.html").read_text(encoding="utf-8")),
             "worksheet.csv": (out / "worksheet.csv").read_bytes().decode("utf-8-sig"),
             "grades.csv": (out / "grades.csv").read_text(encoding="utf-8")}
    with zipfile.ZipFile(out / "feedback.zip") as z:
        texts.update({n: visible_text(z.read(n).decode("utf-8")) for n in z.namelist()})
    assert len(texts) == 5 + len(given)
    assert "注意" in texts["summary.html"] and "メモ.txt" in texts["summary.html"]
    assert any("提出物に .cpp ファイルがありません" in t for t in texts.values())
    names = re.compile("|".join(re.escape(n) for n in sorted(NAMES, key=len, reverse=True)))  # data, not sentences
    english = {name: found for name, text in texts.items() if (found := english_phrases(names.sub(" ", text)))}
    assert not english, english


@pytest.mark.slow
def test_a_file_that_is_not_the_assignment_gets_no_grade_anywhere(tmp_path):
    """One rule for "not graded": a program that is not the assignment and a folder with only a
    PDF get no grade in the worksheet (blank: Moodle keeps what it had), are "not graded" in
    the results, and their feedback files show no score (broken copy: the worksheet's 0.00 for
    the program that is not the assignment, as before)."""
    from moodle_class import _member, make_worksheet

    with zipfile.ZipFile(tmp_path / "download.zip", "w") as z:
        _member(z, "Taro Yamada_20001_assignsubmission_file/keyframe_sample.cpp", (PROJECT / "reference" /
                "keyframe_sample.cpp").read_bytes())
        _member(z, "Ken Sato_20002_assignsubmission_file/keyframe_sample.cpp",
                b'#include <cstdio>\nint main() { puts("hello"); }\n')
        _member(z, "Aiko Suzuki_20003_assignsubmission_file/report.pdf", b"%PDF-1.4 only a report")
        _member(z, "Mei Kato_20004_assignsubmission_file/keyframe_sample.cpp", (PROJECT / "tests" / "corpus" /
                "compile_error_missing_semicolon.cpp").read_bytes())
    make_worksheet(tmp_path / "worksheet.csv", ["20001", "20002", "20003", "20004"])
    result = kfgrade("batch", tmp_path / "download.zip", "--out", tmp_path / "out", "--worksheet",
                     tmp_path / "worksheet.csv", "--jobs", "2")
    assert result.status == 0, result.stderr
    grades = {r["Identifier"]: r["Grade"] for r in worksheet_rows(tmp_path / "out")}
    assert grades == {"Participant 20001": "10.00", "Participant 20002": "", "Participant 20003": "",
                      "Participant 20004": "0.00"}, grades  # a compile error is a result: 0, the same everywhere
    scores = {r["participant_id"]: r["score"] for r in csv.DictReader(io.StringIO(
        (tmp_path / "out" / "grades.csv").read_text(encoding="utf-8")))}
    assert scores == {"20001": "100", "20002": "", "20003": "", "20004": "0"}, scores
    summary = (tmp_path / "out" / "summary.html").read_text(encoding="utf-8")
    assert re.search(r"<tr id='p-20004'[^>]*>.*?<td data-sort='0(?:\.0)?'>0</td>", summary), "the summary's 0"
    import json
    for pid in ("20002", "20003"):
        stored = json.loads((tmp_path / "out" / "results" / f"{pid}.json").read_text(encoding="utf-8"))
        assert stored["status"] == "rejected", stored["status"]
    with zipfile.ZipFile(tmp_path / "out" / "feedback.zip") as z:
        page = next(z.read(n).decode("utf-8") for n in z.namelist() if "_20002_" in n)
    banner = re.search(r'<div class="banner[^"]*"[^>]*><b>(.*?)</b>', page)[1]
    assert "/ 100" not in banner and "no grade" in banner.replace("<wbr>", ""), banner
    with zipfile.ZipFile(tmp_path / "out" / "feedback.zip") as z:
        page = next(z.read(n).decode("utf-8") for n in z.namelist() if "_20004_" in n)
    banner = re.search(r'<div class="banner[^"]*"[^>]*><b>(.*?)</b>', page)[1].replace("<wbr>", "").replace("\xa0", " ")
    assert "0 / 100" in banner and "compile error" in banner, banner  # as the worksheet gives it
