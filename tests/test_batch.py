"""`kfgrade batch` on a made-up class: the grades, the files Moodle takes back, and
an interrupted run that resumes to the same result."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import multiprocessing
import os
import signal
import sqlite3
import subprocess
import time
import zipfile
from pathlib import Path
from concurrent.futures import ProcessPoolExecutor

import pytest

from conftest import PROJECT, kfgrade
from grader.batch.grading import _pin_worker
from corpus_entries import corpus_entries
from moodle_class import make_class

EXPECTED = {e.name: e.expected() for e in corpus_entries()}
KFGRADE = str(PROJECT / ".venv" / "bin" / "kfgrade")


def read_csv(path) -> list[dict]:
    return list(csv.DictReader(io.StringIO(path.read_bytes().decode("utf-8-sig"))))


@pytest.mark.slow
def test_a_class_of_200_grades_end_to_end(class_of_200):
    folder, given, result = class_of_200
    rows = read_csv(folder / "out" / "grades.csv")
    assert [r["participant_id"] for r in rows] == sorted(given, key=int)
    for row in rows:
        entry = given[row["participant_id"]]
        if entry == "missing":
            assert row["status"] == "rejected" and row["notes"] and row["score"] == ""  # no grade, not 0
        elif EXPECTED[entry]["status"] in ("rejected", "internal_error"):
            assert row["status"] == EXPECTED[entry]["status"] and row["score"] == "" and row["notes"]
        else:
            assert (row["status"], float(row["score"])) == (EXPECTED[entry]["status"], EXPECTED[entry]["score"]), entry
    assert "200 participants" in result.stdout and "not graded:" in result.stdout
    # the upload steps, numbered, in the order Moodle needs: the worksheet, then the feedback zip
    steps = result.stdout[result.stdout.index("To put these into Moodle, in this order:"):]
    assert steps.index("1. ") < steps.index("worksheet.csv") < steps.index("2. ") < steps.index("feedback.zip")
    assert "separator comma" in result.stdout
    one = json.loads((folder / "out" / "results" / "12000.json").read_text())
    assert one["schema_version"] == 1
    gradescope = json.loads((folder / "out" / "results" / "12000.gradescope.json").read_text())
    assert gradescope["score"] == one["score"] and len(gradescope["tests"]) == 7
    assert 0 < gradescope["execution_time"] < 600  # this submission's own grading, in seconds
    prairie = json.loads((folder / "out" / "results" / "12000.prairielearn.json").read_text())
    assert 0 <= prairie["score"] <= 1 and prairie["gradable"] is True
    summary = (folder / "out" / "summary.html").read_text()
    assert "<svg" in summary and (folder / "out" / "reports" / "12000.html").read_text().startswith("<!DOCTYPE html>")
    assert "<a href='reports/12000.html'>" in summary
    # the same corpus entry given twice is a near-identical pair, named by both
    twin = next(pid for pid, e in given.items() if e == given["12000"] and pid != "12000")
    assert any(line.startswith("near-identical: 12000 Taro Yamada and " + twin) for line in result.stdout.splitlines())


@pytest.mark.slow
def test_worksheet_follows_moodles_import_rules(class_of_200):
    folder, given, _ = class_of_200
    before = read_csv(folder / "worksheet.csv")
    after = read_csv(folder / "out" / "worksheet.csv")
    raw = (folder / "out" / "worksheet.csv").read_bytes()
    assert raw.startswith(b"\xef\xbb\xbf") and b"\r\n" in raw  # as downloaded
    assert list(after[0]) == list(before[0])  # the same headers in the same order, matched exactly
    grades = {r["participant_id"]: r for r in read_csv(folder / "out" / "grades.csv")}
    for old, new in zip(before, after):
        assert new["Identifier"] == old["Identifier"]
        assert new["Last modified (grade)"] == old["Last modified (grade)"]  # never stale, never forged
        pid = new["Identifier"].split()[1]
        if given[pid] == "missing":
            assert new["Grade"] == old["Grade"] == ""  # nothing to grade: left for the marker
            continue
        grade, maximum = float(new["Grade"]), float(new["Maximum Grade"])
        assert 0 <= grade <= maximum
        assert grade == pytest.approx(float(grades[pid]["score"]) / 100 * maximum, abs=0.006)
        stops = json.loads((folder / "out" / "results" / f"{pid}.json").read_text()).get("warning")
        assert new["Feedback comments"].startswith(stops or "kfgrade "), "a program that freezes says so first"


@pytest.mark.slow
def test_feedback_zip_follows_moodles_naming(class_of_200):
    folder, given, _ = class_of_200
    with zipfile.ZipFile(folder / "out" / "feedback.zip") as z:
        names = z.namelist()
        assert len(names) == 200
        for name in names:
            first = name.split("/")[0]
            parts = first.split("_")
            assert parts[1] in given and parts[2:4] == ["assignsubmission", "file"], name
            assert not name.split("/")[-1].startswith((".", "~"))
            page = z.read(name).decode("utf-8")
            assert page.startswith("<!DOCTYPE html>") and "<script" not in page
        assert any(n.startswith("山田 花子_") for n in names)
        pages = {n.split("/")[0].split("_")[1]: z.read(n).decode("utf-8") for n in names}
    charted = mistaken = 0
    for pid, page in pages.items():
        result = json.loads((folder / "out" / "results" / f"{pid}.json").read_text())
        graded = result["status"] == "graded"
        # a filmstrip (PNG, embedded) for every graded submission where something went wrong,
        # but for a program that freezes or dies when run (it shows nothing to film)
        wrong = any(p["score"] < p["max_score"] or p["diagnoses"] for p in result["parts"])
        assert ('<section class="film">' in page) == (graded and wrong and "warning" not in result), pid
        pictured = [d for p in result["parts"] if p["id"] != "playback" for d in p["diagnoses"]
                    if not d["code"].endswith((".crashed", ".timeout", ".non_finite"))]
        # a trajectory or error curve only where a function part went wrong with values to draw
        # (NaN everywhere, a crash or a hang leave none; nor does a mistake that does not show
        # on the program's own keys)
        mistaken += graded and bool(pictured)
        if '<figure class="chart"' in page:
            assert graded and pictured, pid
            charted += 1
    assert charted >= mistaken / 2 > 0, "most mistakes show on the program's keys"


@pytest.mark.slow
def test_killed_halfway_and_rerun_ends_with_the_same_grades(tmp_path):
    make_class(tmp_path / "download.zip", 24)
    whole = subprocess.run([KFGRADE, "batch", tmp_path / "download.zip", "--out", tmp_path / "whole"],
                           capture_output=True, timeout=900)
    assert whole.returncode == 0, whole.stderr
    out = tmp_path / "interrupted"
    proc = subprocess.Popen([KFGRADE, "batch", tmp_path / "download.zip", "--out", out],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 600
    done = 0
    while time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.5)
        try:
            with sqlite3.connect(out / "results.sqlite") as db:
                done = db.execute("SELECT COUNT(*) FROM results").fetchone()[0]
        except sqlite3.Error:
            continue
        if done >= 8:
            os.killpg(proc.pid, signal.SIGKILL)  # no chance to clean up
            break
    proc.wait()
    assert 8 <= done < 24, done
    rerun = subprocess.run([KFGRADE, "batch", tmp_path / "download.zip", "--out", out], capture_output=True,
                           timeout=900)
    assert rerun.returncode == 0, rerun.stderr
    assert b"already graded, resuming" in rerun.stderr
    assert (out / "grades.csv").read_bytes() == (tmp_path / "whole" / "grades.csv").read_bytes()
    again = subprocess.run([KFGRADE, "batch", tmp_path / "download.zip", "--out", out], capture_output=True,
                           timeout=900)
    assert again.returncode == 0 and b"[" not in again.stderr  # nothing left to grade: no progress bar
    assert (out / "grades.csv").read_bytes() == (tmp_path / "whole" / "grades.csv").read_bytes()


def test_a_batch_killed_alone_leaves_no_worker_behind(tmp_path):
    """Only the batch's own process SIGKILLed (the OOM killer's pick, a `kill -9 PID`): its
    workers die with it, and do not wait for a next job for ever (broken copy tried: without
    die_with in the worker's initializer they idle on, orphaned)."""
    from own_processes import children_of

    make_class(tmp_path / "download.zip", 8, awkward=False)
    batch = subprocess.Popen([KFGRADE, "batch", tmp_path / "download.zip", "--out", tmp_path / "out", "--jobs", "2"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while len(workers := [p for p in children_of(batch.pid) if _is_python(p)]) < 2:
            assert time.monotonic() < deadline and batch.poll() is None, "no workers seen"
            time.sleep(0.05)
        os.kill(batch.pid, signal.SIGKILL)
        batch.wait()
        deadline = time.monotonic() + 20
        while any(_alive(p) for p in workers) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_alive(p) for p in workers), workers
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(batch.pid, signal.SIGKILL)


def _is_python(pid: int) -> bool:
    try:
        return b"python" in Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return False


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_bytes().rsplit(b")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state != b"Z"


def test_a_worksheet_that_is_not_there_is_said_before_anything_is_graded(tmp_path):
    """A mistyped --worksheet: a usage error at once, in the batch's language, nothing graded
    or written (broken copy tried: checked only when filling, after the whole class, which
    ended in a traceback beside a half-written output)."""
    make_class(tmp_path / "download.zip", 2, awkward=False)
    for lang, says in (("en", "is not a file"), ("ja", "ファイルではありません")):
        result = kfgrade("batch", tmp_path / "download.zip", "--out", tmp_path / "out", "--worksheet",
                         tmp_path / "nosuch.csv", "--lang", lang)
        assert result.status == 2 and says in result.stderr and "Traceback" not in result.stderr, result.stderr
        assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_ctrl_c_stops_at_once_and_says_how_to_go_on(tmp_path):
    """Ctrl-C (SIGINT to the batch's process group, as a terminal sends it): it stops, keeps
    what is stored, and says, in the batch's language, that the same command goes on; no
    traceback (broken copy tried: without the handler, a KeyboardInterrupt traceback)."""
    make_class(tmp_path / "download.zip", 12, awkward=False)
    out = tmp_path / "out"
    # (a shell's background job, as CI runs the tests, ignores SIGINT, and so would the batch)
    proc = subprocess.Popen([KFGRADE, "batch", tmp_path / "download.zip", "--out", out, "--lang", "ja", "--jobs", "1"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.5)
        try:
            with sqlite3.connect(out / "results.sqlite") as db:
                if db.execute("SELECT COUNT(*) FROM results").fetchone()[0] >= 2:
                    break
        except sqlite3.Error:
            continue
    os.killpg(proc.pid, signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    text = stderr.decode("utf-8")
    assert proc.returncode == 130 and "同じコマンドで続きから採点できます" in text, text
    assert "Traceback" not in text, text


def _affinity_after_a_while() -> tuple[int, ...]:
    time.sleep(0.3)  # long enough for every worker to have taken one
    return tuple(sorted(os.sched_getaffinity(0)))


def test_workers_as_many_as_cores_get_a_core_each_and_fewer_float():
    cpus = sorted(os.sched_getaffinity(0))
    context = multiprocessing.get_context("fork")

    def affinities(count: int, counter) -> list[tuple[int, ...]]:
        with ProcessPoolExecutor(max_workers=count, mp_context=context, initializer=_pin_worker,
                                 initargs=(counter, cpus, os.getpid())) as pool:
            return sorted(f.result() for f in [pool.submit(_affinity_after_a_while) for _ in range(count)])

    assert affinities(len(cpus), context.Value("i", 0)) == [(c,) for c in cpus]
    assert affinities(1, None) == [tuple(cpus)]


def test_names_and_file_names_never_reach_grades_csv_as_formulas(tmp_path):
    """Names and file names come from the download; a spreadsheet opening grades.csv must not
    run any (broken copy tried: without spreadsheet_text, the cells start with '=' and '@')."""
    source = (PROJECT / "reference" / "keyframe_sample.cpp").read_bytes()
    with zipfile.ZipFile(tmp_path / "download.zip", "w") as z:
        z.writestr('=HYPERLINK("evil.example";"x")_12345_assignsubmission_file/keyframe_sample.cpp', source)
        z.writestr("@SUM(1+1)cmd_12346_assignsubmission_file/=cmd|' /C calc'!A0.cpp", source)
        z.writestr("+Taro -Yamada_12347_assignsubmission_file/\tkeyframe.cpp", source)
    assert kfgrade("batch", tmp_path / "download.zip", "--out", tmp_path / "out").status == 0
    with open(tmp_path / "out" / "grades.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    cells = [cell for row in rows[1:] for cell in row]
    assert len(rows) == 4 and not [c for c in cells if c[:1] in ("=", "+", "-", "@", "\t", "\r")], rows
    names = {row[0]: row[1] for row in rows[1:]}
    assert names["12345"].startswith("'=HYPERLINK(") and names["12346"] == "'@SUM(1+1)cmd"
    assert [row[2] for row in rows[1:] if row[0] == "12346"] == ["'=cmd|' /C calc'!A0.cpp"]


def _graded_at(out) -> dict[str, float]:
    with sqlite3.connect(out / "results.sqlite") as db:
        return dict(db.execute("SELECT participant_id, graded_at FROM results").fetchall())


@pytest.mark.slow
def test_resume_regrades_exactly_what_changed(tmp_path):
    """A resumed batch serves no stale result: a changed submission regrades that one; an
    edited scenarios.toml, another language or --regrade regrade all; an unchanged rerun
    none. Broken copies tried: with the key of report.toml, seed and reference only, the
    edited scenarios and the other language regrade nothing."""
    from grader.rubric import ASSIGNMENTS_DIR

    make_class(tmp_path / "download.zip", 4, awkward=False)
    folder = tmp_path / "assignment"
    folder.mkdir()
    for name in ("report.toml", "scenarios.toml"):
        (folder / name).write_bytes((ASSIGNMENTS_DIR / name).read_bytes())
    out = tmp_path / "out"

    def batch(*extra, download="download.zip"):
        result = kfgrade("batch", tmp_path / download, "--out", out, "--assignment", folder / "report.toml", *extra)
        assert result.status == 0, result.stderr
        return result

    def regraded(*extra, download="download.zip") -> set[str]:
        before = _graded_at(out)
        batch(*extra, download=download)
        after = _graded_at(out)
        return {pid for pid in after if after[pid] != before.get(pid)}

    batch()
    everyone = set(_graded_at(out))
    assert len(everyone) == 4
    assert regraded() == set()
    # one submission changed: only that one
    with zipfile.ZipFile(tmp_path / "download.zip") as z, zipfile.ZipFile(tmp_path / "changed.zip", "w") as w:
        for info in z.infolist():
            data = z.read(info)
            w.writestr(info, data + b"\n// changed\n" if info.filename.startswith("Taro Yamada_12000_") else data)
    assert regraded(download="changed.zip") == {"12000"}
    # a keyframe of a public scenario moved: all of them
    scenarios = (folder / "scenarios.toml").read_text(encoding="utf-8")
    (folder / "scenarios.toml").write_text(scenarios.replace("pos = [-4.0, 0.0, 0.0]", "pos = [-4.5, 0.0, 0.0]", 1),
                                           encoding="utf-8")
    assert regraded(download="changed.zip") == everyone
    assert regraded(download="changed.zip") == set()
    # the feedback in another language: all of them, and the stored results say Japanese
    assert regraded("--lang", "ja", download="changed.zip") == everyone
    assert json.loads((out / "results" / "12001.json").read_text())["lang"] == "ja"
    assert regraded("--regrade", "--lang", "ja", download="changed.zip") == everyone


OLD_SCHEMA = """CREATE TABLE results (participant_id TEXT PRIMARY KEY, name TEXT NOT NULL, folder TEXT NOT NULL,
    file TEXT, content_hash TEXT NOT NULL, config TEXT NOT NULL, status TEXT NOT NULL, score REAL NOT NULL,
    max_score REAL NOT NULL, notes TEXT NOT NULL, result_json TEXT NOT NULL, report_html TEXT NOT NULL,
    graded_at REAL NOT NULL)"""


def test_a_store_of_an_older_kfgrade_is_migrated_and_resumed(tmp_path):
    """A results.sqlite written before grading times were kept gains the column and keeps its
    rows (broken copy tried: without MIGRATIONS, reading it fails on the missing column)."""
    from grader.batch.intake import StudentSubmission
    from grader.batch.store import ResultStore

    path = tmp_path / "results.sqlite"
    with sqlite3.connect(path) as db:
        db.execute(OLD_SCHEMA)
        db.execute("INSERT INTO results VALUES ('12000', 'Taro', 'Taro_12000_assignsubmission_file', "
                   "'keyframe_sample.cpp', 'h', 'c', 'graded', 100, 100, '[]', '{}', '<html>', 1.0)")
    store = ResultStore(path)
    try:
        assert store.is_done("12000", "h", "c")
        assert [(r.participant_id, r.seconds) for r in store.results()] == [("12000", 0.0)]
        student = StudentSubmission("12001", "Ken", "Ken_12001_assignsubmission_file", {}, None)
        store.save(student, "h2", "c", {"status": "rejected", "score": 0, "max_score": 100}, "<html>", 2.5)
        assert {r.participant_id: r.seconds for r in store.results()} == {"12000": 0.0, "12001": 2.5}
    finally:
        store.close()
