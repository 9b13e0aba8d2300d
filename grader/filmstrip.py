"""The filmstrip: the model as the submission's own display code drew it (rendered
offscreen by OSMesa in the harness) beside the reference's, at a few instants of
a playback scenario; as PNG images for the HTML report."""

from __future__ import annotations

import dataclasses
import hashlib
import os
import shutil
import struct
import tempfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

from .build import Toolchain
from .limits import RUN_LIMITS
from .run import PICTURE_SIZE, WaitingPlayback, playback_input, run_playback, trusted_runner
from .sandbox import Limits, Sandbox
from .scenarios import PlaybackScenario

SNAPSHOT_COUNT = 4
# The template's keyboard callback: the key that makes the program play each method
METHOD_KEYS = {"linear": "1", "hermite": "2", "bezier": "3", "bspline": "4", "euler": "e", "slerp": "q"}
POSITION_METHODS, ORIENTATION_METHODS = ("hermite", "bezier", "bspline", "linear"), ("slerp", "euler")


FILM_STEP_MS = 50


def film_scenario(keys) -> PlaybackScenario:
    """One steady loop over the program's keys, a frame every 50 ms, so that the strip can
    show any moment of the animation (a graded scenario may cover only its start)."""
    start_ms = 1000
    count = max(1, int(keys[-1].time * 1000) // FILM_STEP_MS)
    return PlaybackScenario("filmstrip", "one steady loop over the program's keys, for the filmstrip", tuple(keys),
                            start_ms, tuple(start_ms + FILM_STEP_MS * (i + 1) for i in range(count)))


def frames_where_they_differ(scenario: PlaybackScenario, motion, methods: tuple[str, ...]) -> tuple[int, ...]:
    """SNAPSHOT_COUNT frames of the scenario at the animation times where the filmed methods'
    dense samples (motion.py, on the same keys) differ most from the reference's, the rest
    spread over the scenario (a playback mistake, or one that shows at fewer moments)."""
    import numpy as np

    from . import geometry
    from .motion import moments
    from .rubric import POSITION_PARTS

    traces = [t for t in motion if t.part in methods and t.part not in ("linear", "euler")]
    chosen: list[int] = []
    if traces:
        times = np.asarray(traces[0].times)
        error = np.zeros(len(times))
        for t in traces:
            got, expected = np.asarray(t.got, dtype=float), np.asarray(t.expected, dtype=float)
            if t.part in POSITION_PARTS:
                error += np.linalg.norm(got - expected, axis=1)
            else:
                finite = np.isfinite(got).all(axis=(1, 2))
                angle = np.full(len(got), np.inf)
                angle[finite] = geometry.rotation_angle_between(got[finite], expected[finite])
                error += angle
        expected_times = np.asarray(scenario.expected_times())
        for i in moments(error, times, SNAPSHOT_COUNT):
            frame = int(np.argmin(np.abs(expected_times - times[i])))
            if frame not in chosen:
                chosen.append(frame)
    spread = [f for f in snapshot_frames(scenario) if f not in chosen]
    return tuple(sorted(chosen + spread[:SNAPSHOT_COUNT - len(chosen)]))


def filmed_methods(parts) -> tuple[str, ...]:
    """The methods the filmstrip should play (a position method, an orientation method): those
    that lost points or were diagnosed, the given ones (linear, Euler) otherwise; none when
    nothing went wrong but the stubs (there is nothing to show), nor when the playback froze
    or crashed (it would again, at the cost of another run's time; the report says so first)."""
    from .diagnose_playback import program_stops

    if any(program_stops(d) for p in parts for d in p.diagnoses):
        return ()
    wrong = [p.id for p in parts if (p.score < p.max_score or p.diagnoses) and not p.is_stub]
    if not wrong:
        return ()
    position = next((m for m in POSITION_METHODS if m in wrong), "linear")
    orientation = next((m for m in ORIENTATION_METHODS if m in wrong), "euler")
    return position, orientation


def method_keys(methods: tuple[str, ...]) -> str:
    """The keys a student presses to play these methods (the template's Keyboard)."""
    return "".join(METHOD_KEYS[m] for m in methods)


def snapshot_frames(scenario: PlaybackScenario) -> tuple[int, ...]:
    """A few frames spread over the scenario."""
    n = len(scenario.clock_ms)
    return tuple(sorted({int(n * (i + 1) / (SNAPSHOT_COUNT + 1)) for i in range(SNAPSHOT_COUNT)}))


def rgb_to_png(rgb: bytes, width: int = PICTURE_SIZE[0], height: int = PICTURE_SIZE[1]) -> bytes:
    """RGB bytes (8 bits, top row first; exactly width x height, as run.parse_pictures checked) as a PNG."""
    rows = b"".join(b"\0" + rgb[y * width * 3:(y + 1) * width * 3] for y in range(height))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows, 6)) + chunk(b"IEND", b""))


def _pngs(pictures: dict[int, bytes], frames: tuple[int, ...]) -> list[bytes | None]:
    return [rgb_to_png(pictures[f]) if f in pictures else None for f in frames]


def filmstrip(binary: Path, scenario: PlaybackScenario, workdir: Path, sandbox: Sandbox, toolchain: Toolchain,
              limits: Limits = RUN_LIMITS, presses: str = "", frames: tuple[int, ...] | None = None
              ) -> list[tuple[float, bytes | None, bytes | None]]:
    """(animation time, the submission's picture, the reference's) at each of ``frames``
    (snapshot_frames by default), the program playing the methods the keys ``presses``
    choose (as a student presses them; the given methods if "")."""
    frames = frames or snapshot_frames(scenario)
    scenario = up_to_last(scenario, frames)
    folder = workdir / "filmstrip-student"
    folder.mkdir()
    mine = run_playback(binary, scenario, folder, sandbox.run, limits, frames, presses).pictures
    return beside_the_reference(mine, scenario, frames, toolchain, workdir, presses)


def up_to_last(scenario: PlaybackScenario, frames: tuple[int, ...]) -> PlaybackScenario:
    """The scenario without the frames past the last one shown."""
    return dataclasses.replace(scenario, clock_ms=scenario.clock_ms[:max(frames) + 1])


def beside_the_reference(mine: dict[int, bytes], scenario: PlaybackScenario, frames: tuple[int, ...],
                         toolchain: Toolchain, workdir: Path, presses: str
                         ) -> list[tuple[float, bytes | None, bytes | None]]:
    """(animation time, the submission's picture, the reference's) at each frame."""
    times = scenario.expected_times()
    theirs = reference_pictures(toolchain, scenario, frames, workdir / "filmstrip-reference", presses)
    return [(times[f], a, b) for f, a, b in zip(frames, _pngs(mine, frames), theirs)]


class EarlyFilm:
    """The filmstrip's run begun with the grading, before it is known what to film: the
    program starts in its sandbox meanwhile and waits (WaitingPlayback), so that only its
    playing is left when the verdict says which methods went wrong. shoot() or cancel(), once."""

    def __init__(self, binary: Path, scenario: PlaybackScenario, workdir: Path, sandbox: Sandbox,
                 toolchain: Toolchain, limits: Limits, wait_s: float):
        self.scenario, self.workdir, self.toolchain = scenario, workdir, toolchain
        self.used = False  # shot, or being shot (else cancel() stops it)
        folder = workdir / "filmstrip-student"
        folder.mkdir()
        self._run = WaitingPlayback(binary, scenario, SNAPSHOT_COUNT, folder, sandbox.run, limits, wait_s)

    def shoot(self, presses: str, frames: tuple[int, ...]) -> list[tuple[float, bytes | None, bytes | None]]:
        """What filmstrip() gives for these keys and frames."""
        scenario = up_to_last(self.scenario, frames)
        mine = self._run.give(scenario, frames, presses)
        return beside_the_reference(mine, scenario, frames, self.toolchain, self.workdir, presses)

    def cancel(self) -> None:
        """Nothing to film: the waiting program stops."""
        self._run.cancel()


def reference_pictures(toolchain: Toolchain, scenario: PlaybackScenario, frames: tuple[int, ...],
                       workdir: Path, presses: str = "") -> list[bytes | None]:
    """The reference's pictures of these frames: drawn once (in ``workdir``, made then), then
    kept beside its binary, keyed by the binary and the scenario (the same for every
    submission of a class)."""
    binary = toolchain.reference_binary()
    key = hashlib.sha256(str(binary).encode() + playback_input(scenario, frames, presses).encode()).hexdigest()[:24]
    cached = [binary.parent / "filmstrip" / f"{key}-{f}.png" for f in frames]
    if all(p.is_file() for p in cached):
        return [p.read_bytes() or None for p in cached]
    workdir.mkdir()
    pictures = _pngs(run_playback(binary, scenario, workdir, trusted_runner, RUN_LIMITS, frames, presses).pictures,
                     frames)
    try:
        cached[0].parent.mkdir(exist_ok=True)
        for path, picture in zip(cached, pictures):
            tmp = path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_bytes(picture or b"")
            os.replace(tmp, path)
    except OSError:
        pass  # the installed cache is read-only to this user: drawn again next time
    return pictures


class LaterFilm:
    """A filmstrip still to shoot: the submission's program kept in a folder of its own
    (0711, as a grading's) with what to film, until shot or dropped. The service shoots it
    only when the report's pictures are wanted; the grading's own folder is gone by then."""

    def __init__(self, binary: Path, scenario: PlaybackScenario, presses: str, frames: tuple[int, ...],
                 sandbox: Sandbox, toolchain: Toolchain, limits: Limits, parent: str):
        self._folder = tempfile.TemporaryDirectory(prefix="kfgrade-film-", dir=parent)
        self.folder = Path(self._folder.name)
        os.chmod(self.folder, 0o711)
        self.binary = self.folder / binary.name
        shutil.copy2(binary, self.binary)
        self.scenario, self.presses, self.frames = scenario, presses, frames
        self.sandbox, self.toolchain, self.limits = sandbox, toolchain, limits
        self._shots = 0

    def shoot(self) -> tuple[tuple[float, bytes | None, bytes | None], ...]:
        """The filmstrip (filmstrip()), in a new folder of this one's each time."""
        self._shots += 1
        runs = self.folder / f"runs-{self._shots}"
        runs.mkdir(mode=0o711)
        return tuple(filmstrip(self.binary, self.scenario, runs, self.sandbox, self.toolchain, self.limits,
                               self.presses, self.frames))

    def drop(self) -> None:
        """Remove the program and its folder (again: nothing)."""
        self._folder.cleanup()


@dataclass
class LaterFilms:
    """Where a grading leaves its filmstrip to shoot later (grade_submission's later_films):
    a folder its caller made (passable by the sandbox's uids) and removes."""

    folder: str
    films: list[LaterFilm] = field(default_factory=list)
