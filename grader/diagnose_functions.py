"""Scoring and diagnosing a function part (hermite, bezier, bspline, linear, euler, slerp).

A scenario is right when every sample is within tolerance of the reference. Wrong
scenarios are explained by the template's stub, else by the table EXPLANATIONS, in
its order: a function that reads the global `keyframes` instead of its argument (its
values change with what the global holds), non-finite values, the long way round
(slerp, by geometry), what the program does where that can be measured directly (slerp
holding still at a key on small turns; Euler right but for a yaw step off by half or
whole turns), a known mistake (a mutant of the reference that behaves like the
submission there, within the rubric's same_mistake_factor times the tolerance, where the
mutant is wrong itself and nearer than the reference), a matrix that is no rotation;
whatever is left is plainly wrong.
"""

from __future__ import annotations

import math

import numpy as np

from . import compare, geometry
from .model_mesh import pose, vertex_error
from .result import Diagnosis, Location, merge_diagnoses, PartResult, Sample, ScenarioVerdict, ValueKind
from .rubric import POSITION_PARTS, PartRubric, Tolerance
from .run import KEYS_IN_GLOBAL, STUDENT, PartRun, RunStatus
from .scenarios import FunctionScenario

STUB = "not_implemented"


def kind_of_variant(variant: str) -> str:
    """A mutant's diagnosis kind: its name up to '~'."""
    return variant.split("~", 1)[0]


def sample_value(part: str, row: np.ndarray) -> Sample:
    """A sample row as a shown value (rotations row-major)."""
    if part in POSITION_PARTS:
        return Sample(ValueKind.POSITION, tuple(float(v) for v in row))
    return Sample(ValueKind.ROTATION, tuple(float(v) for v in compare.as_rotations(row)[0].reshape(9)))


def model_error(part: str, got: np.ndarray, expected: np.ndarray) -> float | None:
    """How far the model's vertices move between expected and got, model units."""
    if not np.isfinite(got).all():
        return None
    if part in POSITION_PARTS:
        return vertex_error(pose(np.eye(3), got), pose(np.eye(3), expected))
    return vertex_error(pose(compare.as_rotations(got)[0]), pose(compare.as_rotations(expected)[0]))


class FunctionPartGrader:
    """Grades one function part from the submission's and the reference's runs."""

    def __init__(self, part: PartRubric, student: PartRun, reference: PartRun, tol: Tolerance):
        self.part, self.student, self.reference, self.tol = part, student, reference, tol
        self.scenarios: tuple[FunctionScenario, ...] = part.function_scenarios

    def code(self, kind: str) -> str:
        """The diagnosis code of a kind in this part."""
        return f"{self.part.id}.{kind}"

    def grade(self) -> PartResult:
        """The part's score and diagnoses."""
        if self.student.status is not RunStatus.OK:
            verdicts = tuple(ScenarioVerdict(s.name, False, s.public) for s in self.scenarios)
            kind = "timeout" if self.student.status is RunStatus.TIMEOUT else "crashed"
            return PartResult(self.part.id, 0.0, self.part.max_score,
                              (Diagnosis(self.code(kind), facts=(("detail", self.student.detail),)),), verdicts)
        self.got = self.student.samples[STUDENT]
        self.expected = self.reference.samples[STUDENT]
        passed = [bool(compare.samples_pass(self.part.id, g, e, sc.size, self.tol).all())
                  for g, e, sc in zip(self.got, self.expected, self.scenarios)]
        verdicts = tuple(ScenarioVerdict(sc.name, ok, sc.public) for sc, ok in zip(self.scenarios, passed))
        score = round(self.part.max_score * sum(passed) / len(passed), 2) if passed else self.part.max_score
        failed = [i for i, ok in enumerate(passed) if not ok]
        diagnoses = self.diagnose(failed) if failed else ()
        return PartResult(self.part.id, score, self.part.max_score, diagnoses, verdicts)

    # ---- explanations, in order

    def diagnose(self, failed: list[int]) -> tuple[Diagnosis, ...]:
        """Name what went wrong in the failed scenarios: the template's stub if the submission
        is the stub everywhere, else each explanation of EXPLANATIONS in turn, each naming the
        scenarios it covers among those no earlier one named."""
        mutants = {n: s for n, s in self.reference.samples.items() if n not in (STUDENT, KEYS_IN_GLOBAL)}
        if STUB in mutants and all(self.behaves_like(mutants[STUB], i) for i in range(len(self.scenarios))):
            return (self.diagnosis(STUB, failed),)
        found: list[Diagnosis] = []
        remaining = list(failed)
        for _, explanation in EXPLANATIONS:
            for kind, which, facts in explanation(self, remaining, mutants):
                which = [i for i in which if i in remaining]
                if which:
                    found.append(self.diagnosis(kind, which, **facts))
                    remaining[:] = [i for i in remaining if i not in which]
                if kind == "reads_global_keyframes" and facts.get("with_keys") == "also_wrong":
                    found += self.with_keys_in_global().diagnose(which)
        return merge_diagnoses(found)

    def with_keys_in_global(self) -> "FunctionPartGrader":
        """This part judged on the submission's values with the scenario's keys in the global
        too: what else is wrong besides reading the global."""
        alternate = self.student.samples[KEYS_IN_GLOBAL]
        inner = FunctionPartGrader(self.part, PartRun(RunStatus.OK, samples={STUDENT: alternate}), self.reference,
                                   self.tol)
        inner.got, inner.expected = alternate, self.expected
        return inner

    def explain_reads_global(self, remaining: list[int], _mutants) -> list[tuple[str, list[int], dict]]:
        """The function reads the global `keyframes`, not its `keys`: its values with the harness's
        decoy keys in the global differ from its values with the scenario's own keys there. Says
        whether, with the right keys in the global, it would be right (then that is the whole fix)."""
        alternate = self.student.samples.get(KEYS_IN_GLOBAL)
        if alternate is None:
            return []
        # The same function on the same arguments: any difference at all is the global's (the
        # values compared as they came, since a wrong matrix may be no rotation to compare as one).
        which = [i for i in remaining if not np.allclose(self.got[i], alternate[i], rtol=0, atol=1e-6, equal_nan=True)]
        right = all(compare.samples_pass(self.part.id, alternate[i], self.expected[i], self.scenarios[i].size,
                                         self.tol).all() for i in which)
        return [("reads_global_keyframes", which, {"with_keys": "right" if right else "also_wrong"})]

    def explain_non_finite(self, remaining: list[int], _mutants) -> list[tuple[str, list[int], dict]]:
        """NaN or infinity somewhere."""
        return [("non_finite", [i for i in remaining if not np.isfinite(self.got[i]).all()], {})]

    def explain_long_path(self, remaining: list[int], _mutants) -> list[tuple[str, list[int], dict]]:
        """Slerp: samples on the long arc between the right ends (by geometry, any formula)."""
        if self.part.id != "slerp":
            return []
        return [("long_path", [i for i in remaining if self.long_path_samples(i).any()], {})]

    def explain_holds_still(self, remaining: list[int], _mutants) -> list[tuple[str, list[int], dict]]:
        """Slerp: every wrong sample of a scenario stays at one of its segment's keys while the
        turn goes on (a slerp that gives up on small turns, by behaviour: any threshold)."""
        if self.part.id != "slerp":
            return []
        held = {i: segments for i in remaining if (segments := self.held_segments(i)) is not None}
        if not held:
            return []
        worst_turn, worst_seg, worst_i, largest = -1.0, 0, 0, 0.0
        for i, segments in held.items():
            for seg, turn in segments.items():
                largest = max(largest, turn)
                if turn > worst_turn:
                    worst_turn, worst_seg, worst_i = turn, seg, i
        sc = self.scenarios[worst_i]
        errors = compare.sample_errors(self.part.id, self.got[worst_i], self.expected[worst_i], sc.size)
        inside = [(s, math.degrees(float(errors[q]))) for q, (seg, s) in enumerate(sc.queries)
                  if seg == worst_seg and 0 < s < 1]
        return [("holds_still", list(held), {"turn": worst_turn, "largest_held": largest,
                                       "errors": ", ".join(f"{e:.1f}°" for _, e in inside),
                                       "s_values": ", ".join(f"{s:.2f}" for s, _ in inside)})]

    def held_segments(self, i: int) -> dict[int, float] | None:
        """Segment -> its turn in degrees, for the segments of scenario i where the submission
        holds still at one key: every sample inside is that key's orientation, and the turn is
        bigger than the tolerance. None unless every wrong sample of the scenario is in one."""
        sc = self.scenarios[i]
        rots = compare.as_rotations(self.got[i])
        if not np.isfinite(rots).all():
            return None
        wrong = self.wrong_samples(i)
        held: dict[int, float] = {}
        for seg in sorted({seg for q, (seg, _) in enumerate(sc.queries) if wrong[q]}):
            inside = [q for q, (g, s) in enumerate(sc.queries) if g == seg and 0 < s < 1]
            a, b = sc.keys[seg].matrix, sc.keys[seg + 1].matrix
            turn = float(geometry.rotation_angle_between(a, b))
            if not inside or turn <= 2 * self.tol.orientation_rad:
                return None
            at = [float(np.max(compare.orientation_errors(rots[inside], np.broadcast_to(k, (len(inside), 3, 3)))))
                  for k in (a, b)]
            if min(at) > self.tol.orientation_rad:
                return None
            held[seg] = math.degrees(turn)
        if any(wrong[q] and seg not in held for q, (seg, _) in enumerate(sc.queries)):
            return None
        return held or None

    def explain_yaw_long_way(self, remaining: list[int], _mutants) -> list[tuple[str, list[int], dict]]:
        """Euler: the wrong samples are the right Euler interpolation but for yaw, whose step is
        the short one plus whole turns (the long way, or more than a turn) or, across ±180, plus
        half turns (a wrap by π): by behaviour, whatever the code that does it."""
        if self.part.id != "euler":
            return []
        covered = [i for i in remaining if self.yaw_turns(i) is not None]
        return [("yaw_wrap", covered, self.yaw_facts(covered))] if covered else []

    def yaw_turns(self, i: int) -> dict[int, tuple[int, ...]] | None:
        """Segment -> the m that fit, for scenario i, where every wrong sample of the segment is
        the Euler interpolation whose yaw step is the short one plus m half turns (m != 0: whole
        turns, the long way or more; an odd m, a wrap by π instead of 2π, only on a step across
        ±180; at s = 0.25, 0.5, 0.75 several m may fit); None unless every wrong sample is
        explained so."""
        sc = self.scenarios[i]
        rots = compare.as_rotations(self.got[i])
        if not np.isfinite(rots).all():
            return None
        wrong = self.wrong_samples(i)
        close = self.tol.same_mistake_factor * self.tol.orientation_rad
        turns: dict[int, tuple[int, ...]] = {}
        for seg in sorted({seg for q, (seg, _) in enumerate(sc.queries) if wrong[q]}):
            ya, pa, ra = geometry.matrix_to_euler(sc.keys[seg].matrix)
            yb, pb, rb = geometry.matrix_to_euler(sc.keys[seg + 1].matrix)
            short = wrap_angle(yb - ya)
            queries = [q for q, (g, _) in enumerate(sc.queries) if g == seg and wrong[q]]
            crossing = abs(yb - ya) > math.pi
            fits = tuple(m for m in (2, -2, 4, -4, 6, -6, 1, -1, 3, -3) if (m % 2 == 0 or crossing) and all(
                float(geometry.rotation_angle_between(rots[q], geometry.euler_to_matrix(
                    ya + s * (short + math.pi * m), pa + s * (pb - pa), ra + s * (rb - ra)))) <= close
                for q in queries for s in [sc.queries[q][1]]))
            if not fits:
                return None
            turns[seg] = fits
        return turns or None

    def yaw_facts(self, covered: list[int]) -> dict:
        """The direction of the wrong crossings and, for a segment whose turn the behaviour tells
        (one m fits), the scenario, where yaw goes from and to, how far it turns and the short
        way: the segment of the sample the diagnosis shows, else another of its scenario, else
        of a public scenario (a hidden one's keys are not told)."""
        facts: dict = {"direction": self.yaw_direction(covered)}
        located, q = self.worst_sample(covered)
        order = [i for i in [located] + covered if self.scenarios[i].public]
        for i in dict.fromkeys(order):
            sc = self.scenarios[i]
            told = {seg: fits[0] for seg, fits in (self.yaw_turns(i) or {}).items() if len(fits) == 1}
            if not told:
                continue
            seg = sc.queries[q][0] if i == located and sc.queries[q][0] in told else min(told)
            ya = geometry.matrix_to_euler(sc.keys[seg].matrix)[0]
            yb = geometry.matrix_to_euler(sc.keys[seg + 1].matrix)[0]
            short = wrap_angle(yb - ya)
            values = (ya, yb, short + math.pi * told[seg], short)
            facts.update(zip(("yaw_from", "yaw_to", "yaw_turned", "yaw_short"), (math.degrees(v) for v in values)))
            facts["yaw_scenario"] = sc.name
            break
        return facts

    def explain_known_mistake(self, remaining: list[int], mutants) -> list[tuple[str, list[int], dict]]:
        """A mutant of the reference that behaves like the submission there."""
        found = []
        for variant, covered in self.mutant_cover(mutants, remaining):
            kind = kind_of_variant(variant)
            found.append((kind, covered, self.yaw_facts(covered) if kind == "yaw_wrap" else {}))
        return found

    def explain_not_rotation(self, remaining: list[int], _mutants) -> list[tuple[str, list[int], dict]]:
        """Orientation parts: a matrix that is no rotation."""
        if self.part.id in POSITION_PARTS:
            return []
        clearly = [i for i in remaining if self.no_rotation_is_the_mistake(i)]
        # Where the matrices are plainly no rotation elsewhere, a scenario of small turns whose
        # every wrong matrix is off by a tenth of the tolerance or more is the same mistake, smaller.
        smaller = [i for i in remaining if clearly and i not in clearly and self.wrong_matrices_off(i, 0.1)]
        return [("not_rotation", clearly + smaller, {})]

    def no_rotation_is_the_mistake(self, i: int) -> bool:
        """Scenario i fails by matrices that are no rotation: one is beyond the orthonormality
        tolerance, or every wrong sample's nearest rotation is right (all the error is in the
        matrix not being one)."""
        got = compare.as_rotations(self.got[i])
        if not np.isfinite(got).all():
            return False
        if compare.not_rotation(got, self.tol).any():
            return True
        wrong = self.wrong_samples(i)
        nearest = geometry.nearest_rotation(got[wrong])
        expected = compare.as_rotations(self.expected[i])[wrong]
        return bool((compare.orientation_errors(nearest, expected) <= self.tol.orientation_rad).all())

    def wrong_samples(self, i: int) -> np.ndarray:
        """Which samples of scenario i are wrong."""
        sc = self.scenarios[i]
        return ~compare.samples_pass(self.part.id, self.got[i], self.expected[i], sc.size, self.tol)

    def wrong_matrices_off(self, i: int, fraction: float) -> bool:
        """Whether every wrong matrix of scenario i is finite and off orthonormality by at least
        ``fraction`` of the tolerance."""
        got = compare.as_rotations(self.got[i])[self.wrong_samples(i)]
        return bool(np.isfinite(got).all() and
                    (geometry.orthonormality_error(got) >= fraction * self.tol.orthonormality).all())

    def explain_wrong(self, remaining: list[int], _mutants) -> list[tuple[str, list[int], dict]]:
        """Whatever is left: plainly wrong, with where the wrong values are when that is a clue."""
        pattern = self.pattern(remaining)
        return [("wrong", list(remaining), {"pattern": pattern} if pattern else {})]

    def pattern(self, failed: list[int]) -> str | None:
        """Where the wrong values are, when that is a clue (catalogue.PATTERNS): the scenarios
        whose segments all last 1 s pass and the others fail (a T missing or doubled); evenly
        spaced key times pass and uneven ones fail (the tangents blind to the times); only
        the last or the first segment of each scenario is wrong; only segments whose keys'
        quaternions have a negative dot product."""
        if not failed:
            return None
        passing = [i for i in range(len(self.scenarios)) if i not in failed]
        durations = [{round(b.time - a.time, 6) for a, b in zip(sc.keys, sc.keys[1:])} for sc in self.scenarios]
        if passing and all(durations[i] == {1.0} for i in passing) and not any(durations[i] == {1.0} for i in failed):
            return "unit_times"
        if passing and all(len(durations[i]) == 1 for i in passing) and not any(len(durations[i]) == 1 for i in failed):
            return "uneven_times"
        wrong_last = wrong_first = True
        some_right_inner = False
        negative = set()
        for i in failed:
            sc = self.scenarios[i]
            right = compare.samples_pass(self.part.id, self.got[i], self.expected[i], sc.size, self.tol)
            last = len(sc.keys) - 2
            for q, (seg, _) in enumerate(sc.queries):
                if right[q]:
                    some_right_inner |= 0 < seg < last or (seg == 0) != (seg == last)
                    continue
                wrong_last &= seg == last
                wrong_first &= seg == 0
                if self.part.id in ("slerp", "euler"):
                    qa, qb = (geometry.quat_cast(k.matrix) for k in (sc.keys[seg], sc.keys[seg + 1]))
                    negative.add(bool(qa @ qb < 0))
        right_elsewhere = some_right_inner or bool(passing)
        ends = self.part.id in POSITION_PARTS  # its words are of tangents and clamped indices
        if ends and wrong_last and not wrong_first and right_elsewhere:
            return "last_segment"
        if ends and wrong_first and not wrong_last and right_elsewhere:
            return "first_segment"
        if negative == {True}:
            return "negative_dot"
        return None

    def behaves_like(self, variant_samples: list[np.ndarray], i: int) -> bool:
        """Whether the submission agrees with a variant on scenario i."""
        return compare.same_behaviour(self.part.id, self.got[i], variant_samples[i], self.scenarios[i].size, self.tol)

    def mutant_right(self, variant_samples: list[np.ndarray], i: int) -> bool:
        """Whether a variant passes scenario i (its mistake does not show there)."""
        sc = self.scenarios[i]
        return bool(compare.samples_pass(self.part.id, variant_samples[i], self.expected[i], sc.size, self.tol).all())

    def nearer_than_reference(self, variant_samples: list[np.ndarray], i: int) -> bool:
        """Whether the submission's worst distance to a variant on scenario i is below its worst
        distance to the reference there (non-finite samples left aside)."""
        size = self.scenarios[i].size
        to_variant = compare.sample_errors(self.part.id, self.got[i], variant_samples[i], size)
        to_reference = compare.sample_errors(self.part.id, self.got[i], self.expected[i], size)
        both = np.isfinite(to_variant) & np.isfinite(to_reference)
        return not both.any() or float(to_variant[both].max()) < float(to_reference[both].max())

    def mutant_cover(self, mutants: dict[str, list[np.ndarray]], failed: list[int]) -> list[tuple[str, list[int]]]:
        """Greedy: the mutant that explains most failed scenarios first (ties: catalogue order).
        A mutant explains only scenarios where it is wrong itself, and where the submission is
        nearer to it than to the reference: where mistakes are all small (tiny turns), a
        submission a little off is within the factor of several mutants at once."""
        explains = {name: {i for i in failed if self.behaves_like(samples, i) and not self.mutant_right(samples, i)
                           and self.nearer_than_reference(samples, i)}
                    for name, samples in mutants.items() if name != STUB}
        left, cover = set(failed), []
        while left:
            best = max(explains, key=lambda n: len(explains[n] & left), default=None)
            if best is None or not explains[best] & left:
                break
            cover.append((best, sorted(explains[best] & left)))
            left -= explains[best]
        return cover

    def long_path_samples(self, i: int) -> np.ndarray:
        """Samples that lie on the long arc between their keys' orientations."""
        sc = self.scenarios[i]
        rots = compare.as_rotations(self.got[i])
        flags = np.zeros(len(sc.queries), dtype=bool)
        right = compare.samples_pass(self.part.id, self.got[i], self.expected[i], sc.size, self.tol)
        ends_right = {seg: True for seg, _ in sc.queries}
        for q, (seg, s) in enumerate(sc.queries):
            if s in (0.0, 1.0):
                ends_right[seg] &= bool(right[q])
        for q, (seg, s) in enumerate(sc.queries):
            # The long way between the right ends: a transposed or otherwise wrong
            # rotation can cross the long arc too, but does not end at the keys.
            if 0 < s < 1 and ends_right[seg] and np.isfinite(rots[q]).all() and not compare.not_rotation(rots[q], self.tol):
                flags[q] = on_long_arc(sc.keys[seg].matrix, sc.keys[seg + 1].matrix, rots[q], self.tol.orientation_rad)
        return flags

    def yaw_direction(self, scenarios: list[int]) -> str:
        """Which crossings of ±180 the submission got wrong: 'up', 'down' or 'both'."""
        directions = set()
        for i in scenarios:
            sc = self.scenarios[i]
            bad = ~compare.samples_pass(self.part.id, self.got[i], self.expected[i], sc.size, self.tol)
            for q in np.flatnonzero(bad):
                seg = sc.queries[q][0]
                d = geometry.matrix_to_euler(sc.keys[seg + 1].matrix)[0] - geometry.matrix_to_euler(sc.keys[seg].matrix)[0]
                if abs(d) > math.pi:
                    directions.add("up" if d < 0 else "down")
        return directions.pop() if len(directions) == 1 else "both"

    def worst_sample(self, scenarios: list[int]) -> tuple[int, int]:
        """(scenario, query) of the worst sample of the given scenarios: where a diagnosis is located."""
        worst = (-1.0, 0, 0)
        for i in scenarios:
            sc = self.scenarios[i]
            errors = compare.sample_errors(self.part.id, self.got[i], self.expected[i], sc.size)
            errors = np.where(np.isfinite(errors), errors, 1e300)
            q = int(np.argmax(errors))
            if errors[q] > worst[0]:
                worst = (float(errors[q]), i, q)
        return worst[1], worst[2]

    def diagnosis(self, kind: str, scenarios: list[int], **facts) -> Diagnosis:
        """A diagnosis located at the worst sample of the given scenarios."""
        i, q = self.worst_sample(scenarios)
        sc = self.scenarios[i]
        got, expected = self.got[i][q], self.expected[i][q]
        if kind == "not_rotation":
            facts["orthonormality"] = float(geometry.orthonormality_error(compare.as_rotations(got)[0]))
        seg, s = sc.queries[q]
        where = Location(sc.name, sample_value(self.part.id, expected), sample_value(self.part.id, got), seg=seg, s=s,
                         model_error=model_error(self.part.id, got, expected), keys=tuple(sc.keys))
        return Diagnosis(self.code(kind), where, tuple(self.scenarios[j].name for j in scenarios),
                         tuple(sorted(facts.items())))


# The explanations of wrong scenarios, in the order they are tried: the first that covers
# a scenario names it. (kind, the test that finds the scenarios it covers.)
EXPLANATIONS = (
    ("reads_global_keyframes", FunctionPartGrader.explain_reads_global),
    ("non_finite", FunctionPartGrader.explain_non_finite),
    ("long_path", FunctionPartGrader.explain_long_path),
    ("holds_still", FunctionPartGrader.explain_holds_still),
    ("yaw_wrap (by behaviour)", FunctionPartGrader.explain_yaw_long_way),
    ("known mistake (a mutant)", FunctionPartGrader.explain_known_mistake),
    ("not_rotation", FunctionPartGrader.explain_not_rotation),
    ("wrong", FunctionPartGrader.explain_wrong),
)


def wrap_angle(a: float) -> float:
    """An angle brought into (-pi, pi]."""
    a = math.fmod(a, 2 * math.pi)
    if a > math.pi:
        a -= 2 * math.pi
    elif a <= -math.pi:
        a += 2 * math.pi
    return a


def on_long_arc(a: np.ndarray, b: np.ndarray, got: np.ndarray, tol: float) -> bool:
    """Whether rotation ``got`` lies on the great circle through a and b, on its long arc.

    In quaternion space the rotations between a and b form a circle through q_a and
    q_b; with q and -q one orientation, the circle has length pi, the short arc is
    the angle between q_a and +-q_b (at most pi/2), and the long arc the rest.
    """
    qa, qb, qg = (geometry.quat_cast(m) for m in (a, b, got))
    if qa @ qb < 0:
        qb = -qb
    e1 = qb - (qb @ qa) * qa
    if np.linalg.norm(e1) < 1e-6:
        return False  # the same orientation: no arc to go wrong on
    e1 /= np.linalg.norm(e1)
    x, y = qg @ qa, qg @ e1
    if np.linalg.norm(qg - x * qa - y * e1) > tol:
        return False  # off the circle: some other mistake
    short = math.atan2(qb @ e1, qb @ qa)
    phi = math.atan2(y, x) % math.pi  # sign-free position on the circle
    return short + tol < phi < math.pi - tol

