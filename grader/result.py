"""The values a grading produces: frozen, explicit, serialised by reporters only."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field


class Status(enum.Enum):
    """The outcome of a grading (CONTRACT.md)."""

    GRADED = "graded"
    COMPILE_ERROR = "compile_error"
    REJECTED = "rejected"
    INTERNAL_ERROR = "internal_error"


class ValueKind(enum.Enum):
    """How to show a sampled value."""

    POSITION = "position"
    ROTATION = "rotation"  # nine numbers, row-major
    TIME = "time"


@dataclass(frozen=True)
class Sample:
    """One value, expected or got."""

    kind: ValueKind
    values: tuple[float, ...]


@dataclass(frozen=True)
class Location:
    """Where a diagnosis was seen: a function sample (seg, s) or a playback frame."""

    scenario: str
    expected: Sample
    got: Sample
    seg: int | None = None
    s: float | None = None
    frame: int | None = None
    clock_ms: int | None = None
    model_error: float | None = None  # model units, from the mesh
    keys: tuple = ()  # a function sample's scenario keys (scenarios.Key), to reproduce it with


@dataclass(frozen=True)
class Diagnosis:
    """A named finding: a code of CONTRACT.md's form, facts for its message, where."""

    code: str
    location: Location | None = None
    scenarios: tuple[str, ...] = ()
    facts: tuple[tuple[str, object], ...] = ()

    @property
    def part(self) -> str:
        """The part id of the code."""
        return self.code.split(".", 1)[0]

    @property
    def kind(self) -> str:
        """The kind of the code."""
        return self.code.split(".", 1)[1]


@dataclass(frozen=True)
class ScenarioVerdict:
    """One scenario of a part: all its samples within tolerance or not."""

    name: str
    passed: bool
    public: bool = True


@dataclass(frozen=True)
class PartResult:
    """A graded part."""

    id: str
    score: float
    max_score: float
    diagnoses: tuple[Diagnosis, ...] = ()
    scenarios: tuple[ScenarioVerdict, ...] = ()

    @property
    def is_stub(self) -> bool:
        """Whether the part is still the template's stub (its diagnoses: not implemented): said
        once for the whole file, with no numbers, snippets or pictures of its own."""
        return bool(self.diagnoses) and all(d.kind == "not_implemented" for d in self.diagnoses)


@dataclass(frozen=True, eq=False)
class Trace:
    """A function part's samples in one scenario, for pictures: animation time of each
    sample, the submission's values and the reference's (positions (q, 3) or rotations (q, 3, 3))."""

    part: str
    scenario: str
    times: tuple[float, ...]
    got: object  # numpy array
    expected: object  # numpy array
    keys: tuple = ()  # the scenario's keys (scenarios.Key), to mark them


@dataclass(frozen=True)
class ScoreCap:
    """The rubric's cap on the total: the program a student runs froze or crashed in a part whose
    rubric says the total may then be at most ``cap`` (rubric.PartRubric.cap_when_stops)."""

    part: str
    cap: float


@dataclass(frozen=True)
class Report:
    """The result of grading one file."""

    status: Status
    parts: tuple[PartResult, ...]
    file: str = "keyframe_sample.cpp"
    reason: str = ""  # why rejected, or the grader's failure
    compiler_output: str = ""
    program_output: str = ""  # what the student's program printed (quoted by reporters)
    sandbox: str = ""  # the SandboxMode's value the code ran under
    traces: tuple[Trace, ...] = field(default=(), compare=False, repr=False)  # for pictures, not serialised
    # (animation time, PNG of the submission's drawing, PNG of the reference's), when asked for
    filmstrip: tuple[tuple[float, bytes | None, bytes | None], ...] = field(default=(), compare=False, repr=False)
    # the methods the filmstrip plays (a position part's id, an orientation part's), when it was drawn
    filmed: tuple[str, ...] = field(default=(), compare=False, repr=False)
    # each function part's dense samples on the program's keys (motion.py), when pictures are asked for
    motion: tuple[Trace, ...] = field(default=(), compare=False, repr=False)
    score_cap: ScoreCap | None = None

    @property
    def score(self) -> float:
        """The sum of the parts' scores, at most the cap when one applies."""
        total = self.parts_score
        return min(total, self.score_cap.cap) if self.score_cap is not None else total

    @property
    def capped(self) -> bool:
        """Whether the cap lowered the score (the parts add up to more than it)."""
        return self.score_cap is not None and self.parts_score > self.score_cap.cap

    @property
    def parts_score(self) -> float:
        """The sum of the parts' scores, before any cap."""
        return round(sum(p.score for p in self.parts), 2)

    @property
    def max_score(self) -> float:
        """The sum of the parts' maximum scores."""
        return round(sum(p.max_score for p in self.parts), 2)


def merge_diagnoses(found: list[Diagnosis]) -> tuple[Diagnosis, ...]:
    """One diagnosis per code: the first one's location, all their scenarios.

    Where two merged findings disagree on yaw_wrap's direction, it becomes "both";
    other facts are the first one's.
    """
    merged: dict[str, Diagnosis] = {}
    for d in found:
        first = merged.get(d.code)
        if first is None:
            merged[d.code] = d
            continue
        scenarios = first.scenarios + tuple(s for s in d.scenarios if s not in first.scenarios)
        facts = dict(first.facts)
        for name, value in d.facts:
            if name == "direction" and facts.get(name) != value:
                facts[name] = "both"
        merged[d.code] = Diagnosis(d.code, first.location, scenarios, tuple(sorted(facts.items())))
    return tuple(merged.values())
