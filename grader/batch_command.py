"""`kfgrade batch`: read the download, grade what is not done, write every output."""

from __future__ import annotations

import hashlib
import sys

from .batch import ResultStore, current_results, run_batch
from .batch_outputs import (fill_worksheet, write_feedback_zip, write_formats, write_grades_csv, write_results_json)
from .build import Toolchain
from .class_summary import summarise
from .moodle import IntakeError, group_submissions, read_input
from .rubric import Assignment
from .sandbox import SandboxUnavailable, open_sandbox

FORMATS = ("gradescope", "prairielearn")


def configuration(assignment: Assignment, toolchain: Toolchain) -> str:
    """What a stored result depends on besides the submission: regrade when it changes."""
    h = hashlib.sha256(assignment.path.read_bytes())
    h.update(str(assignment.seed).encode())
    h.update(toolchain.sources.reference_file.read_bytes())
    return h.hexdigest()[:16]


def run(args, assignment: Assignment, toolchain: Toolchain, allow_unsafe: bool) -> int:
    """The batch; exit 0 with every output written, 2 for unusable input, 1 for the grader's failure."""
    formats = tuple(f for f in args.formats.split(",") if f)
    if any(f not in FORMATS for f in formats):
        print(f"kfgrade: --formats takes {', '.join(FORMATS)}", file=sys.stderr)
        return 2
    try:
        download = read_input(args.input)
    except IntakeError as e:
        print(f"kfgrade: cannot read the submissions: {e}", file=sys.stderr)
        return 2
    skipped = list(download.budget.skipped)  # the download's own; a submission's zips are in its notes
    students, stray = group_submissions(download.files, download.budget)
    if not students:
        print(f"kfgrade: {args.input} holds no Moodle submission folders or files "
              "(named 'Full Name_12345_assignsubmission_file...')", file=sys.stderr)
        return 2
    try:
        sandbox = open_sandbox(allow_unsafe)
    except SandboxUnavailable as e:
        print(f"kfgrade: refusing to run submitted code without a sandbox: {e}", file=sys.stderr)
        return 1
    args.out.mkdir(parents=True, exist_ok=True)
    store = ResultStore(args.out / "results.sqlite")
    try:
        run_batch(students, store, assignment=assignment, toolchain=toolchain, sandbox=sandbox, jobs=args.jobs,
                  lang=args.lang, regrade=args.regrade, config=configuration(assignment, toolchain))
        results = current_results(store, students)
    finally:
        store.close()
    write_grades_csv(results, args.out / "grades.csv")
    write_results_json(results, args.out / "results")
    write_formats(results, args.out / "results", formats)
    write_feedback_zip(results, args.out / "feedback.zip")
    notes = [f"not a Moodle submission, ignored: {p}" for p in stray[:50]]
    notes += skipped[:50]
    if args.worksheet:
        notes += fill_worksheet(args.worksheet, results, args.out / "worksheet.csv")
    sources = {s.participant_id: s.source.decode("utf-8", "replace") for s in students if s.source}
    summary = summarise(results, sources, assignment.template.read_text(encoding="utf-8"), notes)
    (args.out / "summary.html").write_text(summary.html(), encoding="utf-8")
    print(summary.text(), end="")
    print(f"kfgrade: wrote {args.out}/grades.csv, feedback.zip, summary.html, results/"
          + (", worksheet.csv" if args.worksheet else ""))
    return 0
