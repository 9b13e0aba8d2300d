"""The rubric as data: an assignment file names its parts, weights, scenarios and tolerances."""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from . import scenarios as sc
from .shipped import template_dir

POSITION_PARTS = ("linear", "hermite", "bezier", "bspline")
ORIENTATION_PARTS = ("euler", "slerp")
FUNCTION_PARTS = POSITION_PARTS + ORIENTATION_PARTS
PLAYBACK_PART = "playback"
PART_ORDER = ("hermite", "bezier", "bspline", "slerp", "euler", "linear", "playback")
ASSIGNMENTS_DIR = Path(__file__).parent / "assignments"
DEFAULT_ASSIGNMENT = ASSIGNMENTS_DIR / "report.toml"


@dataclass(frozen=True)
class Tolerance:
    """How close counts as equal."""

    position_relative: float
    orientation_rad: float
    orthonormality: float
    playback_time_s: float
    same_mistake_factor: float = 10.0  # "behaves like a known mistake": within this many tolerances


@dataclass(frozen=True)
class PartRubric:
    """One graded part: its points and the scenarios that share them equally."""

    id: str
    max_score: float
    function_scenarios: tuple[sc.FunctionScenario, ...]
    playback_scenarios: tuple[sc.PlaybackScenario, ...]
    # score_cap_when_program_stops: when the program freezes or crashes in this part's run, the
    # whole submission scores at most this (None: no cap)
    cap_when_stops: float | None = None

    @property
    def scenario_names(self) -> list[str]:
        """Names of this part's scenarios, in order."""
        return [s.name for s in self.function_scenarios + self.playback_scenarios]


@dataclass(frozen=True)
class Assignment:
    """A loaded assignment file."""

    id: str
    parts: tuple[PartRubric, ...]
    tolerance: Tolerance
    seed: int
    template: Path  # the keyframe_sample.cpp students start from
    path: Path  # the assignment file

    @property
    def max_score(self) -> float:
        """The sum of the parts' points."""
        return sum(p.max_score for p in self.parts)

    def part(self, part_id: str) -> PartRubric:
        """The part with this id."""
        return next(p for p in self.parts if p.id == part_id)


class RubricError(ValueError):
    """The assignment file is not valid."""


PART_KEYS = {"id", "max_score", "scenarios", "score_cap_when_program_stops"}


def _points(value) -> bool:
    """Whether a value is a finite number of points, 0 or more (not a boolean)."""
    return (isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
            and value >= 0)


def resolve_assignment(name_or_path: str | Path) -> Path:
    """An assignment file: a path, or the name of one in grader/assignments (report, drill_yaw_wrap, ...)."""
    path = Path(name_or_path)
    if path.suffix != ".toml" and len(path.parts) == 1:
        path = ASSIGNMENTS_DIR / f"{path}.toml"
    return path


def assignment_names() -> list[str]:
    """The assignments that come with kfgrade."""
    return sorted(p.stem for p in ASSIGNMENTS_DIR.glob("*.toml") if p.name not in ("scenarios.toml", "coverage.toml"))


def load_assignment(path: Path | str = DEFAULT_ASSIGNMENT, seed: int | None = None) -> Assignment:
    """Read an assignment file (or a name, see resolve_assignment); ``seed`` overrides its random_seed."""
    path = resolve_assignment(path)
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    book = sc.load_scenarios(path.parent / data["scenarios"])
    seed = data.get("random_seed", 0) if seed is None else seed
    parts = []
    for spec in data["part"]:
        part_id = spec["id"]
        if part_id not in FUNCTION_PARTS + (PLAYBACK_PART,):
            raise RubricError(f"{path}: unknown part {part_id!r}")
        unknown = sorted(set(spec) - PART_KEYS)
        if unknown:  # a misspelt key would be a rule silently not applied
            raise RubricError(f"{path}: part {part_id!r} has unknown keys {', '.join(unknown)} "
                              f"(a part has {', '.join(sorted(PART_KEYS))})")
        if not _points(spec.get("max_score")):
            raise RubricError(f"{path}: part {part_id!r}: max_score must be a number of points, 0 or more")
        functions, playbacks = [], []
        if not spec.get("scenarios"):
            # a part without scenarios would pass everything: a slip in the file must not give points away
            raise RubricError(f"{path}: part {part_id!r} has no scenarios; name at least one (see scenarios.toml)")
        for name in spec["scenarios"]:
            if name in book.functions and part_id in FUNCTION_PARTS:
                functions.append(book.functions[name])
            elif name in sc.RANDOM_KINDS and part_id in FUNCTION_PARTS:
                functions.append(sc.random_scenario(name, seed))
            elif name in book.playbacks and part_id == PLAYBACK_PART:
                playbacks.append(book.playbacks[name])
            else:
                raise RubricError(f"{path}: part {part_id!r} names unknown scenario {name!r}")
        cap = spec.get("score_cap_when_program_stops")
        if cap is not None and not _points(cap):
            raise RubricError(f"{path}: part {part_id!r}: score_cap_when_program_stops must be a number of points, "
                              f"0 or more")
        parts.append(PartRubric(part_id, float(spec["max_score"]), tuple(functions), tuple(playbacks),
                                None if cap is None else float(cap)))
    missing = set(PART_ORDER) - {p.id for p in parts}
    parts += [PartRubric(part_id, 0.0, (), ()) for part_id in missing]  # every part is listed
    parts.sort(key=lambda p: PART_ORDER.index(p.id))
    template = template_dir() / data.get("template", "keyframe_sample.cpp")
    return Assignment(data["id"], tuple(parts), Tolerance(**data["tolerance"]), int(seed), template, path)
