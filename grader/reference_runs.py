"""The reference's samples (and its mutants') for an assignment's scenarios.

Run from the cached reference binary; the sample files are cached too, keyed by
the binary and the scenario input, so a class of submissions runs them once.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from .build import BuildError, Toolchain
from .catalogue import failure_text
from .rubric import FUNCTION_PARTS, Assignment, PartRubric
from .run import PartRun, RunStatus, function_input, parse_function_samples, run_functions, run_playbacks, trusted_runner


class ReferenceRuns:
    """Runs (or recalls) the reference for every part."""

    def __init__(self, toolchain: Toolchain, workdir: Path):
        self.toolchain = toolchain
        self.workdir = workdir

    def run_all(self, assignment: Assignment) -> dict[str, PartRun]:
        """Part id -> the reference's run, with every mutant's samples."""
        binary = self.toolchain.reference_binary()
        self.workdir.mkdir(parents=True, exist_ok=True)
        return {part.id: self.run_part(binary, part) for part in assignment.parts if part.id in FUNCTION_PARTS}

    def run_part(self, binary: Path, part: PartRubric) -> PartRun:
        """One part's reference run (playback: the reference program's frames)."""
        if part.id not in FUNCTION_PARTS:
            return run_playbacks(binary, part.playback_scenarios, self._folder(part.id), trusted_runner)
        text = function_input(part.function_scenarios)
        key = hashlib.sha256(str(binary).encode() + part.id.encode() + text.encode()).hexdigest()[:24]
        cached = binary.parent / "samples" / f"{part.id}-{key}.out"
        if cached.is_file():
            samples = parse_function_samples(cached.read_text(), part.id, part.function_scenarios)
            return PartRun(RunStatus.OK, samples=samples)
        run = run_functions(binary, part.id, part.function_scenarios, self._folder(part.id), trusted_runner,
                            all_variants=True)
        if run.status is not RunStatus.OK:
            raise BuildError(f"the reference failed on part {part.id}: {failure_text(run.detail, 'en')}")
        try:
            cached.parent.mkdir(exist_ok=True)
            tmp = cached.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(run.sample_text)
            os.replace(tmp, cached)
        except OSError:
            pass  # the installed cache is read-only to this user: run again next time (milliseconds)
        return run

    def _folder(self, name: str) -> Path:
        folder = self.workdir / name
        folder.mkdir(parents=True, exist_ok=True)
        return folder
