"""Running a built harness on a part's scenarios, and reading back what it sampled.

The harness writes its samples to a channel the grader opened before the run
(channels.py), the only way from the student's process to the grader; what comes
back is checked for size, shape and count here, and anything else is the part's
failure, never a grade. The harness's own failures come back as a code of a fixed
list, worded here: no text of the run reaches a report as the grader's words.
"""

from __future__ import annotations

import dataclasses
import enum
import math
import os
import re
import signal
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from . import rubric
from .channels import Channel, ChannelOverflow, Channels
from .limits import RUN_LIMITS
from .sandbox import Limits, Mount, RunOutcome, run_limited
from .scenarios import FunctionScenario, Key, PlaybackScenario

# softpipe: no shader JIT to redo in every fresh sandbox (llvmpipe is twice as slow to start
# without its disk cache, and the sandbox has none), and no threads: deterministic.
RUN_ENV = {"PATH": "/usr/bin:/bin", "GALLIUM_DRIVER": "softpipe", "LP_NUM_THREADS": "0", "LANG": "C.UTF-8"}


# How a process is started: Sandbox.run for the submission, trusted_runner for the grader's own;
# the last argument is the descriptors the run inherits (its channels).
Runner = Callable[[list[str], Path, Limits, dict[str, str], list[Mount], tuple[int, ...]], RunOutcome]

PICTURE_SIZE = (320, 240)  # the harness's framebuffer (offscreen_glut.cpp): every snapshot is this size
NUMBER_CHARS = 17  # the most a " %.9g" takes
# The harness's failure codes (harness_main.cpp's Fail) that the catalogue words
# (failure_harness_CODE); any other is the harness's own failure.
HARNESS_FAILURES = ("no_window", "no_display", "no_main", "main_returned", "disk_full")
# The variants of a sample file that are the submission's own functions: sampled with the
# harness's decoy keys in the global `keyframes` ("student"), and again with the scenario's
# own keys there too (KEYS_IN_GLOBAL): where the two differ, the function reads the global.
STUDENT, KEYS_IN_GLOBAL = "student", "keys_in_global"


def failure_detail(kind: str, **facts: object) -> str:
    """Why a run failed, as data: a kind and its facts (``kind|name=value|...``), worded in
    each language by catalogue.failure_text; never text of the run's."""
    return kind + "".join(f"|{name}={value}" for name, value in facts.items())


def trusted_runner(argv: list[str], cwd: Path, limits: Limits, env: dict[str, str], mounts: list[Mount],
                   pass_fds: tuple[int, ...] = ()) -> RunOutcome:
    """The reference's runs: limits, no namespaces."""
    return run_limited(argv, cwd, limits, env, pass_fds=pass_fds)


def sample_bound(part: str, scenarios: tuple[FunctionScenario, ...], mutants: int = 0) -> int:
    """The most a sample file can take: the submission's two blocks (STUDENT, KEYS_IN_GLOBAL)
    and ``mutants`` more."""
    width = 3 if part in rubric.POSITION_PARTS else 9
    rows = sum(len(sc.queries) for sc in scenarios)
    return (2 + mutants) * (64 + rows * (24 + width * NUMBER_CHARS)) + 8


def frame_bound(scenario: PlaybackScenario) -> int:
    """The most a playback scenario's frame file can take."""
    return len(scenario.clock_ms) * (32 + (15 + 12 * len(scenario.start_offsets())) * NUMBER_CHARS) + 8


def picture_bound(count: int) -> int:
    """The most ``count`` snapshots can take."""
    return count * (64 + PICTURE_SIZE[0] * PICTURE_SIZE[1] * 3)


def harness_failure(text: str, limits: Limits = RUN_LIMITS) -> str | None:
    """The failure detail of the harness's failure record ("fail CODE"), if that is what text is."""
    words = text.split("\n")
    if len(words) == 2 and words[1] == "" and words[0].startswith("fail "):
        code = words[0][5:]
        if code == "disk_full":
            return failure_detail("harness_disk_full", mib=limits.scratch_bytes >> 20)
        return failure_detail(f"harness_{code}" if code in HARNESS_FAILURES else "harness_own")
    return None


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
    # the program's own pose at the expected time shifted by each other start offset
    # (PlaybackScenario.start_offsets()[1:]): (offset, (n, 3), (n, 3, 3))
    alternates: tuple[tuple[float, np.ndarray, np.ndarray], ...] = ()

    def started_at(self, index: int) -> "Frames":
        """These frames judged against the program's own pose at start offset ``index`` (0: the contract's)."""
        if index == 0:
            return self
        _, pos, rot = self.alternates[index - 1]
        return Frames(self.drawn, self.drawn_pos, self.drawn_rot, pos, rot, self.estimated_time)


@dataclass(frozen=True)
class ScenarioRun:
    """One playback scenario's run: how it ended, its frames or why there are none, and the
    pictures of the frames asked for (frame -> RGB bytes of PICTURE_SIZE)."""

    outcome: RunOutcome
    frames: Frames | None
    failure: str = ""
    pictures: dict[int, bytes] = field(default_factory=dict)
    stuck_in: str = ""  # the program's function it was in when it failed (CALLBACKS), or ""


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
    sample_text: str = ""  # the sample file as it came back (the reference's runs cache it)
    stuck_in: tuple[str, ...] = ()  # playback: per scenario, the program's function it stopped in (run.stuck_in)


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


def playback_input(sc: PlaybackScenario, snapshots: tuple[int, ...] = (), presses: str = "",
                   progress_fd: int | None = None) -> str:
    """The harness's input for one playback scenario (and the frames to take pictures of): the
    keys to press before the first frame, if not the given methods' ("1e"), and the descriptor
    where the harness writes which of the program's functions is running (stuck_in)."""
    lines = [f"kfgrade-playback 1 keys {len(sc.keys)}", *(_key_line(k) for k in sc.keys),
             f"frames {len(sc.clock_ms)} {sc.start_ms}"]
    lines += [f"{ms} {t:.9g}" for ms, t in zip(sc.clock_ms, sc.expected_times())]
    lines.append(f"snapshots {len(snapshots)} " + " ".join(map(str, snapshots)))
    offsets = sc.start_offsets()
    lines.append(f"offsets {len(offsets)} " + " ".join(f"{o:.9g}" for o in offsets))
    if presses:
        lines.append(f"press {presses}")
    if progress_fd is not None:
        lines.append(f"progress {progress_fd}")
    return "\n".join(lines) + "\n"


# The program's functions the harness calls in a playback, as it writes them on the progress
# channel: main, then the callbacks it registered with GLUT.
CALLBACKS = ("main", "reshape", "keyboard", "idle", "timer", "display")
PROGRESS_BYTES = 32  # harness_main.cpp Progress: "idle 12 840" (or "idle:clock 12 840") and NULs
PROGRESS = re.compile(rf"(?P<where>({'|'.join(CALLBACKS)})(:clock)? \d{{1,9}}) (?P<called_ms>\d{{1,9}})")


def stuck_in(progress: Channel, outcome: RunOutcome) -> str:
    """Which of the program's functions a failed run was in, at which frame, and for how many
    milliseconds it had been in it when the run ended ("idle 12 2150": one of CALLBACKS, with
    ":clock" if it was waiting in a loop for the clock to move), or "" (it worked, or the channel holds
    anything else: it is the submission's to write; "end" when it came through)."""
    word = progress.head()[:PROGRESS_BYTES].split(b"\0")[0].decode("ascii", "replace")
    match = PROGRESS.fullmatch(word)
    if not match:
        return ""
    return f"{match['where']} {max(0, round(outcome.wall_s * 1000) - int(match['called_ms']))}"


class SampleFileError(ValueError):
    """The sample file is not what the harness writes."""


def _floats(words: list[str]) -> list[float]:
    try:
        return [float(w) for w in words]
    except ValueError as e:
        raise SampleFileError(failure_detail("sample_not_number")) from e  # never the run's text: it is data


def parse_function_samples(text: str, part: str, scenarios: tuple[FunctionScenario, ...]) -> dict[str, list[np.ndarray]]:
    """Variant name -> per-scenario sample arrays; raises SampleFileError on any deviation."""
    width = 3 if part in rubric.POSITION_PARTS else 9
    expected = [(i, q) for i, sc in enumerate(scenarios) for q in range(len(sc.queries))]
    lines = text.split("\n")
    if len(lines) < 2 or lines[-1] != "" or lines[-2] != "end":
        raise SampleFileError(failure_detail("samples_incomplete"))
    variants: dict[str, list[np.ndarray]] = {}
    pos = 0
    while lines[pos] != "end":
        head = lines[pos].split()
        if len(head) != 2 or head[0] != "variant" or head[1] in variants:
            raise SampleFileError(failure_detail("samples_malformed", row=pos))
        rows = lines[pos + 1: pos + 1 + len(expected)]
        values = np.empty((len(expected), width))
        for r, (line, (i, q)) in enumerate(zip(rows, expected)):
            words = line.split()
            if len(words) != 2 + width or words[:2] != [str(i), str(q)]:
                raise SampleFileError(failure_detail("samples_malformed", row=r))
            values[r] = _floats(words[2:])
        if len(rows) != len(expected):
            raise SampleFileError(failure_detail("samples_incomplete"))
        bounds = np.cumsum([0] + [len(sc.queries) for sc in scenarios])
        variants[head[1]] = [values[a:b] for a, b in zip(bounds[:-1], bounds[1:])]
        pos += 1 + len(expected)
    return variants


def parse_frames(text: str, count: int, offsets: tuple[float, ...] = (0.0,)) -> Frames:
    """The playback sample file as Frames (with the program's own pose at each of the start
    ``offsets``, the contract's first); raises SampleFileError on any deviation."""
    lines = text.split("\n")
    if len(lines) != count + 2 or lines[-2] != "end" or lines[-1] != "":
        raise SampleFileError(failure_detail("samples_incomplete"))
    width = 1 + 12 + 12 * len(offsets) + 1
    rows = np.empty((count, width))
    for f, line in enumerate(lines[:count]):
        words = line.split()
        if len(words) != 2 + width or words[:2] != ["frame", str(f)] or words[2] not in ("0", "1"):
            raise SampleFileError(failure_detail("samples_malformed", row=f))
        rows[f] = _floats(words[2:])
    own = [(rows[:, 13 + 12 * k: 16 + 12 * k], _glm_stack(rows[:, 16 + 12 * k: 25 + 12 * k]))
           for k in range(len(offsets))]
    return Frames(drawn=rows[:, 0] == 1, drawn_pos=rows[:, 1:4], drawn_rot=_glm_stack(rows[:, 4:13]),
                  own_pos=own[0][0], own_rot=own[0][1], estimated_time=rows[:, -1],
                  alternates=tuple((o, pos, rot) for o, (pos, rot) in zip(offsets[1:], own[1:])))


def _glm_stack(values: np.ndarray) -> np.ndarray:
    return values.reshape(-1, 3, 3).transpose(0, 2, 1)


def parse_pictures(data: bytes, frames: tuple[int, ...]) -> dict[int, bytes]:
    """Frame -> its RGB bytes (PICTURE_SIZE, top row first), for the frames that came back in
    order; the header of each is checked against what was asked before its bytes are taken."""
    width, height = PICTURE_SIZE
    size = width * height * 3
    pictures, pos = {}, 0
    for frame in frames:
        end = data.find(b"\n", pos, pos + 64)
        if end < 0 or data[pos:end] != f"snapshot {frame} {width} {height}".encode() or end + 1 + size > len(data):
            break
        pictures[frame] = data[end + 1: end + 1 + size]
        pos = end + 1 + size
    return pictures


def killed_by(outcome: RunOutcome) -> int | None:
    """The signal that ended the program, directly or through bubblewrap's init (which exits
    with 128 + that signal)."""
    if outcome.signal:
        return outcome.signal
    code = outcome.returncode
    return code - 128 if code is not None and 128 < code < 160 else None


def out_of_time(outcome: RunOutcome) -> bool:
    """Whether the run ran out of time: the wall-clock watchdog, or its CPU limit (SIGXCPU),
    which a busy loop reaches about when the watchdog does: an endless loop either way."""
    return outcome.timed_out or killed_by(outcome) == signal.SIGXCPU


def failed_run(outcome: RunOutcome, detail: str) -> PartRun:
    """A part's run that failed: a timeout or a crash, with what it printed."""
    status = RunStatus.TIMEOUT if out_of_time(outcome) else RunStatus.CRASHED
    return PartRun(status, detail=detail, stdout=outcome.stdout, stderr=outcome.stderr)


def describe(outcome: RunOutcome, limits: Limits = RUN_LIMITS, out: Channel | None = None,
             starting: bool = False) -> str:
    """Why a run failed, as a failure detail a student can act on (worded by the catalogue);
    ``out`` is its sample channel, where the harness records its own failures; ``starting``:
    the program was only starting (the probe)."""
    start = {"starting": 1} if starting else {}
    if out is not None and outcome.returncode == 3 and not outcome.timed_out:
        try:
            failure = harness_failure(out.text(), limits)
        except ChannelOverflow:
            failure = None
        if failure:
            return failure
    if out_of_time(outcome):
        return failure_detail("timeout", seconds=f"{limits.wall_s:.0f}", **start)
    sig = killed_by(outcome)
    if sig:
        name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else ""
        return failure_detail("signal", number=sig, name=name or "-", file_mb=limits.file_bytes >> 20, **start)
    if outcome.returncode == 0:
        return failure_detail("ended_early", **start)
    return failure_detail("exit", status=outcome.returncode, **start)


def read_channel(channel: Channel) -> str:
    """A channel's text as the harness wrote it (SampleFileError if it wrote too much)."""
    try:
        return channel.text()
    except ChannelOverflow as e:
        raise SampleFileError(failure_detail("samples_too_large")) from e


def read_function_samples(channel: Channel, part: str, scenarios: tuple[FunctionScenario, ...]
                          ) -> tuple[str, dict[str, list[np.ndarray]]]:
    """A function part's samples as they came back, and checked (SampleFileError if not)."""
    text = read_channel(channel)
    return text, parse_function_samples(text, part, scenarios)


def read_frames(channel: Channel, scenario: PlaybackScenario) -> Frames:
    """A playback scenario's frames as they came back, checked (SampleFileError if not)."""
    return parse_frames(read_channel(channel), len(scenario.clock_ms), scenario.start_offsets())


def run_probe(binary: Path, workdir: Path, runner: Runner, limits: Limits = RUN_LIMITS) -> PartRun | None:
    """Start the program once and stop before any part: None if that works, else the failure
    (a hang or crash in a global constructor, which would fail every part the same way)."""
    with Channels() as channels:
        out = channels.open(16)
        outcome = runner([str(binary), "probe", str(out.fd)], workdir, limits, RUN_ENV,
                         [Mount(binary), Mount(workdir, scratch=True)], channels.fds)
        if outcome.ok and out.head() == b"ok\n":
            return None
    return failed_run(outcome, describe(outcome, limits, starting=True))


def run_functions(binary: Path, part: str, scenarios: tuple[FunctionScenario, ...], workdir: Path,
                  runner: Runner, all_variants: bool = False, limits: Limits = RUN_LIMITS) -> PartRun:
    """Call the part's function on its scenarios in a process of its own (in ``workdir``, a
    folder the grader has just made: nothing of the submission's has been in it)."""
    inp = workdir / f"{part}.in"
    inp.write_text(function_input(scenarios))
    with Channels() as channels:
        out = channels.open(sample_bound(part, scenarios, 64 if all_variants else 0))
        argv = [str(binary), "functions", part, inp.name, str(out.fd)] + (["--all-variants"] if all_variants else [])
        outcome = runner(argv, workdir, limits, RUN_ENV, [Mount(binary), Mount(workdir, scratch=True)], channels.fds)
        if not outcome.ok:
            return failed_run(outcome, describe(outcome, limits, out))
        try:
            text, samples = read_function_samples(out, part, scenarios)
        except SampleFileError as e:
            return PartRun(RunStatus.CRASHED, detail=str(e), stdout=outcome.stdout, stderr=outcome.stderr)
    return PartRun(RunStatus.OK, samples=samples, stdout=outcome.stdout, stderr=outcome.stderr, sample_text=text)


def run_playback(binary: Path, scenario: PlaybackScenario, workdir: Path, runner: Runner,
                 limits: Limits = RUN_LIMITS, snapshots: tuple[int, ...] = (), presses: str = "") -> ScenarioRun:
    """Drive the program through one playback scenario (in a folder the grader has just made):
    how it ended, its frames or why there are none, and the pictures of the ``snapshots`` frames
    (of the methods the keys ``presses`` choose, if given)."""
    inp = workdir / f"playback-{scenario.name}.in"
    with Channels() as channels:
        out, pictures = channels.open(frame_bound(scenario)), channels.open(picture_bound(len(snapshots)))
        progress = channels.open(PROGRESS_BYTES)
        inp.write_text(playback_input(scenario, snapshots, presses, progress.fd))
        outcome = runner([str(binary), "playback", inp.name, str(out.fd), str(pictures.fd)], workdir, limits,
                         RUN_ENV, [Mount(binary), Mount(workdir, scratch=True)], channels.fds)
        taken = read_pictures(pictures, snapshots)
        if not outcome.ok:
            return ScenarioRun(outcome, None, describe(outcome, limits, out), taken, stuck_in(progress, outcome))
        try:
            return ScenarioRun(outcome, read_frames(out, scenario), "", taken)
        except SampleFileError as e:
            return ScenarioRun(outcome, None, str(e), taken, stuck_in(progress, outcome))


class WaitingPlayback:
    """A playback run begun before what it plays is known: the program starts in its sandbox
    (its libraries, its globals, the OSMesa context) and reads its input from a pipe, which
    give() fills and closes, or cancel() closes empty (it then stops, malformed_input). The
    pipe's write end stays the grader's. Its run's wall limit includes the wait; its playing,
    once read, has a run's wall limit of its own (the harness's alarm)."""

    def __init__(self, binary: Path, longest: PlaybackScenario, snapshots: int, workdir: Path, runner: Runner,
                 limits: Limits, wait_s: float):
        from concurrent.futures import ThreadPoolExecutor

        self._channels = Channels()
        self._out = self._channels.open(frame_bound(longest))
        self._pictures = self._channels.open(picture_bound(snapshots))
        self._progress = self._channels.open(PROGRESS_BYTES)
        read_end, self._write_end = os.pipe()  # neither inheritable: only read_end is passed, by number
        self._read_end = read_end
        argv = [str(binary), "playback", f"fd:{read_end}", str(self._out.fd), str(self._pictures.fd)]
        self._play_s = limits.wall_s  # the harness's alarm, from when it has read what to play
        limits = dataclasses.replace(limits, wall_s=limits.wall_s + wait_s)
        self._pool = ThreadPoolExecutor(max_workers=1)
        self._outcome = self._pool.submit(runner, argv, workdir, limits, RUN_ENV,
                                          [Mount(binary), Mount(workdir, scratch=True)],
                                          (*self._channels.fds, read_end))

    def give(self, scenario: PlaybackScenario, snapshots: tuple[int, ...], presses: str = "") -> dict[int, bytes]:
        """Play ``scenario`` (at most as long as the longest given), taking pictures of
        ``snapshots``; the pictures taken (none if the run failed)."""
        text = playback_input(scenario, snapshots, presses, self._progress.fd) + f"limit {math.ceil(self._play_s)}\n"
        try:
            os.write(self._write_end, text.encode())
        except OSError:
            pass  # the program ended before reading: it has no pictures
        return self._finish(snapshots)

    def cancel(self) -> None:
        """Nothing to play: the program reads an empty input and stops."""
        self._finish(())

    def _finish(self, snapshots: tuple[int, ...]) -> dict[int, bytes]:
        if self._write_end >= 0:
            os.close(self._write_end)
            self._write_end = -1
        try:
            self._outcome.result()
            return read_pictures(self._pictures, snapshots)
        finally:
            self._pool.shutdown()
            os.close(self._read_end)
            self._channels.__exit__(None, None, None)


def read_pictures(channel: Channel, frames: tuple[int, ...]) -> dict[int, bytes]:
    """The pictures of ``frames`` that came back on a channel (none if it holds more than they take)."""
    try:
        return parse_pictures(channel.read(), frames) if frames else {}
    except ChannelOverflow:
        return {}


def combine_playbacks(results: list[ScenarioRun]) -> PartRun:
    """The playback part from its scenarios' runs; it fails as a whole only if every scenario failed."""
    frames = [r.frames for r in results]
    failures = [None if r.frames is not None else
                (RunStatus.TIMEOUT if out_of_time(r.outcome) else RunStatus.CRASHED, r.failure) for r in results]
    stdout = b"".join(r.outcome.stdout for r in results)
    stderr = b"".join(r.outcome.stderr for r in results)
    stopped = tuple(r.stuck_in if r.frames is None else "" for r in results)
    if results and not any(f is not None for f in frames):
        status = RunStatus.TIMEOUT if all(out_of_time(r.outcome) for r in results) else RunStatus.CRASHED
        return PartRun(status, frames=frames, failures=failures, detail=failures[0][1], stdout=stdout, stderr=stderr,
                       stuck_in=stopped)
    return PartRun(RunStatus.OK, frames=frames, failures=failures, stdout=stdout, stderr=stderr, stuck_in=stopped)


def run_playbacks(binary: Path, scenarios: tuple[PlaybackScenario, ...], workdir: Path, runner: Runner) -> PartRun:
    """All playback scenarios, one process each, one after another."""
    return combine_playbacks([run_playback(binary, sc, workdir, runner) for sc in scenarios])
