"""Golden reference answers: the reference's samples for every fixed scenario,
committed under reference/, changed only by `kfgrade reference --update`, and
compared by `kfgrade reference --check` (CI) so that the reference cannot drift."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np

from .build import BuildError, Toolchain
from .catalogue import failure_text
from .reference_runs import ReferenceRuns
from .rubric import FUNCTION_PARTS, Assignment
from .run import STUDENT, RunStatus, run_playbacks, trusted_runner
from .shipped import reference_dir

GOLDENS_FILE = reference_dir() / "goldens.json"
DRIFT = 1e-6  # absolute: far above float noise between compilers, far below any real change


def collect(assignment: Assignment, toolchain: Toolchain) -> dict:
    """{part: {scenario: rows}} from a fresh run of the reference on the public scenarios."""
    out: dict[str, dict[str, list]] = {}
    with tempfile.TemporaryDirectory(prefix="kfgrade-goldens-") as tmp:
        runs = ReferenceRuns(toolchain, Path(tmp))
        binary = toolchain.reference_binary()
        for part in assignment.parts:
            if part.id in FUNCTION_PARTS:
                run = runs.run_part(binary, part)
                out[part.id] = {sc.name: np.round(rows, 7).tolist()
                                for sc, rows in zip(part.function_scenarios, run.samples[STUDENT]) if sc.public}
            elif part.playback_scenarios:
                folder = Path(tmp) / "playback"
                folder.mkdir()
                run = run_playbacks(binary, part.playback_scenarios, folder, trusted_runner)
                if run.status is not RunStatus.OK or any(f is None for f in run.frames):
                    raise BuildError(f"the reference's playback failed: {failure_text(run.detail, 'en')}")
                out[part.id] = {sc.name: np.round(np.hstack([f.drawn_pos, f.drawn_rot.reshape(-1, 9)]), 7).tolist()
                                for sc, f in zip(part.playback_scenarios, run.frames)}
    return out


def write(goldens: dict, path: Path = GOLDENS_FILE) -> None:
    """Save goldens (sorted keys, one row a line is not needed: stable JSON)."""
    path.write_text(json.dumps(goldens, indent=1, sort_keys=True) + "\n", encoding="utf-8")


def differences(golden: dict, now: dict) -> list[str]:
    """Readable lines for every drift between two goldens; empty when none."""
    lines = []
    for part in sorted(set(golden) | set(now)):
        g, n = golden.get(part, {}), now.get(part, {})
        for name in sorted(set(g) | set(n)):
            if name not in g or name not in n:
                lines.append(f"{part}/{name}: {'new' if name in n else 'gone'} scenario")
                continue
            a, b = np.array(g[name]), np.array(n[name])
            if a.shape != b.shape:
                lines.append(f"{part}/{name}: {a.shape[0]} samples in the goldens, {b.shape[0]} now")
                continue
            for row in np.flatnonzero((np.abs(a - b) > DRIFT).any(axis=1)):
                lines.append(f"{part}/{name} sample {row}: golden {a[row].tolist()} now {b[row].tolist()}")
    return lines
