"""Running a VPL bundle the way Moodle VPL and its jail do, and reading the output
the way Moodle does (mod_vpl's vpl_submission.class.php, re-implemented here).

The jail: one fresh folder with the submitted files, the activity's execution
files and a vpl_environment.sh; the action's script runs; the execution files not
kept are deleted; vpl_execution runs if the script left one; its stdout is what
Moodle parses.
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from conftest import PROJECT
from moodle_vpl_parser import MoodleReading, read_like_moodle

NOT_EXECUTION_FILES = {"GUIDE.md", "GUIDE.ja.md", "requested"}


@dataclass(frozen=True)
class VplRun:
    """What Moodle gets from one evaluation, read with mod_vpl's own rules (moodle_vpl_parser.py)."""

    compilation: str
    execution: str | None  # None: the script left no vpl_execution

    def reading(self, older: bool = False) -> MoodleReading:
        """How a Moodle site reads the output (``older``: its parser before ccb4e484)."""
        return read_like_moodle(self.execution or "", older)

    @property
    def grade(self) -> str:
        """The proposed grade: the text after the last line starting with 'Grade :=>>'."""
        return self.reading().grade

    @property
    def comments(self) -> str:
        """The proposed comments: 'Comment :=>>' lines and the lines inside <|-- ... --|> blocks."""
        return self.reading().comments

    @property
    def titles(self) -> list[str]:
        """Comment lines shown as titles."""
        return self.reading().shown.titles

    @property
    def preformatted(self) -> list[str]:
        """Comment lines shown preformatted."""
        return self.reading().shown.preformatted


def run_like_vpl(bundle: Path, submitted: dict[str, bytes], *, action: str = "evaluate", grade_max: float = 10,
                 grade_min: float = 0, lang: str = "en", max_time: float = 240, keep: tuple[str, ...] = (),
                 folder: Path | None = None) -> VplRun:
    """One VPL action (evaluate, run) of ``submitted`` with the activity ``bundle``, in
    ``folder`` if given (an empty folder, removed afterwards)."""
    folder = folder or Path(tempfile.mkdtemp(prefix="vpl-jail-", dir="/tmp"))
    os.chmod(folder, 0o755)
    try:
        execution_files = [p for p in bundle.iterdir() if p.name not in NOT_EXECUTION_FILES]
        for p in execution_files:
            shutil.copy(p, folder / p.name)
        for name, data in submitted.items():
            (folder / name).write_bytes(data)
        names = "\n".join(submitted)
        env_lines = {"VPL_SUBFILES": names, "VPL_GRADEMIN": grade_min, "VPL_GRADEMAX": grade_max, "VPL_LANG": lang,
                     "VPL_MAXTIME": max_time, "VPL_MAXMEMORY": 2 << 30, "VPL_COMPILATIONFAILED": "Compilation failed"}
        for i, name in enumerate(submitted):
            env_lines[f"VPL_SUBFILE{i}"] = name
        (folder / "vpl_environment.sh").write_text(
            "#!/bin/bash\n" + "".join(f"export {k}={shlex.quote(str(v))}\n" for k, v in env_lines.items()))
        env = {"PATH": f"{PROJECT / '.venv' / 'bin'}:/usr/local/bin:/usr/bin:/bin", "HOME": str(folder),
               "LANG": "C.UTF-8"}
        script = f"vpl_{action}.sh"
        compiled = subprocess.run(["bash", script], cwd=folder, env=env, capture_output=True, timeout=600)
        for p in execution_files:  # VPL removes the execution files not to keep before running
            if p.name not in keep:
                (folder / p.name).unlink(missing_ok=True)
        program = folder / ("vpl_execution" if action == "evaluate" else "vpl_wexecution")
        if not program.exists():
            return VplRun(compiled.stdout.decode(errors="replace"), None)
        if action != "evaluate":
            return VplRun(compiled.stdout.decode(errors="replace"), "")
        executed = subprocess.run([str(program)], cwd=folder, env=env, capture_output=True, timeout=60)
        return VplRun(compiled.stdout.decode(errors="replace"), executed.stdout.decode(errors="replace"))
    finally:
        shutil.rmtree(folder, ignore_errors=True)
