"""Performance of grading, measured side by side in one run (medians; ratios).

    .venv/bin/python bench/performance.py [--runs 7] [--counts 50,200] [--skip-batch]

1. One correct submission: the wall time of `kfgrade grade` (a new process, as a
   user runs it) against a bare `g++ -c keyframe_sample.cpp` with the template's
   include path, interleaved run by run, and the ratio.
2. The breakdown of one grading in-process: compile, link, each part's run, the
   comparison, the report.
3. Peak memory: the largest process of one grading, and of a batch.
4. Batch throughput for each count: `kfgrade batch --jobs 1`, `--jobs 2`, and a plain
   sequential loop of `kfgrade grade` over the same files.
5. How the time grows with the number of scenarios and of samples per segment.

The harness, the reference, its samples and the precompiled header are built once
(a first, untimed, grading) and cached, as they are for every grading after the first.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT))
sys.path.insert(0, str(PROJECT / "tests"))

from grader.build import Toolchain  # noqa: E402
from grader.pipeline import grade_submission  # noqa: E402
from grader.reporters import RENDERERS  # noqa: E402
from grader.rubric import FUNCTION_PARTS, load_assignment  # noqa: E402
from grader.sandbox import open_sandbox  # noqa: E402
from grader.scenarios import every_segment  # noqa: E402
from grader.timings import Timings  # noqa: E402
from moodle_class import make_class  # noqa: E402

SUBMISSION = PROJECT / "reference" / "keyframe_sample.cpp"
KFGRADE = str(PROJECT / ".venv" / "bin" / "kfgrade")


def timed(argv: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def peak_rss_mib(argv: list[str]) -> float:
    """The largest resident set of any process of the command (a fresh counter a command)."""
    probe = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, "
             "stderr=subprocess.DEVNULL); print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    out = subprocess.run([sys.executable, "-c", probe, *argv], capture_output=True, text=True, check=True)
    return int(out.stdout) / 1024


def one_submission(runs: int, bare: list[str]) -> float:
    cli = [KFGRADE, "grade", str(SUBMISSION), "--format", "json"]
    samples = {"kfgrade grade (CLI)": [], "bare g++ -c": []}
    for _ in range(runs):  # interleaved: load on the machine hits both alike
        samples["kfgrade grade (CLI)"].append(timed(cli))
        samples["bare g++ -c"].append(timed(bare))
    medians = {k: statistics.median(v) for k, v in samples.items()}
    ratio = medians["kfgrade grade (CLI)"] / medians["bare g++ -c"]
    print(f"\n1. one correct submission ({SUBMISSION.relative_to(PROJECT)}), median of {runs}")
    for name, value in medians.items():
        print(f"   {name:24s} {value:6.3f} s")
    print(f"   grade / bare compile     {ratio:6.2f}")
    return ratio


def breakdown(runs: int, assignment, toolchain, sandbox) -> None:
    data = SUBMISSION.read_bytes()
    stages: dict[str, list[float]] = {}
    for _ in range(runs):
        timings = Timings()
        start = time.perf_counter()
        report = grade_submission(data, assignment=assignment, toolchain=toolchain, sandbox=sandbox, timings=timings)
        with timings.span("report (JSON)"):
            RENDERERS["json"](report, "en")
        timings.seconds["total in-process"] = time.perf_counter() - start
        for name, value in timings.seconds.items():
            stages.setdefault(name, []).append(value)
    print(f"\n2. breakdown of one grading in-process, median of {runs} (parts run at once: their spans overlap)")
    for name, values in stages.items():
        print(f"   {name:28s} {statistics.median(values) * 1000:7.1f} ms")


def memory(bare: list[str], zip_path: Path) -> None:
    print("\n3. peak memory (the largest process)")
    print(f"   kfgrade grade              {peak_rss_mib([KFGRADE, 'grade', str(SUBMISSION)]):7.1f} MiB")
    print(f"   bare g++ -c                {peak_rss_mib(bare):7.1f} MiB")
    with tempfile.TemporaryDirectory() as out:
        rss = peak_rss_mib([KFGRADE, "batch", str(zip_path), "--out", out, "--jobs", "2"])
    print(f"   kfgrade batch --jobs 2     {rss:7.1f} MiB")


def batch(counts: list[int]) -> float:
    print("\n4. batch throughput (submissions a minute; speed-up over --jobs 1)")
    speedup = 0.0
    for count in counts:
        with tempfile.TemporaryDirectory() as tmp:
            zip_path = Path(tmp) / "class.zip"
            make_class(zip_path, count, awkward=False)
            files = Path(tmp) / "files"
            with zipfile.ZipFile(zip_path) as z:
                z.extractall(files)
            sources = sorted(p for p in files.rglob("*.cpp"))
            times = {}
            for jobs in (1, 2):
                times[f"batch --jobs {jobs}"] = timed([KFGRADE, "batch", str(zip_path), "--out",
                                                       str(Path(tmp) / f"out{jobs}"), "--jobs", str(jobs)])
            # the same batch again: nothing is left to grade, so this is the intake and every
            # output (worksheet aside): grades, results, reports, feedback.zip and summary.html
            outputs = timed([KFGRADE, "batch", str(zip_path), "--out", str(Path(tmp) / "out2"), "--jobs", "2"])
            start = time.perf_counter()
            for source in sources:
                subprocess.run([KFGRADE, "grade", str(source), "--format", "json"], stdout=subprocess.DEVNULL,
                               check=True)
            times["loop of kfgrade grade"] = time.perf_counter() - start
        base = times["batch --jobs 1"]
        print(f"   {count} submissions:")
        for name, value in times.items():
            print(f"     {name:22s} {value:7.1f} s  {count / value * 60:6.1f} a minute  {base / value:5.2f} x")
        print(f"     the outputs alone        {outputs:7.2f} s  (a rerun with nothing to grade; "
              f"target < 2 s for 200: {outputs / 2.0:.2f} of it)")
        speedup = base / times["batch --jobs 2"]
    return speedup


def scaled(assignment, scenarios: int, density: int):
    """The assignment with each function part's scenarios repeated and its samples made denser."""
    parts = []
    for part in assignment.parts:
        if part.id not in FUNCTION_PARTS:
            parts.append(part)
            continue
        many = []
        for copy in range(scenarios):
            for sc in part.function_scenarios:
                s_values = sorted({round(i / (4 * density), 6) for i in range(4 * density + 1)})
                queries = every_segment(len(sc.keys), s_values) if density > 1 else sc.queries
                many.append(dataclasses.replace(sc, name=f"{sc.name}~{copy}", queries=queries))
        parts.append(dataclasses.replace(part, function_scenarios=tuple(many)))
    return dataclasses.replace(assignment, parts=tuple(parts))


def growth(runs: int, assignment, toolchain, sandbox) -> None:
    data = SUBMISSION.read_bytes()
    print(f"\n5. growth with scenarios and samples (in-process, median of {runs})")
    base = None
    for scenarios, density in ((1, 1), (4, 1), (16, 1), (1, 4), (1, 16), (4, 4)):
        variant = scaled(assignment, scenarios, density)
        samples = sum(len(sc.queries) for p in variant.parts if p.id in FUNCTION_PARTS for sc in p.function_scenarios)
        grade_submission(data, assignment=variant, toolchain=toolchain, sandbox=sandbox)  # the reference's samples
        values = []
        for _ in range(runs):
            start = time.perf_counter()
            report = grade_submission(data, assignment=variant, toolchain=toolchain, sandbox=sandbox)
            values.append(time.perf_counter() - start)
            assert report.score == report.max_score, json.dumps(RENDERERS["json"](report, "en"))[:500]
        value = statistics.median(values)
        base = base or value
        print(f"   scenarios x{scenarios:<3d} samples/segment x{density:<3d} {samples:6d} samples  "
              f"{value:6.3f} s  {value / base:5.2f} x")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--counts", default="50,200")
    parser.add_argument("--skip-batch", action="store_true")
    args = parser.parse_args()
    assignment, toolchain, sandbox = load_assignment(), Toolchain(), open_sandbox(allow_rlimits_only=False)
    grade_submission(SUBMISSION.read_bytes(), assignment=assignment, toolchain=toolchain, sandbox=sandbox)  # warm
    resource.getrusage(resource.RUSAGE_SELF)
    with tempfile.TemporaryDirectory() as tmp:
        bare = ["g++", "-std=c++17", "-O0", "-I", str(PROJECT / "student_template"), "-c", str(SUBMISSION),
                "-o", str(Path(tmp) / "bare.o")]
        ratio = one_submission(args.runs, bare)
        breakdown(args.runs, assignment, toolchain, sandbox)
        zip_path = Path(tmp) / "class.zip"
        make_class(zip_path, 20, awkward=False)
        memory(bare, zip_path)
    speedup = batch([int(c) for c in args.counts.split(",")]) if not args.skip_batch else None
    growth(max(3, args.runs // 2), assignment, toolchain, sandbox)
    print(f"\nsummary: grade / bare compile {ratio:.2f} (target <= 1.0)"
          + (f"; batch speed-up with 2 jobs {speedup:.2f} x (target >= 1.8)" if speedup else ""))


if __name__ == "__main__":
    main()
