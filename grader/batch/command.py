"""`kfgrade batch`: read the download, grade what is not done, write every output."""

from __future__ import annotations

import hashlib
import sys

from ..build import Toolchain
from ..rubric import Assignment
from ..sandbox import SandboxUnavailable, open_sandbox
from .grading import current_results, run_batch
from .intake import IntakeError, group_submissions, read_input
from .outputs import write_feedback_zip, write_formats, write_grades_csv, write_results_json
from .store import ResultStore
from .summary import summarise
from .worksheet import fill_worksheet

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
    print(upload_steps(args.out, bool(args.worksheet)), end="")
    return 0


def upload_steps(out, with_worksheet: bool) -> str:
    """How to take the outputs into Moodle, in the order that works: the worksheet first (the
    feedback zip creates grade records dated now, which would make every worksheet row
    stale), then the feedback files; and what to do if it was done the other way round."""
    steps = []
    if with_worksheet:
        steps.append(f"In the assignment, View all submissions > Grading action > Upload grading worksheet: "
                     f"{out}/worksheet.csv (encoding UTF-8, the separator said above).")
    steps.append(f"Then Grading action > Upload multiple feedback files in a zip: {out}/feedback.zip.")
    lines = ["To put these into Moodle, in this order:"] + [f"  {i}. {s}" for i, s in enumerate(steps, 1)]
    if with_worksheet:
        lines.append("  If the feedback zip went first, upload the worksheet again and tick 'Allow updating "
                     "records that have been modified more recently in Moodle than in the spreadsheet'.")
    return "\n".join(lines) + "\n"
