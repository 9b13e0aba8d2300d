"""Shared fixtures: the default assignment, the toolchain, grading helpers, and the
--update-goldens switch that rewrites the corpus's expected results."""

from __future__ import annotations

import io
import json
import sys
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from grader.build import Toolchain  # noqa: E402
from grader.cli import main  # noqa: E402
from grader.pipeline import grade_submission  # noqa: E402
from grader.reporters.json_report import to_dict  # noqa: E402
from grader.rubric import load_assignment  # noqa: E402
from grader.sandbox import open_sandbox  # noqa: E402

PROJECT = Path(__file__).parent.parent


def pytest_addoption(parser):
    parser.addoption("--update-goldens", action="store_true", help="rewrite tests/corpus/*.expected.json")


@pytest.fixture(scope="session")
def update_goldens(request) -> bool:
    return request.config.getoption("--update-goldens")


@pytest.fixture(scope="session")
def assignment():
    return load_assignment()


@pytest.fixture(scope="session")
def toolchain():
    return Toolchain()


@pytest.fixture(scope="session")
def sandbox():
    """bubblewrap; fails loudly (SandboxUnavailable) where it cannot run."""
    return open_sandbox(allow_rlimits_only=False)


@pytest.fixture(scope="session")
def grade_json(assignment, toolchain, sandbox):
    """Grade source text (or bytes) and return the contract's JSON dict."""

    def grade(source: str | bytes, lang: str = "en") -> dict:
        data = source.encode("utf-8") if isinstance(source, str) else source
        report = grade_submission(data, assignment=assignment, toolchain=toolchain, sandbox=sandbox, lang=lang)
        return to_dict(report, lang)

    return grade


@dataclass(frozen=True)
class CliResult:
    stdout: str
    stderr: str
    status: int

    def json(self) -> dict:
        return json.loads(self.stdout)


def kfgrade(*args: str) -> CliResult:
    """Run the CLI in-process; capture stdout, stderr and the exit status."""
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        status = main([str(a) for a in args])
    return CliResult(out.getvalue(), err.getvalue(), status)


@pytest.fixture(scope="session")
def class_of_200(tmp_path_factory):
    """A made-up class of 200 (moodle_class.make_class) and its worksheet, batch-graded once:
    (folder, participant id -> corpus entry, the batch's CliResult)."""
    from moodle_class import make_class, make_worksheet

    folder = tmp_path_factory.mktemp("class200")
    given = make_class(folder / "download.zip", 200)
    make_worksheet(folder / "worksheet.csv", list(given))
    result = kfgrade("batch", folder / "download.zip", "--out", folder / "out", "--worksheet",
                     folder / "worksheet.csv", "--formats", "gradescope,prairielearn", "--jobs", "2")
    assert result.status == 0, result.stderr
    return folder, given, result
