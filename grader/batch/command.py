"""`kfgrade batch`: read the download, grade what is not done, write every output."""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path

from .. import catalogue
from ..build import Toolchain
from ..grading_folders import sweep_left_folders
from ..rubric import Assignment
from ..sandbox import open_sandbox_or_refuse
from .grading import current_results, run_batch
from .intake import IntakeError, group_submissions, read_input
from .outputs import write_feedback_zip, write_formats, write_grades_csv, write_reports, write_results_json
from .store import ResultStore
from .summary import summarise
from .worksheet import SEPARATOR_WORDS, fill_worksheet, worksheet_has_teams

FORMATS = ("gradescope", "prairielearn")


def configuration(assignment: Assignment, toolchain: Toolchain, lang: str) -> str:
    """What a stored result depends on besides the submission, so that a resumed batch never
    serves a stale one: the assignment as loaded (its parts, weights, tolerances, seed and
    every scenario's keyframes, so an edited scenarios.toml counts), the template, the
    reference and its mutants, the language the feedback is written in, and the grader's own
    code (the harness, the diagnoses, the reporters): any change regrades."""
    h = hashlib.sha256()
    h.update(repr((assignment.id, assignment.parts, assignment.tolerance, assignment.seed)).encode())
    for path in (assignment.template, toolchain.sources.reference_file, toolchain.sources.mutants_file):
        h.update(path.read_bytes())
    h.update(lang.encode())
    h.update(grader_code_hash().encode())
    return h.hexdigest()[:16]


def grader_code_hash() -> str:
    """A hash of every file of the grader package (Python, the harness's C++, the assignment
    files): the version of the grader that made a result."""
    root = Path(__file__).resolve().parent.parent
    h = hashlib.sha256()
    for path in sorted(root.rglob("*")):
        if path.is_file() and path.suffix in (".py", ".cpp", ".h", ".c", ".toml", ".html", ".js", ".css"):
            h.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


def run(args, assignment: Assignment, toolchain: Toolchain, allow_unsafe: bool) -> int:
    """The batch; exit 0 with every output written, 2 for unusable input, 1 for the grader's failure."""
    lang = args.lang

    def word(key: str, **facts) -> str:
        return catalogue.batch_word(key, lang, **facts)

    formats = tuple(f for f in args.formats.split(",") if f)
    if any(f not in FORMATS for f in formats):
        print(word("formats_usage", formats=", ".join(FORMATS)), file=sys.stderr)
        return 2
    if args.worksheet and not args.worksheet.is_file():  # said before a class is graded, not after
        print(word("no_worksheet", path=args.worksheet), file=sys.stderr)
        return 2
    try:
        download = read_input(args.input, lang)
    except IntakeError as e:
        print(word("cannot_read", error=e), file=sys.stderr)
        return 2
    skipped = list(download.budget.skipped)  # the download's own; a submission's zips are in its notes
    teams = bool(args.worksheet) and args.worksheet.is_file() and worksheet_has_teams(args.worksheet)
    students, stray = group_submissions(download.files, download.budget, teams=teams, lang=lang)
    if not students:
        print(word("no_folders", path=args.input), file=sys.stderr)
        return 2
    sandbox = open_sandbox_or_refuse(allow_unsafe, "run submitted code")
    if sandbox is None:
        return 1
    swept = sweep_left_folders()
    if swept.folders:
        print(word("swept", folders=swept.folders, mib=swept.bytes / 2**20, where=", ".join(swept.parents)),
              file=sys.stderr)
    args.out.mkdir(parents=True, exist_ok=True)
    store = ResultStore(args.out / "results.sqlite")
    try:
        run_batch(students, store, assignment=assignment, toolchain=toolchain, sandbox=sandbox, jobs=args.jobs,
                  lang=args.lang, regrade=args.regrade, config=configuration(assignment, toolchain, args.lang))
        results = current_results(store, students)
    except KeyboardInterrupt:  # what is done is stored: the same command goes on from there
        print("\n" + word("interrupted", done=store.count()), file=sys.stderr)
        return 130
    finally:
        store.close()
    write_grades_csv(results, args.out / "grades.csv", lang)
    write_results_json(results, args.out / "results")
    write_formats(results, args.out / "results", formats)
    notes = write_feedback_zip(results, args.out / "feedback.zip", lang)
    if students[0].team:
        notes.append(word("teams", count=len(students)))
    notes += [word("stray", path=p) for p in stray[:50]]
    notes += skipped[:50]
    separator = None
    if args.worksheet:
        filled = fill_worksheet(args.worksheet, results, args.out / "worksheet.csv", lang)
        notes += filled.notes
        separator = filled.separator
    sources = {s.participant_id: s.source.decode("utf-8", "replace") for s in students if s.source}
    links = write_reports(results, args.out / "reports")
    summary = summarise(results, sources, assignment.template.read_text(encoding="utf-8"), notes, lang, links)
    (args.out / "summary.html").write_text(summary.html(), encoding="utf-8")
    print(summary.text(), end="")
    print(word("wrote", out=args.out, worksheet=word("wrote_worksheet") if args.worksheet else ""))
    print(upload_steps(args.out, separator, lang), end="")
    return 0


def upload_steps(out, separator: str | None, lang: str = "en") -> str:
    """How to take the outputs into Moodle, in the order that works, naming its menus as a
    Moodle in ``lang`` does: the worksheet first (``separator``, the one it was written with,
    if one was filled; the feedback zip creates grade records dated now, which would make
    every worksheet row stale), then the feedback files; and what to do if it was done the
    other way round."""
    steps = []
    if separator is not None:
        steps.append(catalogue.batch_word("step_worksheet", lang, out=out,
                                          separator=catalogue.batch_word(SEPARATOR_WORDS[separator], lang)))
    steps.append(catalogue.batch_word("step_zip_then" if steps else "step_zip_first", lang, out=out))
    lines = [catalogue.batch_word("steps_heading", lang)] + [f"  {i}. {s}" for i, s in enumerate(steps, 1)]
    if separator is not None:
        lines.append("  " + catalogue.batch_word("step_order", lang))
    return "\n".join(lines) + "\n"
