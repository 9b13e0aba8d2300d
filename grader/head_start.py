"""A submission's compile and link, begun at once: `kfgrade grade` starts g++ before it
imports the rest of the grader (numpy, the scenarios, the reporters), so that Python
loads while the compiler works. The pipeline makes one itself when given none.

Only light modules may be imported here: this runs before the heavy ones are loaded."""

from __future__ import annotations

import tempfile
from concurrent.futures import ThreadPoolExecutor, wait
from pathlib import Path

from .build import CompileResult, Toolchain, passable_by_all
from .grading_folders import GRADING_PREFIX, LockedFolder
from .ingest import Refusal, Submission, decode_source
from .limits import COMPILE_LIMITS
from .sandbox import Limits, Sandbox
from .timings import Timings


def grading_parent(sandbox: Sandbox) -> str:
    """Where a grading's folder is made: the temporary folder, unless prisoner uids cannot
    pass through it (a private TMPDIR of root's), where bubblewrap, started as the prisoner,
    could not reach the build folder; then /tmp, which every uid passes."""
    parent = tempfile.gettempdir()
    return "/tmp" if sandbox.uses_other_uid and not passable_by_all(Path(parent)) else parent


class HeadStart:
    """The decoded submission, its grading folder, and its build under way (none if refused)."""

    def __init__(self, data: bytes, *, toolchain: Toolchain, sandbox: Sandbox, size: int | None = None,
                 limits: Limits = COMPILE_LIMITS, timings: Timings | None = None):
        self.timings = timings or Timings()
        with self.timings.span("ingest"):
            self.decoded: Submission | Refusal = decode_source(data, size)
        # 0711: prisoner uids pass through to their own folders, no further
        self._folder = LockedFolder(GRADING_PREFIX, grading_parent(sandbox), mode=0o711)
        self.workdir = Path(self._folder.name)
        self._pool = ThreadPoolExecutor(max_workers=1)
        self._build = None
        if not isinstance(self.decoded, Refusal):
            folder = self.workdir / "build"
            folder.mkdir()
            self._build = self._pool.submit(toolchain.build_submission, self.decoded.text, folder, sandbox, limits,
                                            self.timings)

    @property
    def refused(self) -> Refusal | None:
        """Why the file is not graded at all, if it is not."""
        return self.decoded if isinstance(self.decoded, Refusal) else None

    def built(self) -> CompileResult:
        """The compile and link (waits for them; raises the grader's own BuildError)."""
        return self._build.result()

    def close(self) -> None:
        """Wait for the build, then remove the grading folder."""
        if self._build is not None:
            wait([self._build])
        self._pool.shutdown()
        self._folder.cleanup()

    def __enter__(self) -> "HeadStart":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
