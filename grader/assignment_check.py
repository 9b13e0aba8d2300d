"""`kfgrade assignment check FILE`: whether an assignment can tell right from wrong.

For an instructor who writes their own assignment file or model answer, and for CI on
every assignment that comes with kfgrade. It grades

- the reference (the model answer): its function parts must agree with an independent
  implementation of the contract's mathematics (oracle.py, scipy) on every scenario, and
  graded as a submission it must pass every scenario with no diagnosis (playback is
  judged against the contract's clock);
- every mutant of the reference (reference/mutants.cpp for the function parts,
  reference/playback_mutants.toml for playback): each must fail a scenario of its own
  part and be named by its own code;

and prints the mutation table (mutant x its part: scenarios failed, points lost, the
codes given), the tolerance margins (how far the closest mistake of each part stands
above the tolerance) and the coverage table's regimes that no scenario of a part
reaches (coverage.py). It fails (exit 1) when the reference does not pass, a mutant
survives or goes unnamed, or a regime is uncovered.
"""

from __future__ import annotations

import tempfile
import tomllib
from dataclasses import dataclass
from pathlib import Path

from . import compare
from .build import Toolchain
from .coverage import PartCoverage, coverage
from .diagnose_functions import STUB, FunctionPartGrader, kind_of_variant
from .pipeline import grade_submission
from .reference_runs import ReferenceRuns
from .result import Report, Status
from .rubric import FUNCTION_PARTS, PLAYBACK_PART, Assignment
from .run import KEYS_IN_GLOBAL, STUDENT, PartRun, RunStatus
from .sandbox import Sandbox
from .shipped import reference_dir

PLAYBACK_MUTANTS_FILE = reference_dir() / "playback_mutants.toml"
THIN_MARGIN = 10.0  # the closest mistake of a part under this many tolerances: said, not failed


@dataclass(frozen=True)
class MutantRow:
    """One mutant graded as a submission, in its own part."""

    part: str
    mutant: str  # its name (kind~variant)
    failed: int  # scenarios of the part it fails
    scenarios: int
    points_lost: float
    codes: tuple[str, ...]
    note: str = ""  # why it was not graded (a playback edit that does not apply), else ""

    @property
    def expected_code(self) -> str:
        """The code it must be named by."""
        return f"{self.part}.{kind_of_variant(self.mutant)}"

    @property
    def survives(self) -> bool:
        """It passes every scenario of its part."""
        return not self.note and self.failed == 0

    @property
    def unnamed(self) -> bool:
        """It fails, but not with its own code."""
        return not self.note and self.failed > 0 and self.expected_code not in self.codes


@dataclass(frozen=True)
class Margin:
    """A function part's tolerance and its closest mistake, in tolerances."""

    part: str
    tolerance: float
    closest: str
    closest_times: float  # the closest mutant's worst error, over the tolerance, where it shows most


@dataclass(frozen=True)
class AssignmentCheck:
    """Everything the check found."""

    assignment: Assignment
    reference_problems: tuple[str, ...]
    mutants: tuple[MutantRow, ...]
    margins: tuple[Margin, ...]
    coverage: tuple[PartCoverage, ...]

    @property
    def passed(self) -> bool:
        """No reference problem, no surviving or unnamed mutant, no uncovered regime."""
        return not (self.reference_problems or any(m.survives or m.unnamed for m in self.mutants)
                    or any(pc.uncovered for pc in self.coverage))


def check_assignment(assignment: Assignment, toolchain: Toolchain, sandbox: Sandbox,
                     playback_mutants: Path = PLAYBACK_MUTANTS_FILE, jobs: int = 2) -> AssignmentCheck:
    """Grade the reference and every mutant of the assignment's parts that carry scenarios."""
    reference_source = toolchain.sources.reference_file.read_bytes()
    reference_report = grade_submission(reference_source, assignment=assignment, toolchain=toolchain,
                                        sandbox=sandbox, jobs=jobs)
    problems = reference_problems(reference_report)
    rows, margins = [], []
    with tempfile.TemporaryDirectory(prefix="kfgrade-check-") as tmp:
        work = Path(tmp)
        work.chmod(0o711)  # as root, each run is a prisoner uid that must pass through
        runs = ReferenceRuns(toolchain, work / "reference").run_all(assignment)
        problems += oracle_problems(assignment, runs)
        for part in assignment.parts:
            if part.id in FUNCTION_PARTS and part.function_scenarios:
                part_rows, margin = function_mutants(assignment, part.id, runs[part.id])
                rows += part_rows
                margins.append(margin)
    playback = assignment.part(PLAYBACK_PART)
    if playback.playback_scenarios:
        rows += playback_mutant_rows(assignment, toolchain, sandbox, reference_source.decode("utf-8", "replace"),
                                     playback_mutants, jobs)
    return AssignmentCheck(assignment, tuple(problems), tuple(rows), tuple(margins), tuple(coverage(assignment)))


def reference_problems(report: Report) -> list[str]:
    """What keeps the reference from being right: not graded, a part below full marks, a diagnosis."""
    if report.status is not Status.GRADED:
        return [f"the reference was not graded: {report.status.value} {report.reason}".rstrip()]
    problems = []
    for p in report.parts:
        failed = [v.name for v in p.scenarios if not v.passed]
        if failed or p.score != p.max_score:
            problems.append(f"{p.id}: the reference fails {', '.join(failed) or 'points'}")
        problems += [f"{p.id}: the reference is diagnosed {d.code}" for d in p.diagnoses]
    return problems


def oracle_problems(assignment: Assignment, runs: dict[str, PartRun]) -> list[str]:
    """Where the model answer's functions differ from the contract's mathematics. Euler keys
    near gimbal lock (or at roll 180) are skipped: there a float's last bit flips the angles."""
    from .oracle import disagreement, well_posed_euler  # scipy: the check's, not a grading's
    problems = []
    for part in assignment.parts:
        if part.id not in FUNCTION_PARTS:
            continue
        for scenario, got in zip(part.function_scenarios, runs[part.id].samples[STUDENT]):
            if part.id == "euler" and not all(well_posed_euler(k.matrix) for k in scenario.keys):
                continue
            if said := disagreement(part.id, scenario, got):
                problems.append(f"{said}: not the contract's mathematics")
    return problems


def function_mutants(assignment: Assignment, part_id: str, reference: PartRun) -> tuple[list[MutantRow], Margin]:
    """Each mutant of a function part graded as a submission's values, and the part's margin."""
    part = assignment.part(part_id)
    tol = assignment.tolerance
    expected = reference.samples[STUDENT]
    rows, closest = [], ("", float("inf"))
    for name, samples in reference.samples.items():
        if name in (STUDENT, KEYS_IN_GLOBAL):
            continue
        result = FunctionPartGrader(part, PartRun(RunStatus.OK, samples={STUDENT: samples}), reference, tol).grade()
        failed = sum(not v.passed for v in result.scenarios)
        rows.append(MutantRow(part_id, name, failed, len(result.scenarios), round(part.max_score - result.score, 2),
                              tuple(d.code for d in result.diagnoses)))
        if name != STUB and failed:  # a survivor is said as one, not as a margin of 0
            worst = max(float(compare.sample_errors(part_id, g, e, sc.size).max()) / compare.tolerance_of(part_id, tol)
                        for g, e, sc in zip(samples, expected, part.function_scenarios))
            closest = min(closest, (name, worst), key=lambda c: c[1])
    return rows, Margin(part_id, compare.tolerance_of(part_id, tol), closest[0], closest[1])


def load_playback_mutants(path: Path) -> list[dict]:
    """The playback mutants of a file: kind, about, find, replace."""
    return tomllib.loads(path.read_text(encoding="utf-8")).get("mutant", [])


def playback_mutant_rows(assignment: Assignment, toolchain: Toolchain, sandbox: Sandbox, reference: str,
                         path: Path, jobs: int) -> list[MutantRow]:
    """Each playback mutant: the reference with one edit, compiled and graded."""
    part = assignment.part(PLAYBACK_PART)
    rows = []
    for mutant in load_playback_mutants(path):
        name, find = mutant["kind"], mutant["find"]
        if reference.count(find) != 1:
            rows.append(MutantRow(PLAYBACK_PART, name, 0, len(part.playback_scenarios), 0.0, (),
                                  note=f"not applied: {find!r} is not once in the model answer"))
            continue
        source = reference.replace(find, mutant["replace"])
        report = grade_submission(source.encode("utf-8"), assignment=assignment, toolchain=toolchain,
                                  sandbox=sandbox, jobs=jobs)
        if report.status is not Status.GRADED:
            rows.append(MutantRow(PLAYBACK_PART, name, 0, len(part.playback_scenarios), 0.0, (),
                                  note=f"not graded: {report.status.value}"))
            continue
        result = next(p for p in report.parts if p.id == PLAYBACK_PART)
        rows.append(MutantRow(PLAYBACK_PART, name, sum(not v.passed for v in result.scenarios),
                              len(result.scenarios), round(part.max_score - result.score, 2),
                              tuple(d.code for d in result.diagnoses)))
    return rows


def render(check: AssignmentCheck) -> str:
    """The check as text: verdict on the reference, the mutation table, margins, coverage."""
    a = check.assignment
    lines = [f"kfgrade: checking the assignment {a.id} ({a.path})", ""]
    caps = [f"{p.id}: at most {p.cap_when_stops:g} of {a.max_score:g} when the program freezes or crashes there"
            for p in a.parts if p.cap_when_stops is not None]
    lines.append("Score cap: " + ("; ".join(caps) if caps else "none"))
    lines.append("The reference: " + ("every scenario passes, no diagnosis" if not check.reference_problems
                                      else "WRONG"))
    lines += [f"  {p}" for p in check.reference_problems]
    lines += ["", "Mutation table (each mutant graded in its own part):",
              f"  {'part':9s} {'mutant':42s} {'failed':>9s} {'lost':>7s}  codes"]
    for m in check.mutants:
        verdict = ("  SURVIVES" if m.survives else "  UNNAMED (expected " + m.expected_code + ")" if m.unnamed
                   else "")
        codes = m.note or ", ".join(m.codes) or "-"
        lines.append(f"  {m.part:9s} {m.mutant:42s} {m.failed:>4d} / {m.scenarios:<2d} {m.points_lost:>7g}  "
                     f"{codes}{verdict}")
    lines += ["", "Tolerance margins (the closest mistake of each part, in tolerances):"]
    for g in check.margins:
        thin = "  THIN: a mistake this close may pass" if g.closest_times < THIN_MARGIN else ""
        lines.append(f"  {g.part:9s} tolerance {g.tolerance:.0e}   closest {g.closest:36s} "
                     f"{g.closest_times:10.3g} x{thin}")
    lines += ["", "Coverage (regimes of coverage.toml, the scenarios that reach each):"]
    for pc in check.coverage:
        for regime, names in pc.regimes:
            lines.append(f"  {pc.part:9s} {regime.id:28s} {', '.join(names) if names else 'NONE: ' + regime.about}")
    survivors = [f"{m.part}/{m.mutant}" for m in check.mutants if m.survives]
    unnamed = [f"{m.part}/{m.mutant}" for m in check.mutants if m.unnamed]
    uncovered = [f"{pc.part}/{r.id}" for pc in check.coverage for r in pc.uncovered]
    lines.append("")
    skipped = [f"{m.part}/{m.mutant}" for m in check.mutants if m.note]
    if skipped:
        lines.append(f"kfgrade: mutants not applied to this model answer (their text is not in it): "
                     f"{', '.join(skipped)}")
    if check.passed:
        lines.append(f"kfgrade: the assignment {a.id} passes: {len(check.mutants) - len(skipped)} mutants caught and "
                     f"named, every regime reached")
    else:
        if survivors:
            lines.append(f"kfgrade: mutants that survive (pass every scenario of their part): {', '.join(survivors)}")
        if unnamed:
            lines.append(f"kfgrade: mutants caught but not named by their own code: {', '.join(unnamed)}")
        if uncovered:
            lines.append(f"kfgrade: regimes no scenario reaches: {', '.join(uncovered)}")
        if check.reference_problems:
            lines.append("kfgrade: the reference does not pass its own assignment")
        lines.append(f"kfgrade: the assignment {a.id} FAILS the check")
    return "\n".join(lines) + "\n"
