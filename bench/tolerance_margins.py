"""Why the tolerances are what they are: the errors of correct variants and of
known mistakes, per part, beside the tolerance.

    .venv/bin/python bench/tolerance_margins.py

For each function part: the worst error of every correct variant in the corpus
(tests/corpus/correct_*.cpp), of every correct whole program of tests/holdout (those
expected at 100), and of the template-given code, and, for every
mutant of the reference, its worst error in each scenario (where a mistake
shows at all, it must stand well above the tolerance; where it cannot show,
e.g. time-blind tangents on evenly spaced keys, it is near 0).
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

import numpy as np

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT))
sys.path.insert(0, str(PROJECT / "tests"))

from corpus_entries import corpus_entries  # noqa: E402
from grader import compare  # noqa: E402
from grader.build import Toolchain  # noqa: E402
from grader.ingest import decode_source  # noqa: E402
from grader.reference_runs import ReferenceRuns  # noqa: E402
from grader.rubric import FUNCTION_PARTS, load_assignment  # noqa: E402
from grader.run import KEYS_IN_GLOBAL, STUDENT, run_functions  # noqa: E402
from grader.sandbox import open_sandbox  # noqa: E402


def worst_per_scenario(part, rubric, got, expected) -> list[float]:
    return [float(compare.sample_errors(part, g, e, sc.size).max())
            for sc, g, e in zip(rubric.function_scenarios, got, expected)]


def main() -> None:
    assignment, toolchain, sandbox = load_assignment(), Toolchain(), open_sandbox(allow_rlimits_only=False)
    correct = {e.name: e.source() for e in corpus_entries() if e.name.startswith("correct_")}
    for path in sorted((PROJECT / "tests" / "holdout").glob("*.cpp")):
        if json.loads(path.with_suffix(".expected.json").read_text(encoding="utf-8"))["result"]["score"] == 100:
            correct[f"holdout/{path.stem}"] = decode_source(path.read_bytes()).text
    with tempfile.TemporaryDirectory(prefix="kfgrade-margins-") as tmp:
        work = Path(tmp)
        work.chmod(0o711)  # as root, each compile and run is a prisoner uid, which must pass through
        reference = ReferenceRuns(toolchain, work / "ref")
        binary = toolchain.reference_binary()
        builds = {}
        for name, source in correct.items():
            folder = work / name.replace("/", "-")
            folder.mkdir()
            builds[name] = toolchain.build_submission(source, folder, sandbox).output
        for part in FUNCTION_PARTS:
            rubric = assignment.part(part)
            tol = compare.tolerance_of(part, assignment.tolerance)
            ref = reference.run_part(binary, rubric)
            expected = ref.samples[STUDENT]
            print(f"{part}: tolerance {tol:.0e}")
            for name, exe in builds.items():
                folder = work / name.replace("/", "-") / part
                folder.mkdir()
                run = run_functions(exe, part, rubric.function_scenarios, folder, sandbox.run)
                worst = max(worst_per_scenario(part, rubric, run.samples[STUDENT], expected))
                print(f"  correct {name:34s} worst {worst:9.2e}   {worst / tol:8.2e} x tolerance")
            for variant, samples in ref.samples.items():
                if variant in (STUDENT, KEYS_IN_GLOBAL):
                    continue
                errors = worst_per_scenario(part, rubric, samples, expected)
                shown = " ".join(f"{e / tol:8.1e}" for e in errors)
                print(f"  mutant  {variant:34s} per scenario, x tolerance: {shown}")


if __name__ == "__main__":
    np.set_printoptions(precision=3)
    main()
