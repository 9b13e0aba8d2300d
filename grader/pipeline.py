"""grade_submission: the one core call. ingest -> build -> run -> compare -> score -> Report."""

from __future__ import annotations

import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .build import BuildError, Toolchain
from .diagnose_functions import FunctionPartGrader
from .diagnose_playback import PlaybackPartGrader
from .ingest import Refusal, decode_source
from .model_mesh import load_model
from .reference_runs import ReferenceRuns
from .result import PartResult, Report, Status
from .rubric import FUNCTION_PARTS, Assignment, PartRubric
from .run import PartRun, run_functions, run_playbacks

PROGRAM_OUTPUT_BYTES = 4096


def empty_parts(assignment: Assignment) -> tuple[PartResult, ...]:
    """Every part at zero: the parts of a result that was not graded."""
    return tuple(PartResult(p.id, 0.0, p.max_score) for p in assignment.parts)


def grade_submission(data: bytes, *, assignment: Assignment, toolchain: Toolchain, file_name: str = "keyframe_sample.cpp",
                     lang: str = "en", jobs: int = 2) -> Report:
    """Grade one submitted file (its bytes, as submitted)."""
    decoded = decode_source(data)
    if isinstance(decoded, Refusal):
        reason = decoded.reason_ja if lang == "ja" else decoded.reason_en
        return Report(Status.REJECTED, empty_parts(assignment), file_name, reason=reason)
    try:
        with tempfile.TemporaryDirectory(prefix="kfgrade-") as tmp:
            return _grade_source(decoded.text, Path(tmp), assignment, toolchain, file_name, jobs)
    except BuildError as e:
        return Report(Status.INTERNAL_ERROR, empty_parts(assignment), file_name, reason=str(e))


def _grade_source(text: str, workdir: Path, assignment: Assignment, toolchain: Toolchain, file_name: str,
                  jobs: int) -> Report:
    references = ReferenceRuns(toolchain, workdir / "reference")
    with ThreadPoolExecutor(max_workers=max(2, jobs)) as pool:
        pool.submit(load_model)  # trimesh's import, while g++ works
        reference_future = pool.submit(references.run_all, assignment)
        build_dir = workdir / "build"
        build_dir.mkdir()
        built = toolchain.build_submission(text, build_dir)
        if not built.ok:
            reference_future.cancel()
            return Report(Status.COMPILE_ERROR, empty_parts(assignment), file_name, compiler_output=built.diagnostics)
        student_runs = dict(zip([p.id for p in assignment.parts],
                                pool.map(lambda p: _run_part(built.output, p, build_dir), assignment.parts)))
        reference = reference_future.result()
    parts = []
    for part in assignment.parts:
        if part.id in FUNCTION_PARTS:
            grader = FunctionPartGrader(part, student_runs[part.id], reference[part.id], assignment.tolerance)
        else:
            grader = PlaybackPartGrader(part, student_runs[part.id], assignment.tolerance)
        parts.append(grader.grade())
    output = b"".join(run.stdout + run.stderr for run in student_runs.values())[:PROGRAM_OUTPUT_BYTES]
    return Report(Status.GRADED, tuple(parts), file_name, program_output=output.decode("utf-8", "replace"))


def _run_part(binary: Path, part: PartRubric, build_dir: Path) -> PartRun:
    folder = build_dir / part.id  # each part its own files
    folder.mkdir()
    if part.id in FUNCTION_PARTS:
        return run_functions(binary, part.id, part.function_scenarios, folder)
    return run_playbacks(binary, part.playback_scenarios, folder)
