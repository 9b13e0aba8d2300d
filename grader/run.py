"""Running a built harness on a part's scenarios, and reading back what it sampled.

The sample file is the only channel from the student's process to the grader; it is
checked for shape and count here, and anything else is the part's failure, never
a grade.
"""

from __future__ import annotations

import enum
import signal
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from . import rubric
from .limits import RUN_LIMITS
from .sandbox import Limits, Mount, RunOutcome, run_limited
from .scenarios import FunctionScenario, Key, PlaybackScenario

# softpipe: no shader JIT to redo in every fresh sandbox (llvmpipe is twice as slow to start
# without its disk cache, and the sandbox has none), and no threads: deterministic.
RUN_ENV = {"PATH": "/usr/bin:/bin", "GALLIUM_DRIVER": "softpipe", "LP_NUM_THREADS": "0", "LANG": "C.UTF-8"}


# How a process is started: Sandbox.run for the submission, trusted_runner for the grader's own.
Runner = Callable[[list[str], Path, Limits, dict[str, str], list[Mount]], RunOutcome]


def trusted_runner(argv: list[str], cwd: Path, limits: Limits, env: dict[str, str], mounts: list[Mount]) -> RunOutcome:
    """The reference's runs: limits, no namespaces."""
    return run_limited(argv, cwd, limits, env)


class RunStatus(enum.Enum):
    """How a part's process ended."""

    OK = "ok"
    CRASHED = "crashed"
    TIMEOUT = "timeout"


@dataclass(frozen=True)
class Frames:
    """What the program drew in a playback scenario, one row a frame."""

    drawn: np.ndarray  # (n,) bool: DrawModel was called
    drawn_pos: np.ndarray  # (n, 3) the pose the model was drawn at
    drawn_rot: np.ndarray  # (n, 3, 3)
    own_pos: np.ndarray  # (n, 3) the program's own linear/Euler at the expected time
    own_rot: np.ndarray  # (n, 3, 3)
    estimated_time: np.ndarray  # (n,) the animation time the drawn position tells


@dataclass(frozen=True)
class PartRun:
    """A part's run: per scenario, the samples of each variant (or frames), or why there are none."""

    status: RunStatus
    samples: dict[str, list[np.ndarray]] = field(default_factory=dict)  # variant -> per scenario (q, 3|9)
    frames: list[Frames | None] = field(default_factory=list)  # playback: per scenario
    failures: list[tuple[RunStatus, str] | None] = field(default_factory=list)  # playback: why a scenario has none
    detail: str = ""  # what went wrong, in the grader's words
    stdout: bytes = b""
    stderr: bytes = b""


def _key_line(key: Key) -> str:
    return " ".join(f"{v:.9g}" for v in (key.time, *key.pos, *key.ori))


def function_input(scenarios: tuple[FunctionScenario, ...]) -> str:
    """The harness's input for function scenarios."""
    lines = [f"kfgrade-functions 1 {len(scenarios)}"]
    for sc in scenarios:
        lines.append(f"scenario {len(sc.keys)} {len(sc.queries)}")
        lines += [_key_line(k) for k in sc.keys]
        lines += [f"{seg} {s:.9g}" for seg, s in sc.queries]
    return "\n".join(lines) + "\n"


def playback_input(sc: PlaybackScenario, snapshots: tuple[int, ...] = ()) -> str:
    """The harness's input for one playback scenario (and the frames to take pictures of)."""
    lines = [f"kfgrade-playback 1 keys {len(sc.keys)}", *(_key_line(k) for k in sc.keys),
             f"frames {len(sc.clock_ms)} {sc.start_ms}"]
    lines += [f"{ms} {t:.9g}" for ms, t in zip(sc.clock_ms, sc.expected_times())]
    lines.append(f"snapshots {len(snapshots)} " + " ".join(map(str, snapshots)))
    return "\n".join(lines) + "\n"


class SampleFileError(ValueError):
    """The sample file is not what the harness writes."""


def _floats(words: list[str]) -> list[float]:
    try:
        return [float(w) for w in words]
    except ValueError as e:
        raise SampleFileError(f"not a number in {' '.join(words)[:60]!r}") from e


def parse_function_samples(text: str, part: str, scenarios: tuple[FunctionScenario, ...]) -> dict[str, list[np.ndarray]]:
    """Variant name -> per-scenario sample arrays; raises SampleFileError on any deviation."""
    width = 3 if part in rubric.POSITION_PARTS else 9
    expected = [(i, q) for i, sc in enumerate(scenarios) for q in range(len(sc.queries))]
    lines = text.split("\n")
    if len(lines) < 2 or lines[-1] != "" or lines[-2] != "end":
        raise SampleFileError("the sample file is incomplete")
    variants: dict[str, list[np.ndarray]] = {}
    pos = 0
    while lines[pos] != "end":
        head = lines[pos].split()
        if len(head) != 2 or head[0] != "variant" or head[1] in variants:
            raise SampleFileError("a variant header is malformed")
        rows = lines[pos + 1: pos + 1 + len(expected)]
        values = np.empty((len(expected), width))
        for r, (line, (i, q)) in enumerate(zip(rows, expected)):
            words = line.split()
            if len(words) != 2 + width or words[:2] != [str(i), str(q)]:
                raise SampleFileError(f"sample row {r} is malformed")
            values[r] = _floats(words[2:])
        if len(rows) != len(expected):
            raise SampleFileError("samples are missing")
        bounds = np.cumsum([0] + [len(sc.queries) for sc in scenarios])
        variants[head[1]] = [values[a:b] for a, b in zip(bounds[:-1], bounds[1:])]
        pos += 1 + len(expected)
    return variants


def parse_frames(text: str, count: int) -> Frames:
    """The playback sample file as Frames; raises SampleFileError on any deviation."""
    lines = text.split("\n")
    if len(lines) != count + 2 or lines[-2] != "end" or lines[-1] != "":
        raise SampleFileError("the frame file is incomplete")
    rows = np.empty((count, 26))
    for f, line in enumerate(lines[:count]):
        words = line.split()
        if len(words) != 28 or words[:2] != ["frame", str(f)] or words[2] not in ("0", "1"):
            raise SampleFileError(f"frame row {f} is malformed")
        rows[f] = _floats(words[2:])
    return Frames(drawn=rows[:, 0] == 1, drawn_pos=rows[:, 1:4], drawn_rot=_glm_stack(rows[:, 4:13]),
                  own_pos=rows[:, 13:16], own_rot=_glm_stack(rows[:, 16:25]), estimated_time=rows[:, 25])


def _glm_stack(values: np.ndarray) -> np.ndarray:
    return values.reshape(-1, 3, 3).transpose(0, 2, 1)


def failed_run(outcome: RunOutcome, detail: str) -> PartRun:
    """A part's run that failed: a timeout or a crash, with what it printed."""
    status = RunStatus.TIMEOUT if outcome.timed_out else RunStatus.CRASHED
    return PartRun(status, detail=detail, stdout=outcome.stdout, stderr=outcome.stderr)


SIGNAL_MEANINGS = {
    signal.SIGSEGV: "a segmentation fault: an index out of range or a bad pointer",
    signal.SIGABRT: "abort: an exception nobody caught, a failed assert, or out of memory",
    signal.SIGFPE: "an arithmetic error, such as an integer division by zero",
    signal.SIGXFSZ: "it wrote more than {file_mb} MB of output",
    signal.SIGXCPU: "it used more than {cpu_s} s of CPU time",
    signal.SIGKILL: "it was killed (memory or process limits)",
    signal.SIGBUS: "a bus error: a bad memory access",
    signal.SIGILL: "an illegal instruction",
}


def describe(outcome: RunOutcome, limits: Limits = RUN_LIMITS) -> str:
    """Why a run failed, in a few words a student can act on."""
    if outcome.timed_out:
        return f"it did not finish within {limits.wall_s:.0f} s"
    # bubblewrap's init exits with 128 + the signal that killed the program
    sig = outcome.signal or (outcome.returncode - 128 if outcome.returncode and 128 < outcome.returncode < 160 else None)
    if sig:
        name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else ""
        meaning = SIGNAL_MEANINGS.get(sig, "").format(file_mb=limits.file_bytes >> 20, cpu_s=limits.cpu_s)
        return f"it was killed by signal {sig} {name}" + (f" ({meaning})" if meaning else "")
    if outcome.returncode == 0:
        return "it ended before the grader could call your functions (exit() while starting up?)"
    return f"it exited with status {outcome.returncode}"


def _sample_text(path: Path) -> str:
    """A file the harness wrote (SampleFileError if it cannot be read)."""
    try:
        return path.read_text(encoding="ascii", errors="replace")
    except OSError as e:
        raise SampleFileError(str(e)) from e


def read_function_samples(path: Path, part: str, scenarios: tuple[FunctionScenario, ...]) -> dict[str, list[np.ndarray]]:
    """A part's sample file, read and checked (SampleFileError if missing or malformed)."""
    return parse_function_samples(_sample_text(path), part, scenarios)


def read_frames(path: Path, scenario: PlaybackScenario) -> Frames:
    """A playback scenario's frame file, read and checked (SampleFileError if missing or malformed)."""
    return parse_frames(_sample_text(path), len(scenario.clock_ms))


def run_probe(binary: Path, workdir: Path, runner: Runner, limits: Limits = RUN_LIMITS) -> PartRun | None:
    """Start the program once and stop before any part: None if that works, else the failure
    (a hang or crash in a global constructor, which would fail every part the same way)."""
    out = workdir / "probe.out"
    outcome = runner([str(binary), "probe", out.name], workdir, limits, RUN_ENV,
                     [Mount(binary), Mount(workdir, writable=True)])
    if outcome.ok and out.is_file() and out.read_text(errors="replace") == "ok\n":
        return None
    return failed_run(outcome, "while starting up, before main: " + describe(outcome, limits))


def run_functions(binary: Path, part: str, scenarios: tuple[FunctionScenario, ...], workdir: Path,
                  runner: Runner, all_variants: bool = False, limits: Limits = RUN_LIMITS) -> PartRun:
    """Call the part's function on its scenarios in a process of its own."""
    inp, out = workdir / f"{part}.in", workdir / f"{part}.out"
    inp.write_text(function_input(scenarios))
    argv = [str(binary), "functions", part, inp.name, out.name] + (["--all-variants"] if all_variants else [])
    outcome = runner(argv, workdir, limits, RUN_ENV, [Mount(binary), Mount(workdir, writable=True)])
    if not outcome.ok:
        return failed_run(outcome, describe(outcome, limits))
    try:
        samples = read_function_samples(out, part, scenarios)
    except SampleFileError as e:
        return PartRun(RunStatus.CRASHED, detail=str(e), stdout=outcome.stdout, stderr=outcome.stderr)
    return PartRun(RunStatus.OK, samples=samples, stdout=outcome.stdout, stderr=outcome.stderr)


def run_playback(binary: Path, scenario: PlaybackScenario, workdir: Path, runner: Runner,
                 limits: Limits = RUN_LIMITS, snapshots: tuple[int, ...] = ()) -> tuple[RunOutcome, Frames | str]:
    """Drive the program through one playback scenario; frames, or why there are none.
    Pictures of the ``snapshots`` frames are left in workdir as snapshot-F.ppm."""
    inp, out = workdir / f"playback-{scenario.name}.in", workdir / f"playback-{scenario.name}.out"
    inp.write_text(playback_input(scenario, snapshots))
    outcome = runner([str(binary), "playback", inp.name, out.name], workdir, limits, RUN_ENV,
                     [Mount(binary), Mount(workdir, writable=True)])
    if not outcome.ok:
        reason = outcome.stderr.decode("utf-8", "replace")
        marker = "kfgrade harness: "
        if outcome.returncode == 3 and marker in reason:
            return outcome, reason.split(marker, 1)[1].strip()
        return outcome, describe(outcome, limits)
    try:
        return outcome, read_frames(out, scenario)
    except SampleFileError as e:
        return outcome, str(e)


def combine_playbacks(results: list[tuple[RunOutcome, Frames | str]]) -> PartRun:
    """The playback part from its scenarios' runs; it fails as a whole only if every scenario failed."""
    frames = [r if isinstance(r, Frames) else None for _, r in results]
    failures = [None if isinstance(r, Frames) else (RunStatus.TIMEOUT if o.timed_out else RunStatus.CRASHED, r)
                for o, r in results]
    stdout = b"".join(o.stdout for o, _ in results)
    stderr = b"".join(o.stderr for o, _ in results)
    if results and not any(frames):
        status = RunStatus.TIMEOUT if all(o.timed_out for o, _ in results) else RunStatus.CRASHED
        return PartRun(status, frames=frames, failures=failures, detail=failures[0][1], stdout=stdout, stderr=stderr)
    return PartRun(RunStatus.OK, frames=frames, failures=failures, stdout=stdout, stderr=stderr)


def run_playbacks(binary: Path, scenarios: tuple[PlaybackScenario, ...], workdir: Path, runner: Runner) -> PartRun:
    """All playback scenarios, one process each, one after another."""
    return combine_playbacks([run_playback(binary, sc, workdir, runner) for sc in scenarios])
