"""Every part from one start of the program, and the slow way for what fails there."""

from __future__ import annotations

import dataclasses
import json

from corpus_entries import CORPUS_DIR, HOSTILE_DIR, CorpusEntry
from grader.pipeline import grade_submission
from grader.reporters.json_report import to_dict
import pytest

from grader.shared_start import StatusRecordError, parse_status
from grader.timings import Timings

ALONE = ("probe", "run hermite", "run bezier", "run bspline", "run slerp", "run euler", "run linear")


def graded(name, folder, assignment, toolchain, sandbox):
    source = CorpusEntry(name, folder / f"{name}.cpp").source().encode()
    timings = Timings()
    report = grade_submission(source, assignment=assignment, toolchain=toolchain, sandbox=sandbox, timings=timings)
    return report, set(timings.seconds)


def test_a_working_program_is_run_once_for_every_part(assignment, toolchain, sandbox):
    report, spans = graded("correct_glm_slerp", CORPUS_DIR, assignment, toolchain, sandbox)
    assert report.score == report.max_score
    assert "shared start" in spans
    assert not spans & set(ALONE) and not any(s.startswith("run steady") for s in spans), spans


def test_a_crashing_part_is_run_again_alone_and_told_as_before(assignment, toolchain, sandbox):
    report, spans = graded("bspline_crashed", CORPUS_DIR, assignment, toolchain, sandbox)
    assert {"shared start", "run bspline"} <= spans and "probe" not in spans
    assert "run hermite" not in spans, "the other parts worked the fast way"
    assert not any(s.startswith("run steady") for s in spans), "the playback jobs worked the fast way"
    bspline = next(p for p in report.parts if p.id == "bspline")
    assert bspline.score == 0 and any(d.code == "bspline.crashed" for d in bspline.diagnoses)
    assert next(p for p in report.parts if p.id == "hermite").score == 25


def test_a_part_that_runs_out_of_time_is_told_so_and_not_run_again(assignment, toolchain, sandbox):
    report, spans = graded("bezier_timeout", CORPUS_DIR, assignment, toolchain, sandbox)
    assert "shared start" in spans and not spans & set(ALONE), spans
    bezier = next(p for p in report.parts if p.id == "bezier")
    assert bezier.score == 0 and any(d.code == "bezier.timeout" for d in bezier.diagnoses), bezier.diagnoses
    assert all(p.score == p.max_score for p in report.parts if p.id != "bezier")


def test_a_program_that_kills_the_grader_s_process_is_graded_the_slow_way(assignment, toolchain, sandbox):
    report, spans = graded("run_kill_parent", HOSTILE_DIR, assignment, toolchain, sandbox)
    assert {"shared start", "probe"} <= spans


def test_the_status_record_is_read_strictly():
    """The record comes from a process the submission shares: any line out of place voids it
    (broken copy tried: a parser that skips unknown lines, as before, passes the forged record)."""
    good = ("kfgrade-status 1 4\n"
            "job 0 exit 0 signal 0 timeout 0 seconds 0.0100\n"
            "job 1 exit -1 signal 9 timeout 1 seconds 3.0001\n"
            "job 2 exit 3 signal 0 timeout 0 seconds 0.0200\n"
            "job 3 unstarted\nend\n")
    ended = parse_status(good, 4)
    assert ended[0].ok and not ended[1].ok and ended[1].timed_out and ended[1].signal == 9
    assert ended[2].returncode == 3 and 3 not in ended
    forged = [good.replace("job 3 unstarted\n", "job 3 unstarted\nforged line\n"),
              good.replace("kfgrade-status 1 4", "kfgrade-status 2 4"),
              good.replace("kfgrade-status 1 4", "kfgrade-status 1 5"),
              good.replace("job 3 unstarted", "job 0 exit 0 signal 0 timeout 0 seconds 0.0100"),
              good.replace("job 3 unstarted", "job 7 unstarted"),
              good[:-4], good + "end\n", good.replace("\n", "\r\n")]
    for text in forged:
        with pytest.raises(StatusRecordError):
            parse_status(text, 4)


class BusyMachine:
    """The real sandbox, on a machine so busy that the one start and the first probe get
    none of their time (each run with 10 ms): a slow start, not a failing program."""

    def __init__(self, sandbox):
        self.sandbox, self.starved = sandbox, []
        self.mode, self.uses_other_uid = sandbox.mode, sandbox.uses_other_uid

    def run(self, argv, cwd, limits, env, mounts, fds=()):
        if argv[1] in ("all", "probe") and argv[1] not in self.starved:
            self.starved.append(argv[1])
            limits = dataclasses.replace(limits, wall_s=0.01)
        return self.sandbox.run(argv, cwd, limits, env, mounts, fds)


def test_a_start_up_slowed_by_a_busy_machine_costs_time_not_parts(assignment, toolchain, sandbox):
    """The first probe out of time is asked again, longer: the parts are then graded alone,
    as on an idle machine, and none is told "while starting up" (broken copy tried: without
    the second probe, every part of this model answer is lost "while starting up")."""
    busy = BusyMachine(sandbox)
    source = CorpusEntry("bezier_timeout", CORPUS_DIR / "bezier_timeout.cpp").source().encode()
    timings = Timings()
    report = grade_submission(source, assignment=assignment, toolchain=toolchain, sandbox=busy, timings=timings)
    assert busy.starved == ["all", "probe"] and "probe" in timings.seconds
    idle = grade_submission(source, assignment=assignment, toolchain=toolchain, sandbox=sandbox)
    assert [(p.id, p.score) for p in report.parts] == [(p.id, p.score) for p in idle.parts]
    said = json.dumps(to_dict(report, "en"))
    assert "starting up" not in said and "bezier.timeout" in said


def test_a_start_up_that_never_ends_is_still_told_as_one(assignment, toolchain, sandbox):
    report, spans = graded("run_loop_before_main", HOSTILE_DIR, assignment, toolchain, sandbox)
    assert {"shared start", "probe"} <= spans and not spans & set(ALONE[1:]), spans
    assert report.score == 0
    parts = to_dict(report, "en")["parts"]
    assert all(any("while starting up" in d["message"] for d in p["diagnoses"]) for p in parts), parts


def test_the_pictures_jobs_never_run_a_part_known_to_hang(assignment, toolchain, sandbox):
    """With pictures, a Bézier that runs out of time is timed out once (its graded job): its
    pictures' job is not started, the other parts' are (broken copy tried: the harness
    starting every pictures job: the one start takes a run limit more, and bezier's job is
    told as a time-out)."""
    source = CorpusEntry("bezier_timeout", CORPUS_DIR / "bezier_timeout.cpp").source().encode()
    timings = Timings()
    report = grade_submission(source, assignment=assignment, toolchain=toolchain, sandbox=sandbox, timings=timings,
                              pictures=True, jobs=1)
    jobs = {name.strip(): seconds for name, seconds in timings.seconds.items() if name.startswith("  job:")}
    assert "job: pictures bezier" not in jobs, "not started"
    assert {"job: pictures hermite", "job: pictures slerp"} <= set(jobs)
    assert {t.part for t in report.motion} == {"hermite", "bspline", "slerp", "euler", "linear"}
    assert timings.seconds["shared start"] < 2 * 3.0, "one run limit for the hang, not two"
