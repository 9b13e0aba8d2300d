"""The real vpl-jail-system in chroot mode (USE_NAMESPACE=false; tests/real_vpl_jail.py):
the kernel refuses user namespaces to a chrooted process whatever the sysctls say, so
bubblewrap cannot run in its tasks. The check GUIDE.md asks for (evaluate the file students
start from, in the activity) then shows, in the student's language, that kfgrade refused,
with the teacher's action: the jail's USE_NAMESPACE setting, not a sysctl that cannot help;
and check_evaluation.sh on the host names the setting too.

Broken copy tried: without vpl.evaluate.no_sandbox_cause, the student reads bubblewrap's
"On e.g. debian this can be enabled with 'sysctl kernel.unprivileged_userns_clone=1'"."""

from __future__ import annotations

import subprocess

import pytest

from conftest import kfgrade
from moodle_vpl_parser import read_like_moodle
from real_vpl_jail import CONFIG, evaluate, running_jail


@pytest.fixture(scope="module")
def bundle(tmp_path_factory):
    out = tmp_path_factory.mktemp("report-bundle")
    assert kfgrade("vpl-bundle", "--out", out, "--assignment", "report").status == 0
    return out


@pytest.fixture(scope="module")
def chroot_jail(tmp_path_factory):
    with running_jail(tmp_path_factory.mktemp("jail-log") / "jail.log", use_namespace=False) as server:
        yield server


@pytest.mark.slow
def test_in_chroot_mode_the_student_reads_the_jail_setting_to_change(chroot_jail, bundle):
    template = (bundle / "requested" / "keyframe_sample.cpp").read_bytes()
    for lang, words, pane in (("en_US.UTF-8", "set USE_NAMESPACE=true in /etc/vpl/vpl-jail-system.conf",
                               "did not grade"),
                              ("ja_JP.UTF-8", "/etc/vpl/vpl-jail-system.conf で USE_NAMESPACE=true", "採点していません")):
        result = evaluate(chroot_jail, bundle, {"keyframe_sample.cpp": template}, max_time=60, lang=lang)
        reading = read_like_moodle(result.execution)
        assert reading.grade == "", result.execution
        assert any(words in t for t in reading.shown.titles), (result.execution, chroot_jail.said())
        assert "sysctl" not in result.execution and "bwrap:" not in result.execution
        assert pane in result.compilation, result.compilation


@pytest.mark.slow
def test_the_host_check_names_the_setting_of_a_chroot_mode_jail(chroot_jail, bundle):
    assert "USE_NAMESPACE=false" in CONFIG.read_text()
    done = subprocess.run(["sh", str(bundle / "check_evaluation.sh")], capture_output=True, text=True, timeout=300)
    assert done.returncode == 1, done.stdout[-2000:]
    assert "runs its tasks in chroot mode" in done.stdout and "USE_NAMESPACE=[false], not true" in done.stdout, \
        done.stdout[-2000:]
