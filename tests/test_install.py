"""The jail server's install (ci/install-jail-server.sh), as the guide gives it: a venv of
the system's Python, no test tools, kfgrade on PATH, the shared cache built; then a
prisoner (a uid that is not root, an empty HOME, the jail's hard limits) grades with it
(a venv made with a Python under /root, as ci/setup.sh once did, is
unusable to the prisoner: the check on the venv's Python and the prisoner's run fail)."""

from __future__ import annotations

import json
import subprocess

import pytest

from conftest import PROJECT
from own_processes import own_folder


@pytest.mark.slow
def test_the_jail_server_install_gives_a_kfgrade_a_prisoner_can_run():
    with own_folder("kfgrade-test-install-") as prefix:
        bin_dir = prefix / "bin"
        bin_dir.mkdir()
        done = subprocess.run([str(PROJECT / "ci" / "install-jail-server.sh")], capture_output=True, text=True,
                              env={"PATH": "/usr/sbin:/usr/bin:/sbin:/bin", "KFGRADE_PREFIX": str(prefix),
                                   "KFGRADE_BIN_DIR": str(bin_dir), "HOME": "/root"}, timeout=1200)
        assert done.returncode == 0, done.stdout + done.stderr
        installed = subprocess.run([str(prefix / "venv" / "bin" / "pip"), "list", "--format=json"],
                                   capture_output=True, text=True, check=True)
        names = {p["name"].lower() for p in json.loads(installed.stdout)}
        assert "kfgrade" in names and not names & {"pytest", "playwright", "scipy"}, names
        assert (prefix / "venv" / "bin" / "python").resolve().is_relative_to("/usr")
        with own_folder("kfgrade-test-prisoner-") as home:
            source = home / "keyframe_sample.cpp"
            source.write_bytes((PROJECT / "student_template" / "keyframe_sample.cpp").read_bytes())
            source.chmod(0o644)
            subprocess.run(["chown", "-R", "63999:63999", str(home)], check=True)
            graded = subprocess.run(
                ["prlimit", "--fsize=67108864", "--nproc=500", f"--as={2000 << 20}", "--", "setpriv",
                 "--reuid=63999", "--regid=63999", "--clear-groups", "--no-new-privs", "--", "env", "-i",
                 f"HOME={home}", "TMPDIR=/tmp", f"PATH={bin_dir}:/usr/bin:/bin", "kfgrade", "grade", str(source),
                 "--format", "json"], capture_output=True, text=True, timeout=300)
            assert graded.returncode == 0, graded.stderr
            result = json.loads(graded.stdout)
            assert result["status"] == "graded" and result["score"] == 0 and result["sandbox"] == "bubblewrap"
            assert not (home / ".cache" / "kfgrade").exists(), "the installed cache was used, nothing rebuilt"
        bundle = prefix / "bundle"
        assert subprocess.run([str(bin_dir / "kfgrade"), "vpl-bundle", "--out", str(bundle)], capture_output=True,
                              env={"PATH": "/usr/bin:/bin", "HOME": "/root"}).returncode == 0
        guide = (bundle / "GUIDE.md").read_text()
        assert "<kfgrade repository>" not in guide and f"{PROJECT}/ci/install-jail-server.sh" not in guide
        assert "ci/install-jail-server.sh" in guide and "| 2 | 30 s |" in guide
        checked = subprocess.run(["sh", str(bundle / "check_evaluation.sh")], capture_output=True, text=True,
                                 env={"PATH": "/usr/sbin:/usr/bin:/sbin:/bin", "KFGRADE_BIN_DIR": str(bin_dir),
                                      # not this machine's jail, which another test may be running
                                      "VPL_JAIL_CONF": str(prefix / "no-jail-here.conf")},
                                 timeout=300)
        assert checked.returncode == 0, checked.stdout + checked.stderr
        assert checked.stdout.rstrip().endswith("Grade :=>>0"), checked.stdout
