"""The precompiled header (keyframe.h and GLM): taken wherever g++ can, harmless where not."""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

from conftest import PROJECT

TEMPLATE = (PROJECT / "student_template" / "keyframe_sample.cpp").read_text(encoding="utf-8")
USED = re.compile(r"^! .*keyframe\.h\.gch$", re.M)


def build(toolchain, sandbox, _tmp_path, text):
    with tempfile.TemporaryDirectory(prefix="kfgrade-test-") as tmp:  # as the pipeline's: passable by prisoners
        os.chmod(tmp, 0o711)
        folder = Path(tmp) / "build"
        folder.mkdir()
        return toolchain.build_submission(text, folder, sandbox, extra_flags=("-H",))


def test_a_submission_that_includes_keyframe_h_first_compiles_against_the_precompiled_header(
        toolchain, sandbox, tmp_path):
    built = build(toolchain, sandbox, tmp_path, TEMPLATE)
    assert built.ok, built.diagnostics
    assert USED.search(built.diagnostics), built.diagnostics[:2000]
    assert str(toolchain.cache_dir) not in built.diagnostics, "the student sees no grader paths"


def test_a_submission_that_includes_something_else_first_compiles_the_usual_way(toolchain, sandbox, tmp_path):
    built = build(toolchain, sandbox, tmp_path, "#include <cstdio>\n" + TEMPLATE)
    assert built.ok, built.diagnostics
    assert not USED.search(built.diagnostics)
    assert re.search(r"^\. .*keyframe\.h$", built.diagnostics, re.M), "keyframe.h itself is read"


def test_a_macro_that_changes_keyframe_h_is_honoured(toolchain, sandbox, tmp_path):
    # GLM_FORCE_... before keyframe.h makes GLM's headers differ from the precompiled ones:
    # g++ must read the headers again rather than take the .gch
    text = "#define GLM_FORCE_PURE\n" + TEMPLATE
    built = build(toolchain, sandbox, tmp_path, text)
    assert built.ok, built.diagnostics
    assert not USED.search(built.diagnostics)
