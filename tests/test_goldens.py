"""CI regression of the reference answers: `kfgrade reference --check`."""

from __future__ import annotations

import json

import pytest

from conftest import kfgrade
from grader import goldens


@pytest.mark.slow
def test_reference_matches_its_committed_goldens():
    result = kfgrade("reference", "--check")
    assert result.status == 0, result.stdout + result.stderr
    assert "matches its goldens" in result.stdout


def test_drift_is_reported_readably():
    golden = json.loads(goldens.GOLDENS_FILE.read_text(encoding="utf-8"))
    drifted = json.loads(json.dumps(golden))
    drifted["hermite"]["nonuniform_times"][3][1] += 1e-3
    del drifted["slerp"]["half_turn"]
    lines = goldens.differences(golden, drifted)
    assert any(line.startswith("hermite/nonuniform_times sample 3: golden [") for line in lines)
    assert "slerp/half_turn: gone scenario" in lines
    assert goldens.differences(golden, golden) == []


def test_goldens_cover_every_public_scenario(assignment):
    golden = json.loads(goldens.GOLDENS_FILE.read_text(encoding="utf-8"))
    for part in assignment.parts:
        public = [s.name for s in part.function_scenarios + part.playback_scenarios if getattr(s, "public", True)]
        assert sorted(golden.get(part.id, {})) == sorted(public), part.id
