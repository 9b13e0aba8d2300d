"""The command line: `kfgrade grade FILE`, `vpl-evaluate`, `vpl-bundle`, `batch`, `serve`,
`worker --queue URL`, `changes FILE`, `exercises --out FILE`, `cache --build` and
`reference --check|--update`."""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

# Only light modules here: `grade` starts the compiler before the rest (numpy, the
# scenarios, the reporters) is imported, inside the commands.
from .build import BuildError, Sources, Toolchain
from .ingest import read_source_file
from .sandbox import Sandbox, SandboxMode, SandboxUnavailable, filter_or_none, open_sandbox, probe_bubblewrap

UNSAFE_ENV = "KFGRADE_UNSAFE_RLIMITS_ONLY"
REPORT_FORMATS = ("json", "text", "vpl", "html")  # reporters.RENDERERS' keys, without importing them


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="kfgrade", description="Grades keyframe_sample.cpp (keyframe animation).")
    sub = parser.add_subparsers(dest="command", required=True)
    grade = sub.add_parser("grade", help="grade one keyframe_sample.cpp")
    grade.add_argument("file", type=Path)
    grade.add_argument("--format", choices=REPORT_FORMATS, default="text")
    grade.add_argument("--lang", choices=["en", "ja"], default="en")
    grade.add_argument("--unsafe-rlimits-only", action="store_true",
                       help=f"UNSAFE: where bubblewrap cannot run, confine the submission by rlimits alone "
                            f"(also ${UNSAFE_ENV}=1); only inside an outer sandbox such as VPL's jail")
    _common(grade)
    evaluate = sub.add_parser("vpl-evaluate", help="inside Moodle VPL's jail: grade the submission VPL's "
                                                   "environment names, print VPL's protocol")
    evaluate.add_argument("--unsafe-rlimits-only", action="store_true", help="as for grade")
    evaluate.add_argument("--pane", type=Path, help="write here the compile pane's line: whether the file was "
                                                    "graded, in the student's language")
    _common(evaluate)
    bundle = sub.add_parser("vpl-bundle", help="write a VPL activity's execution files and instructor guide")
    bundle.add_argument("--out", type=Path, required=True)
    bundle.add_argument("--unsafe-rlimits-only", action="store_true",
                        help="UNSAFE: grade even where bubblewrap cannot run in the jail (see the guide)")
    _common(bundle)
    batch = sub.add_parser("batch", help="grade Moodle's 'download all submissions' zip (or its folder)")
    batch.add_argument("input", type=Path)
    batch.add_argument("--out", type=Path, required=True)
    batch.add_argument("--worksheet", type=Path, help="Moodle's grading worksheet (CSV) to fill")
    batch.add_argument("--regrade", action="store_true", help="grade again what is already done")
    batch.add_argument("--formats", default="", help="also write these per submission: gradescope,prairielearn")
    batch.add_argument("--lang", choices=["en", "ja"], default="en")
    batch.add_argument("--unsafe-rlimits-only", action="store_true", help="as for grade")
    _common(batch)
    serve = sub.add_parser("serve", help="the grading service: an HTTP API, a page for students, one for instructors")
    serve.add_argument("--host", default="127.0.0.1")
    serve.add_argument("--port", type=int, default=8000)
    serve.add_argument("--data", type=Path, default=Path(os.environ.get("KFGRADE_DATA", "kfgrade-data")),
                       help="folder of the job queue (jobs.sqlite) and the instructor token (default: $KFGRADE_DATA, "
                            "else ./kfgrade-data)")
    serve.add_argument("--queue-limit", type=int, default=200, help="queued jobs at most; then 429")
    serve.add_argument("--max-upload-kib", type=int, default=2048, help="largest upload; then 413")
    serve.add_argument("--rate-per-minute", type=float, default=12.0,
                       help="submissions a client may make a minute on average (0: no limit)")
    serve.add_argument("--rate-burst", type=int, default=6, help="submissions a client may make at once")
    serve.add_argument("--connections-per-client", type=int, default=64, metavar="N",  # front_door.PER_CLIENT
                       help="open connections an address (an IPv6 /64) may hold; more are closed at once")
    serve.add_argument("--forwarded-allow-ips", default="", metavar="IPS",
                       help="proxies (comma-separated addresses) whose X-Forwarded-For names the client; "
                            "default none: the client is the connection's peer")
    serve.add_argument("--unsafe-rlimits-only", action="store_true", help="as for grade")
    serve.add_argument("--queue", default=None, metavar="URL|PATH",
                       help="the job queue: a SQLite file (default DATA/jobs.sqlite) or a postgresql:// URL, "
                            "shared by every front end and grading node")
    serve.add_argument("--workers", type=int, default=None,
                       help="grading workers in this process (default --jobs; 0: a front end only)")
    serve.add_argument("--pictures-when-opened-only", action="store_true",
                       help="draw a report's pictures only when it is opened, not also while there is nothing to grade")
    _common(serve)
    worker = sub.add_parser("worker", help="a grading node of a shared queue: grade jobs, serve nothing")
    worker.add_argument("--queue", required=True, metavar="URL", help="the shared queue's postgresql:// URL")
    worker.add_argument("--queue-limit", type=int, default=200, help=argparse.SUPPRESS)
    worker.add_argument("--unsafe-rlimits-only", action="store_true", help="as for grade")
    worker.add_argument("--pictures-when-opened-only", action="store_true", help="as for serve")
    worker.add_argument("--alive-file", type=Path, help="touch this file every 5 s while the node runs (a container's "
                                                        "health check: the node serves no HTTP)")
    _common(worker)
    changes = sub.add_parser("changes", help="list the definitions a keyframe_sample.cpp changed or added against "
                                              "the template, as listings for the report")
    changes.add_argument("file", type=Path)
    changes.add_argument("--format", choices=("latex", "markdown", "text"), default="text")
    changes.add_argument("--lang", choices=["en", "ja"], default="ja")
    _common(changes)
    exercises = sub.add_parser("exercises", help="write the exercises (演習問題) as a Moodle XML question bank, "
                                                  "answered by the reference")
    exercises.add_argument("--out", type=Path, required=True)
    exercises.add_argument("--count", type=int, default=30, help="how many questions (default 30)")
    exercises.add_argument("--lang", choices=["en", "ja"], default="ja")
    _common(exercises)
    cache = sub.add_parser("cache", help="build what every grading shares, once (at install time, as root: "
                                         "then every VPL evaluation starts warm)")
    cache.add_argument("--build", action="store_true", required=True)
    _common(cache)
    check = sub.add_parser("assignment", help="check an assignment file: the reference passes, every mutant is "
                                              "caught and named, every regime of coverage.toml is reached")
    check.add_argument("action", choices=["check"])
    check.add_argument("file", help="an assignment file, or the name of one that comes with kfgrade (report, ...)")
    check.add_argument("--reference", type=Path, default=None, help="an instructor's own model answer")
    check.add_argument("--seed", type=int, default=None, help="the random scenarios' seed (default: the file's)")
    check.add_argument("--jobs", type=positive_int, default=2, help="parts run at once (default 2)")
    ref = sub.add_parser("reference", help="check the reference against its golden answers, or update them")
    mode = ref.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="recompile, resample, fail on any drift")
    mode.add_argument("--update", action="store_true", help="rewrite reference/goldens.json")
    _common(ref)
    return parser


def positive_int(text: str) -> int:
    """A count of at least 1 (argparse refuses anything else with its usage line)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be 1 or more: {text}")
    return value


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--assignment", default="report",
                   help="the rubric: an assignment TOML file, or the name of one that comes with kfgrade "
                        "(report, drill_yaw_wrap, drill_conjugate)")
    p.add_argument("--seed", type=int, default=None,
                   help="seed of the random scenarios (default: $KFGRADE_SEED, else the assignment's)")
    p.add_argument("--reference", type=Path, default=None, help="an instructor's own model answer")
    p.add_argument("--jobs", type=positive_int, default=len(os.sched_getaffinity(0)) or 2,  # the CPUs it may use
                   help="parallel processes (for serve: workers, each grading one submission)")


def _changes(args, assignment) -> int:
    """`kfgrade changes FILE`: the listing on stdout (UTF-8, whatever the file's encoding)."""
    from .changes import changes
    from .ingest import Refusal, decode_source
    from .reporters.listing import render

    try:
        data, size = read_source_file(args.file)
    except OSError as e:
        print(f"kfgrade: cannot read {args.file}: {e.strerror}", file=sys.stderr)
        return 2
    decoded = decode_source(data, size)
    if isinstance(decoded, Refusal):
        print(f"kfgrade: {decoded.reason_ja if args.lang == 'ja' else decoded.reason_en}", file=sys.stderr)
        return 2
    template = assignment.template.read_text(encoding="utf-8")
    listing = render(changes(decoded.text, template), args.format, args.lang, args.file.name)
    if hasattr(sys.stdout, "buffer"):  # UTF-8 whatever the terminal's locale says
        sys.stdout.flush()
        sys.stdout.buffer.write(listing.encode("utf-8"))
        sys.stdout.buffer.flush()
    else:
        sys.stdout.write(listing)
    return 0


def _exercises(args, assignment) -> int:
    """`kfgrade exercises --out FILE`: the question bank, the same for the same seed."""
    from .exercises import generate, moodle_xml

    if not 1 <= args.count <= 1000:
        print("kfgrade: --count takes 1 to 1000 questions", file=sys.stderr)
        return 2
    questions = generate(args.count, assignment.seed, args.lang, _toolchain(args))  # --seed, or the assignment's
    args.out.write_text(moodle_xml(questions, args.lang), encoding="utf-8")
    print(f"kfgrade: wrote {len(questions)} questions to {args.out} (seed {assignment.seed})")
    return 0


def _toolchain(args) -> Toolchain:
    sources = Sources() if args.reference is None else Sources(reference_file=args.reference.resolve())
    return Toolchain(sources)


def _allow_unsafe(args) -> bool:
    """--unsafe-rlimits-only, or $KFGRADE_UNSAFE_RLIMITS_ONLY=1."""
    return args.unsafe_rlimits_only or os.environ.get(UNSAFE_ENV) == "1"


def _seed(args) -> int | None:
    if args.seed is not None:
        return args.seed
    env = os.environ.get("KFGRADE_SEED")
    return int(env) if env and env.lstrip("-").isdigit() else None


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (0 result, 1 the grader's own failure, 2 usage)."""
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return int(e.code or 0)
    if args.command == "grade":
        return _grade(args)
    if args.command == "assignment":
        return _check_assignment(args)
    assignment = _assignment(args)
    if assignment is None:
        return 2
    if args.command == "vpl-evaluate":
        return _vpl_evaluate(args, assignment)
    if args.command == "vpl-bundle":
        return _vpl_bundle(args, assignment)
    if args.command == "batch":
        from .batch import command as batch_command
        return batch_command.run(args, assignment, _toolchain(args), _allow_unsafe(args))
    if args.command == "changes":
        return _changes(args, assignment)
    if args.command == "exercises":
        return _exercises(args, assignment)
    if args.command == "cache":
        from .cache_command import build_cache
        toolchain = _toolchain(args)
        for line in build_cache(toolchain):
            print(f"kfgrade: built {line}")
        print(f"kfgrade: the cache {toolchain.cache_dir} is ready"
              + ("; other users read it, and cannot change it" if os.geteuid() == 0 else ""))
        return 0
    if args.command == "serve":
        from .service import command  # the web stack loads only for this command
        return command.run(args, assignment, _toolchain(args), _allow_unsafe(args))
    if args.command == "worker":
        from .service import command
        return command.run_worker(args, assignment, _toolchain(args), _allow_unsafe(args))
    return _reference(args, assignment)


def _check_assignment(args) -> int:
    """kfgrade assignment check FILE: 0 when it passes, 1 when it does not, 2 for a usage error."""
    try:
        from .assignment_check import check_assignment, render
        import scipy  # noqa: F401  the oracle's; a grading needs none of it
    except ImportError:
        print("kfgrade: the check needs scipy (the oracle it proves the model answer against): "
              ".venv/bin/pip install -e '.[check]'", file=sys.stderr)
        return 1
    from .rubric import RubricError, load_assignment
    if args.reference is not None and not args.reference.is_file():
        print(f"kfgrade: no such model answer: {args.reference}", file=sys.stderr)
        return 2
    from .rubric import assignment_names, resolve_assignment
    if not resolve_assignment(args.file).is_file():
        print(f"kfgrade: no assignment file {args.file} (give a path, or one of: {', '.join(assignment_names())})",
              file=sys.stderr)
        return 2
    try:
        assignment = load_assignment(args.file, _seed(args))
    except (OSError, RubricError, KeyError, ValueError) as e:
        print(f"kfgrade: cannot read the assignment {args.file}: {e}", file=sys.stderr)
        return 2
    from .sandbox import SandboxUnavailable, open_sandbox
    try:
        sandbox = open_sandbox(allow_rlimits_only=False)
    except SandboxUnavailable as e:
        print(f"kfgrade: {e}", file=sys.stderr)
        return 1
    from .build import BuildError
    try:
        check = check_assignment(assignment, _toolchain(args), sandbox, jobs=args.jobs)
    except BuildError as e:
        print(f"kfgrade: the model answer {args.reference or 'reference/keyframe_sample.cpp'} could not be built "
              f"with the mutants and the harness: {e}", file=sys.stderr)
        return 1
    sys.stdout.write(render(check))
    return 0 if check.passed else 1


def _assignment(args):
    """The assignment of --assignment, or None (and why, on stderr)."""
    from .rubric import RubricError, load_assignment
    try:
        return load_assignment(args.assignment, _seed(args))
    except (OSError, RubricError, KeyError, ValueError) as e:
        print(f"kfgrade: cannot read the assignment {args.assignment}: {e}", file=sys.stderr)
        return None


def _vpl_evaluate(args, assignment) -> int:
    from . import vpl
    env = vpl.VplEnvironment.from_env(os.environ)
    sources = _toolchain(args).sources
    answer = vpl.evaluate(env, Path.cwd(), assignment=assignment, sources=sources, allow_unsafe=_allow_unsafe(args),
                          jobs=args.jobs)
    sys.stdout.write(answer.text)
    if args.pane is not None:
        from . import catalogue
        said = "vpl_script_graded" if answer.graded else "vpl_script_refused"
        args.pane.write_text(catalogue.phrase(said, env.lang) + "\n", encoding="utf-8")
    return 0


def _vpl_bundle(args, assignment) -> int:
    from . import vpl
    if args.reference is not None and not args.reference.is_file():
        print(f"kfgrade: no such model answer: {args.reference}", file=sys.stderr)
        return 2
    written = vpl.write_bundle(args.out, assignment, reference=args.reference, seed=args.seed,
                               unsafe=args.unsafe_rlimits_only)
    print(f"kfgrade: wrote the VPL activity for {assignment.id} to {args.out}:")
    print("\n".join(f"  {p.relative_to(args.out)}" for p in written))
    print(f"  then read {args.out / 'GUIDE.md'} (日本語: GUIDE.ja.md)")
    return 0


def _grade(args) -> int:
    try:
        data, size = read_source_file(args.file)
    except OSError as e:
        print(f"kfgrade: cannot read {args.file}: {e.strerror}", file=sys.stderr)
        return 2
    toolchain = _toolchain(args)
    from .head_start import HeadStart
    # g++ starts now, in bubblewrap, and whether bubblewrap works here is asked meanwhile
    # (where it does not, that compile fails at once, without running anything)
    started = HeadStart(data, toolchain=toolchain, sandbox=Sandbox(SandboxMode.BUBBLEWRAP, seccomp=filter_or_none()),
                        size=max(size, len(data)))
    try:
        sandbox = open_sandbox(_allow_unsafe(args), probe_bubblewrap())
    except SandboxUnavailable as e:
        started.close()
        return _refuse_without_sandbox(args, e)
    if not sandbox.safe:  # rlimits only, as asked: begin again without bubblewrap
        started.close()
        started = HeadStart(data, toolchain=toolchain, sandbox=sandbox, size=max(size, len(data)))
    try:
        assignment = _assignment(args)  # numpy and the rest load meanwhile
        if assignment is None:
            return 2
        from .pipeline import grade_submission
        from .reporters import RENDERERS, html_report
        from .result import Status
        drawn = html_report.DrawnWhileFilming(args.lang)
        report = grade_submission(data, assignment=assignment, toolchain=toolchain, sandbox=sandbox,
                                  file_name=args.file.name, lang=args.lang, jobs=args.jobs, head_start=started,
                                  pictures=args.format == "html", while_filming=drawn)
    finally:
        started.close()
    if args.format == "html":
        sys.stdout.write(drawn.page(report))
    else:
        sys.stdout.write(RENDERERS[args.format](report, args.lang))
    return 1 if report.status is Status.INTERNAL_ERROR else 0


def _refuse_without_sandbox(args, e: SandboxUnavailable) -> int:
    from .pipeline import empty_parts
    from .reporters import RENDERERS
    from .result import Report, Status
    reason = (f"refusing to run submitted code without a sandbox: {e}. Run kfgrade where user namespaces are "
              f"allowed, or, inside an outer sandbox only, pass --unsafe-rlimits-only.")
    print(f"kfgrade: {reason}", file=sys.stderr)
    assignment = _assignment(args)
    if assignment is None:
        return 2
    report = Report(Status.INTERNAL_ERROR, empty_parts(assignment), args.file.name, reason=reason)
    sys.stdout.write(RENDERERS[args.format](report, args.lang))
    return 1


def _reference(args, assignment) -> int:
    from . import goldens
    try:
        with tempfile.TemporaryDirectory(prefix="kfgrade-fresh-") as fresh:  # recompile: no cached build
            toolchain = _toolchain(args)
            now = goldens.collect(assignment, Toolchain(toolchain.sources, Path(fresh)))
    except BuildError as e:
        print(f"kfgrade: {e}", file=sys.stderr)
        return 1
    if args.update:
        goldens.write(now)
        print(f"kfgrade: wrote {goldens.GOLDENS_FILE}")
        return 0
    try:
        golden = json.loads(goldens.GOLDENS_FILE.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        print(f"kfgrade: no readable goldens ({e}); run `kfgrade reference --update` once", file=sys.stderr)
        return 1
    diffs = goldens.differences(golden, now)
    if diffs:
        print(f"kfgrade: the reference drifted from {goldens.GOLDENS_FILE} ({len(diffs)} samples):")
        print("\n".join("  " + d for d in diffs[:200]))
        return 1
    print(f"kfgrade: the reference matches its goldens ({sum(len(v) for v in now.values())} scenarios)")
    return 0


def entry() -> None:
    """console_scripts entry. After `grade`, everything is written and closed when main
    returns: it exits at once, without tearing down numpy and the rest (measured: a tenth
    of its time). Every other command (serve and batch above all, with their databases,
    pools and files) ends normally, finalisers and all."""
    argv = sys.argv[1:]
    status = main(argv)
    if argv[:1] != ["grade"]:
        sys.exit(status)
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except BrokenPipeError:
        pass
    os._exit(status)
