"""The load script, bounded: more clients at once than the queue holds."""

from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import PROJECT


@pytest.mark.slow
def test_under_load_every_accepted_job_is_done_once_and_full_queues_say_retry():
    run = subprocess.run([sys.executable, str(PROJECT / "bench" / "load.py"), "--count", "12", "--queue-limit", "3"],
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "every accepted job done exactly once" in run.stdout
    refused = int(run.stdout.split("refused with 429 and retried: ")[1].split()[0])
    assert refused > 0, "the queue limit was never reached: the load proved nothing about 429"
    assert "'done': 12" in run.stdout
