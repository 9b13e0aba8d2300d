"""Reading Moodle's download: every naming mode, and every awkward submission."""

from __future__ import annotations

import io
import tracemalloc
import zipfile

import pytest

from conftest import kfgrade
from grader.batch.intake import IntakeError, group_submissions, read_input
from moodle_class import _member

SOURCE = b"// keyframe_sample.cpp\nglm::mat3 InterpolateOrientationSlerp();\n"


def students_of(members: dict[str, bytes], tmp_path, cp932: tuple[str, ...] = ()):
    path = tmp_path / "download.zip"
    with zipfile.ZipFile(path, "w") as z:
        for name, data in members.items():
            _member(z, name, data, cp932_name=name in cp932)
    download = read_input(path)
    students, stray = group_submissions(download.files, download.budget)
    return {s.participant_id: s for s in students}, stray


def test_team_folders_are_read_as_groups(tmp_path):
    """mod_assign names a team's folder by its group (get_student_prefix): `Group_<group id>_`,
    and `Default group_` with no id for the students in no group. Broken copy tried: without
    the optional id in ENTRY, the default team is a stray path."""
    students, stray = students_of({
        "Team Red_57_assignsubmission_file/keyframe_sample.cpp": SOURCE,
        "Default group_assignsubmission_file/keyframe_sample.cpp": SOURCE,
        "Default group_assignsubmission_file_keyframe_sample.cpp": SOURCE,  # flat mode
    }, tmp_path)
    assert stray == [] and sorted(students) == ["0", "57"]
    assert all(s.team for s in students.values())
    assert (students["0"].name, students["0"].folder) == ("Default group", "Default group_assignsubmission_file")
    assert students["57"].folder == "Team Red_57_assignsubmission_file"
    assert not students["0"].feedback_importable and students["57"].feedback_importable
    individual, _ = students_of({"Taro Yamada_12345_assignsubmission_file/keyframe_sample.cpp": SOURCE}, tmp_path)
    assert not individual["12345"].team


@pytest.mark.parametrize("member, name", [
    ("Taro Yamada_12345_assignsubmission_file/keyframe_sample.cpp", "Taro Yamada"),   # Moodle 4.1+
    ("Taro Yamada_12345_assignsubmission_file_/keyframe_sample.cpp", "Taro Yamada"),  # before 4.1
    ("Taro Yamada_12345_assignsubmission_file_keyframe_sample.cpp", "Taro Yamada"),   # flat mode
    ("Participant_12345_assignsubmission_file/keyframe_sample.cpp", "Participant"),   # blind marking
    ("course download/Taro Yamada_12345_assignsubmission_file/keyframe_sample.cpp", "Taro Yamada"),
])
def test_naming_modes(member, name, tmp_path):
    students, _ = students_of({member: SOURCE}, tmp_path)
    s = students["12345"]
    assert (s.name, s.chosen, s.source, s.folder) == (name, "keyframe_sample.cpp", SOURCE,
                                                       f"{name}_12345_assignsubmission_file")


@pytest.mark.parametrize("files, chosen, note", [
    ({"KeyFrame_Sample.cpp": SOURCE}, "KeyFrame_Sample.cpp", "case differs"),
    ({"keyframe_sample (1).cpp": SOURCE}, "keyframe_sample (1).cpp", "not named"),
    ({"keyframe_sample (2).cpp": b"int a;", "keyframe_sample (10).cpp": SOURCE}, "keyframe_sample (10).cpp",
     "not named"),  # the latest copy by its number, not by its text (broken copy tried: sorted() takes (2))
    ({"main.cpp": SOURCE}, "main.cpp", "the only .cpp"),
    ({"a.cpp": b"int a;", "b.cpp": SOURCE}, "b.cpp", "several .cpp"),
    ({"keyframe_sample.cpp": SOURCE, "old.cpp": b"int a;"}, "keyframe_sample.cpp", "also submitted: old.cpp"),
    ({"report.pdf": b"%PDF"}, None, "no .cpp file"),
    ({"broken.zip": b"PK\x03\x04 nope"}, None, "not a readable zip"),
])
def test_awkward_submissions(files, chosen, note, tmp_path):
    members = {f"Ken Sato_7_assignsubmission_file/{k}": v for k, v in files.items()}
    s = students_of(members, tmp_path)[0]["7"]
    assert s.chosen == chosen
    assert any(note in n for n in s.notes), s.notes


def test_nested_zip_and_cp932_names(tmp_path):
    inner = io.BytesIO()
    with zipfile.ZipFile(inner, "w") as z:
        z.writestr("src/keyframe_sample.cpp", SOURCE)
    folder = "佐藤 健_8_assignsubmission_file"
    students, _ = students_of({f"{folder}/提出物.zip": inner.getvalue(), f"{folder}/メモ.txt": b"x"}, tmp_path,
                              cp932=(f"{folder}/提出物.zip", f"{folder}/メモ.txt"))
    s = students["8"]
    assert s.name == "佐藤 健"
    assert s.chosen == "提出物.zip/src/keyframe_sample.cpp" and s.source == SOURCE
    assert "メモ.txt" in s.files


def test_stray_files_and_other_plugins_are_not_submissions(tmp_path):
    students, stray = students_of({"__MACOSX/._x": b"", "A_1_assignsubmission_onlinetext/onlinetext.html": b"hi",
                                   "B_2_assignsubmission_file/keyframe_sample.cpp": SOURCE}, tmp_path)
    assert list(students) == ["2"] and stray == ["__MACOSX/._x"]


def test_a_corrupt_download_is_a_clear_usage_error(tmp_path):
    bad = tmp_path / "download.zip"
    bad.write_bytes(b"PK\x03\x04 this is not a zip")
    with pytest.raises(IntakeError):
        read_input(bad)
    result = kfgrade("batch", bad, "--out", tmp_path / "out")
    assert result.status == 2 and "not a readable zip" in result.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    result = kfgrade("batch", empty, "--out", tmp_path / "out2")
    assert result.status == 2 and "no Moodle submission" in result.stderr


def _bomb(members: int, member_bytes: int, suffix: str) -> bytes:
    """A zip of ``members`` files of zeros: megabytes each unpacked, a few kilobytes packed."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as z:
        zeros = bytes(member_bytes)
        for i in range(members):
            z.writestr(f"part-{i:02}{suffix}", zeros)
    return buffer.getvalue()


@pytest.mark.parametrize("suffix", [".cpp", ".bin", ".pdf"])
def test_a_zip_bomb_inside_a_submission_costs_little(suffix, tmp_path):
    """48 members of 16 MiB of zeros in a zip inside a submission, itself inside another zip
    (under 1 MB packed) once took a batch to 2.3 GB. Now what is kept is bounded, a nested
    zip is opened once, and the notes say what was skipped (broken copy tried: the intake
    before this change, reading every member to 16 MiB, peaks at 784 MiB here and fails)."""
    inner = _bomb(48, 16 << 20, suffix)
    nested = io.BytesIO()
    with zipfile.ZipFile(nested, "w") as z:
        z.writestr("bomb.zip", inner)
    packed = nested.getvalue()
    assert len(packed) < 1 << 20
    tracemalloc.start()
    try:
        students, _ = students_of({"Taro Yamada_12345_assignsubmission_file/keyframe_sample.cpp": SOURCE,
                                   "Taro Yamada_12345_assignsubmission_file/all.zip": packed,
                                   "Hanako Sato_12346_assignsubmission_file/bomb.zip": inner}, tmp_path)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 200 << 20, f"{peak >> 20} MiB"
    taro, hanako = students["12345"], students["12346"]
    assert taro.chosen == "keyframe_sample.cpp" and taro.source == SOURCE
    assert any("a zip inside it was not opened" in n for n in taro.notes), taro.notes
    kept = sum(len(v) for v in hanako.files.values())
    assert kept <= max(48 * ((1 << 20) + 1), (16 << 20) + 1)  # sources to 1 MiB each; PDFs to the zip's share
    assert hanako.source is None or len(hanako.source) == (1 << 20) + 1  # read as far as ingest needs to refuse it


def test_past_the_download_s_bounds_members_are_skipped_and_said(tmp_path, monkeypatch):
    import grader.batch.intake as moodle
    monkeypatch.setattr(moodle, "MAX_MEMBERS", 3)
    path = tmp_path / "download.zip"
    with zipfile.ZipFile(path, "w") as z:
        for i in range(5):
            z.writestr(f"Student {i}_{100 + i}_assignsubmission_file/keyframe_sample.cpp", SOURCE)
    download = read_input(path)
    assert len(download.files) == 3 and len(download.budget.skipped) == 2
    assert all("skipped" in n for n in download.budget.skipped)


def test_a_zip_inside_a_submission_is_read_only_as_far_as_its_share():
    """The review's zip: 16 MB holding 14,600 members of a MiB each. Each member was inflated
    before the download's budget was looked at (73 s, 539 MiB, 496 MiB kept for one student,
    and the next one's report skipped). Now a zip inside a submission keeps at most
    MAX_NESTED_KEPT_BYTES, nothing is inflated past a budget, the next participant's files
    are all kept, and the summary names 20 skipped files and counts the rest as one line
    (200 members here: making 14,600 takes the test a minute and a half). Broken copy tried:
    reading each member before the budget (as before) keeps all 200 MiB."""
    from grader.batch.intake import MAX_NESTED_KEPT_BYTES, MAX_SKIPPED_NOTES, IntakeBudget

    inner = io.BytesIO()
    with zipfile.ZipFile(inner, "w", zipfile.ZIP_DEFLATED) as z:
        for i in range(200):
            z.writestr(f"f{i}.cpp", b" " * (1 << 20))
    first, second = "Taro Yamada_12000_assignsubmission_file", "Ken Sato_12001_assignsubmission_file"
    files = {f"{first}/keyframe_sample.cpp": b"int x;", f"{first}/extra.zip": inner.getvalue(),
             f"{second}/keyframe_sample.cpp": b"int y;", f"{second}/report.pdf": b"%PDF-1.4 " + b"x" * (8 << 20)}
    budget = IntakeBudget()
    tracemalloc.start()
    students, _ = group_submissions(files, budget)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    by_id = {s.participant_id: s for s in students}
    kept = sum(len(v) for v in by_id["12000"].files.values())
    assert kept <= MAX_NESTED_KEPT_BYTES + 64
    assert len(by_id["12001"].files["report.pdf"]) == 8 * (1 << 20) + 9
    assert peak < 200 << 20
    skipped = [n for n in by_id["12000"].notes if "skipped" in n]
    assert len(skipped) == MAX_SKIPPED_NOTES + 1 and skipped[-1] == "more files skipped, for the same reason"
