"""Scoring and diagnosing playback: the pose the program drew at each frame against
the program's own linear/Euler pose at the animation time the contract gives, or that
time shifted by where a correct program may take its first clock reading (at start-up,
or at the first idle call: PlaybackScenario.start_offsets). Playback is judged by how
the animation time advances, not by where it started.

Comparing with the program's own functions keeps a mistake in linear or Euler out
of this part; what is left is timing (clock, clamp, loop) and drawing. The
animation time the drawn position tells (estimated by the harness) names the
timing mistake.
"""

from __future__ import annotations

import re

import numpy as np

from . import compare
from .model_mesh import pose, vertex_error
from .result import Diagnosis, Location, merge_diagnoses, PartResult, Sample, ScenarioVerdict, ValueKind
from .rubric import PartRubric, Tolerance
from .run import Frames, PartRun, RunStatus
from .scenarios import PLAYBACK_MAX_STEP, PlaybackScenario

TIMING_KINDS = ("not_clamped", "no_loop", "per_frame", "whole_seconds", "frozen", "wrong_clamp")
STILL_S = 1e-5  # the animation time moved less than this over a scenario: it stands still


def frame_errors(frames: Frames, size: float) -> tuple[np.ndarray, np.ndarray]:
    """Per frame: relative position error and orientation error (inf where not drawn)."""
    pos = compare.position_errors(frames.drawn_pos, frames.own_pos, size)
    ang = compare.orientation_errors(frames.drawn_rot, frames.own_rot)
    return np.where(frames.drawn, pos, np.inf), np.where(frames.drawn, ang, np.inf)


def jumps(times: np.ndarray, end: float) -> np.ndarray:
    """How far the animation moved at each frame, modulo the loop."""
    return np.diff(np.concatenate([[0.0], times])) % end


def drawn_times(drawn_pos: np.ndarray, keys) -> np.ndarray:
    """The animation time each drawn position tells, to float precision: its projection on the
    nearest segment of the contract's linear path through the keys (the harness's estimate
    is on a 0.1 ms grid, too coarse for a step of 0.1 ms)."""
    a = np.array([k.pos for k in keys[:-1]], dtype=np.float64)
    b = np.array([k.pos for k in keys[1:]], dtype=np.float64)
    t0 = np.array([k.time for k in keys[:-1]])
    t1 = np.array([k.time for k in keys[1:]])
    p = np.asarray(drawn_pos, dtype=np.float64)[:, None, :]
    ab = b - a
    length2 = np.maximum((ab * ab).sum(axis=-1), 1e-30)
    u = np.clip(((p - a) * ab).sum(axis=-1) / length2, 0.0, 1.0)
    distance = np.linalg.norm(p - (a + u[..., None] * ab), axis=-1)
    distance = np.where(np.isfinite(distance), distance, np.inf)
    nearest = np.argmin(distance, axis=1)
    rows = np.arange(len(p))
    return t0[nearest] + u[rows, nearest] * (t1[nearest] - t0[nearest])


def clamp_law(raw: np.ndarray, moved: np.ndarray) -> float | None:
    """The clamp c of a program whose every step is min(clock step, c), where some step was cut
    to c and another followed the clock below c (so that it is not a fixed step per frame):
    over every frame, else after the first (whose step depends on where the program took its
    first clock reading); None when the steps follow no such law."""
    return _clamp_law(raw, moved) or _clamp_law(raw[1:], moved[1:])


def _clamp_law(raw: np.ndarray, moved: np.ndarray) -> float | None:
    cut = raw > moved + 2e-5
    if not cut.any():
        return None
    c = float(np.median(moved[cut]))
    if c < STILL_S or not steps_clamped_at(raw, moved, c):
        return None
    return c if (raw < c - 2e-5).any() else None


def steps_clamped_at(raw: np.ndarray, moved: np.ndarray, c: float) -> bool:
    """Whether every step moved is min(clock step, c), to float32 sums' precision."""
    law = np.minimum(raw, c)
    return bool((np.abs(moved - law) <= np.maximum(2e-5, 0.02 * law)).all())


# How the program gives GLUT each callback the harness names (run.CALLBACKS): the name of the
# function is the registration's argument (glutTimerFunc's second).
REGISTRATIONS = {"idle": "glutIdleFunc", "display": "glutDisplayFunc", "reshape": "glutReshapeFunc",
                 "keyboard": "glutKeyboardFunc", "timer": "glutTimerFunc"}


def registered_functions(source: str) -> dict[str, str]:
    """Callback -> the name of the one function the source registers for it (``Idle`` from
    ``glutIdleFunc(Idle)``), where it registers exactly one; main is main."""
    names = {"main": "main"}
    source = re.sub(r"//[^\n]*|/\*.*?\*/", " ", source, flags=re.S)  # a registration in a comment is none
    for callback, registration in REGISTRATIONS.items():
        skip = r"[^,()]*,\s*" if callback == "timer" else ""
        found = set(re.findall(rf"\b{registration}\s*\(\s*{skip}&?\s*([A-Za-z_]\w{{0,63}})\s*[,)]", source))
        if len(found) == 1:
            names[callback] = found.pop()
    return names


# The kinds of failure detail (run.failure_detail) of a program that stops when run: out of
# time, killed, exited, or the harness's word for a program that never got its loop going;
# not the grader's own reading of what came back (samples_*), which a program writing over
# its descriptors garbles without stopping.
STOPPING_DETAILS = ("timeout", "signal", "exit", "ended_early", "harness_")
STOPPED_CODES = ("playback.timeout", "playback.crashed", "playback.clock_wait")
SLOW_NOT_STUCK_MS = 1000  # a call still running this long when the time ran out is stuck, not slow


def program_stops(d: Diagnosis) -> bool:
    """Whether a diagnosis says the program a student runs freezes or dies: a playback that
    timed out or crashed by a cause of STOPPING_DETAILS, or that ended inside one of its
    functions (the harness's progress record says which)."""
    if d.code not in STOPPED_CODES:
        return False
    facts = dict(d.facts)
    kind = str(facts.get("detail", "")).split("|")[0]
    if kind == "harness_own":  # the harness's own failure is ours, not the program's
        return False
    return kind.startswith(STOPPING_DETAILS) or bool(facts.get("stuck_in"))


def program_freezes_or_crashes(d: Diagnosis) -> bool:
    """Whether a diagnosis says the program a student runs freezes or crashes (what a score cap
    is for): a playback that stops (program_stops), but not one waiting for the clock (a frame
    limiter, which runs on a PC) nor one that ended by itself, status 0, after it played
    (exit(0) at the last key: it closes, it does not crash)."""
    if not program_stops(d) or d.kind == "clock_wait":
        return False
    facts = dict(d.facts)
    detail = str(facts.get("detail", ""))
    # exit status 0 (the harness's "ended early", or frames cut short on a clean exit) after frames
    played_and_closed = (detail.startswith(("ended_early", "samples_")) and "starting=" not in detail
                         and facts.get("frames_done", 0) > 0)
    return not played_and_closed


class PlaybackPartGrader:
    """Grades the playback part from the submission's frames."""

    def __init__(self, part: PartRubric, student: PartRun, tol: Tolerance, functions: dict[str, str] | None = None):
        self.part, self.student, self.tol = part, student, tol
        self.scenarios = part.playback_scenarios
        self.functions = functions or {}  # registered_functions of the source

    def stopped(self, detail: str, scenario: int | None = None) -> tuple[tuple[str, object], ...]:
        """A failed run's facts: why, and the program's function it stopped in (run.CALLBACKS's
        name, the source's name for it, how it was registered, whether it was waiting for the
        clock) in that scenario (or the first that says)."""
        said = self.student.stuck_in
        word = said[scenario] if scenario is not None and scenario < len(said) else next((w for w in said if w), "")
        where, frame, stuck_ms = (word.split(" ") + ["", ""])[:3]
        callback, _, suffix = where.partition(":")
        return (("detail", detail), ("stuck_in", callback), ("function", self.functions.get(callback, "")),
                ("registration", REGISTRATIONS.get(callback, "")), ("waits_for_clock", suffix == "clock"),
                ("frames_done", int(frame) if frame.isdigit() else 0),
                ("stuck_ms", int(stuck_ms) if stuck_ms.isdigit() else 0))

    def failure_code(self, status: RunStatus, facts: tuple[tuple[str, object], ...]) -> str:
        """timeout, crashed, clock_wait (out of time in a loop waiting for the clock to move)
        or too_slow (out of time after frames went by, in a call that had begun less than
        SLOW_NOT_STUCK_MS before: slow, not stuck)."""
        facts = dict(facts)
        if status is not RunStatus.TIMEOUT:
            return self.code("crashed")
        if facts.get("waits_for_clock"):
            return self.code("clock_wait")
        slow = facts.get("frames_done", 0) >= 2 and facts.get("stuck_ms", 0) < SLOW_NOT_STUCK_MS
        return self.code("too_slow" if slow else "timeout")

    def code(self, kind: str) -> str:
        """The diagnosis code of a kind in this part."""
        return f"{self.part.id}.{kind}"

    def grade(self) -> PartResult:
        """The part's score and diagnoses."""
        if not self.scenarios:
            return PartResult(self.part.id, 0.0, self.part.max_score)
        if self.student.status is not RunStatus.OK:
            facts = self.stopped(self.student.detail)
            verdicts = tuple(ScenarioVerdict(sc.name, False) for sc in self.scenarios)
            return PartResult(self.part.id, 0.0, self.part.max_score,
                              (Diagnosis(self.failure_code(self.student.status, facts), facts=facts),), verdicts)
        verdicts, wrong = [], []
        for sc, frames in zip(self.scenarios, self.student.frames):
            if frames is None:
                verdicts.append(ScenarioVerdict(sc.name, False))
                continue
            ok, error = self.judged(frames, sc)
            passed = bool(ok.all()) or any(self.judged(frames.started_at(k), sc)[0].all()
                                           for k in range(1, len(frames.alternates) + 1))
            verdicts.append(ScenarioVerdict(sc.name, passed))
            if not passed:
                wrong.append((sc, frames, error))
        found = [Diagnosis(self.failure_code(failure[0], facts), scenarios=(sc.name,), facts=facts)
                 for i, (sc, failure) in enumerate(zip(self.scenarios, self.student.failures)) if failure is not None
                 for facts in [self.stopped(failure[1], i)]]
        explained = [self.explain(sc, frames, error, seen=frozenset()) for sc, frames, error in wrong]
        seen = {d.kind for d in explained} | {f"clamp {v}" for d in explained for k, v in d.facts if k == "clamp"}
        if seen & {"per_frame", "whole_seconds", "wrong_clamp"}:
            # What one scenario shows explains others that alone could not tell it: a fixed step
            # per frame where the clock is steady, a clamp of the wrong value where every step is
            # cut, a seconds clock that stands still where no second begins.
            explained = [self.explain(sc, frames, error, seen=frozenset(seen)) for sc, frames, error in wrong]
        found += explained
        passed = sum(v.passed for v in verdicts)
        score = round(self.part.max_score * passed / len(verdicts), 2)
        return PartResult(self.part.id, score, self.part.max_score, merge_diagnoses(found), tuple(verdicts))

    def judged(self, frames: Frames, sc: PlaybackScenario) -> tuple[np.ndarray, np.ndarray]:
        """Per frame: whether it is drawn at the program's own pose (within the tolerances), and
        the error (position plus orientation)."""
        pos, ang = frame_errors(frames, sc.size)
        return (pos <= self.tol.position_relative) & (ang <= self.tol.orientation_rad), pos + ang

    def explain(self, sc: PlaybackScenario, frames: Frames, error: np.ndarray, seen: frozenset) -> Diagnosis:
        """The one most specific finding for a wrong scenario."""
        if not frames.drawn.all():
            count = int((~frames.drawn).sum())
            return Diagnosis(self.code("not_drawn"), scenarios=(sc.name,), facts=(("count", count),))
        transposed = compare.orientation_errors(frames.drawn_rot, np.swapaxes(frames.own_rot, 1, 2))
        if (transposed <= self.tol.orientation_rad).all() and not (error <= self.tol.orientation_rad).all():
            return self.located("transposed", sc, frames, error)
        timing = self.timing_mistake(sc, frames, seen)
        if timing:
            kind, facts, frame = timing
            return self.located(kind, sc, frames, error, frame, facts)
        return self.located("wrong", sc, frames, error)

    def timing_mistake(self, sc: PlaybackScenario, frames: Frames, seen: frozenset):
        """(kind, facts, frame) of a recognised timing mistake, or None. ``seen``: the kinds (and
        "clamp C") other scenarios of the run showed."""
        end = sc.keys[-1].time
        expected = np.array(sc.expected_times())
        raw = np.array(sc.raw_steps())
        est = frames.estimated_time
        moved = jumps(est, end)
        slack = 5 * self.tol.playback_time_s
        precise = drawn_times(frames.drawn_pos, sc.keys)
        precise_moved = jumps(precise, end)
        seconds = np.array(sc.clock_ms) // 1000
        new_second = np.diff(np.concatenate([[sc.start_ms // 1000], seconds])) != 0
        if len(precise) > 2 and np.ptp(precise[1:]) < STILL_S:
            if "whole_seconds" in seen and not new_second[1:].any():
                return "whole_seconds", {}, 1  # a seconds clock where no second begins
            return "frozen", {"time": float(precise[1])}, None
        clamp = clamp_law(raw, precise_moved)
        if clamp is None:
            for fact in seen:  # a clamp seen elsewhere, where here every step is cut to it
                if fact.startswith("clamp "):
                    c = float(fact.split()[1])
                    if steps_clamped_at(raw[1:], precise_moved[1:], c):
                        clamp = c
        if clamp is not None and abs(clamp - PLAYBACK_MAX_STEP) > slack:
            return "wrong_clamp", {"clamp": float(f"{clamp:.2g}")}, None  # float32 time sums blur the last digits
        for k in np.flatnonzero(raw > PLAYBACK_MAX_STEP + slack):
            if abs(moved[k] - raw[k] % end) < slack:
                return "not_clamped", {"raw": float(raw[k]), "jump": float(moved[k])}, int(k)
        wraps = np.flatnonzero(np.diff(expected) < 0) + 1
        if len(wraps) and (est[wraps[0]:] >= end - slack - PLAYBACK_MAX_STEP).mean() > 0.5:
            return "no_loop", {}, int(wraps[0])
        still = np.abs(moved) < slack
        if new_second.any() and still[~new_second].all() and (~still[new_second]).any() and (~new_second).sum() > 2:
            # time() and its like: the clock counts whole seconds, so nothing moves in between
            first = int(np.flatnonzero(~new_second)[0])
            return "whole_seconds", {}, first
        if (raw[1:].std() > 0.01 or "per_frame" in seen) and moved[1:].std() < self.tol.playback_time_s:
            worst = int(np.argmax(np.abs(moved - np.minimum(raw, PLAYBACK_MAX_STEP))))
            return "per_frame", {"step": float(np.median(moved[1:]))}, worst
        return None

    def located(self, kind: str, sc: PlaybackScenario, frames: Frames, error: np.ndarray, frame: int | None = None,
                facts: dict | None = None) -> Diagnosis:
        """A diagnosis at a frame (default: the worst)."""
        f = int(np.argmax(np.where(np.isfinite(error), error, 1e300))) if frame is None else frame
        expected_t = sc.expected_times()[f]
        if kind in TIMING_KINDS:
            expected = Sample(ValueKind.TIME, (expected_t,))
            got = Sample(ValueKind.TIME, (float(frames.estimated_time[f]),))
        elif compare.position_errors(frames.drawn_pos[f], frames.own_pos[f], sc.size) > self.tol.position_relative:
            expected = Sample(ValueKind.POSITION, tuple(map(float, frames.own_pos[f])))
            got = Sample(ValueKind.POSITION, tuple(map(float, frames.drawn_pos[f])))
        else:
            expected = Sample(ValueKind.ROTATION, tuple(map(float, frames.own_rot[f].reshape(9))))
            got = Sample(ValueKind.ROTATION, tuple(map(float, frames.drawn_rot[f].reshape(9))))
        err = vertex_error(pose(frames.drawn_rot[f], frames.drawn_pos[f]), pose(frames.own_rot[f], frames.own_pos[f])) \
            if np.isfinite(frames.drawn_rot[f]).all() and np.isfinite(frames.drawn_pos[f]).all() else None
        where = Location(sc.name, expected, got, frame=f, clock_ms=sc.clock_ms[f], model_error=err)
        return Diagnosis(self.code(kind), where, (sc.name,), tuple(sorted((facts or {}).items())))

