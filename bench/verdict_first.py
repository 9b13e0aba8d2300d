"""The verdict first, the pictures after: this tree against an earlier revision, side by side
on one machine in one run (each version in a virtual environment of its own, from its own
ci/constraints.txt, with the same 3D view bundle), rounds alternating between them.

    .venv/bin/python bench/verdict_first.py --rev 8fd705a [--runs 5] [--count 40] [--rounds 2] [--class-size 40]

1. `kfgrade grade --format json` and `--format html` of the model answer and of a file with
   a slerp and a Hermite mistake: medians, and html / json for each version.
2. The service under bench/load.py's load (each version's own load.py: COUNT students at
   once, 2 workers): gradings a minute and the median wait (submit to done), and the ratios;
   and this tree's again with every report opened as the student page opens it.
3. The batch with two jobs (`kfgrade batch --jobs 2`) of a class of CLASS_SIZE corpus files:
   submissions a minute, and how many feedback files carry pictures.
4. Memory: the peak resident size of `kfgrade grade --format html` of the mistakes file, and
   of a grading process of the service after a dozen gradings whose reports were opened.

Prints the figures and, last, the issue's targets met or not (exit 1 if one is not).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT / "tests"))

from cpp_source import replace_functions  # noqa: E402
from moodle_class import make_class  # noqa: E402

MISTAKES = ("slerp_long_path", "hermite_swapped_basis")
TOKEN = "bench-verdict-first"


def two_mistakes(folder: Path) -> Path:
    """The model answer with the slerp and the Hermite mistakes of the corpus."""
    reference = (PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8")
    patch = "\n".join((PROJECT / "tests" / "corpus" / f"{name}.cpp").read_text(encoding="utf-8") for name in MISTAKES)
    path = folder / "two_mistakes" / "keyframe_sample.cpp"
    path.parent.mkdir()
    path.write_text(replace_functions(reference, patch), encoding="utf-8")
    return path


class Version:
    """A version of kfgrade: its code and the Python that runs it."""

    def __init__(self, name: str, code: Path, python: Path):
        self.name, self.code, self.python = name, code, python


class Timed(subprocess.Popen):
    """A Popen that keeps its child's peak resident size (wait4's ru_maxrss)."""

    def _try_wait(self, wait_flags):
        pid, status, usage = os.wait4(self.pid, wait_flags)
        if pid:
            self.peak_kib = usage.ru_maxrss
        return pid, status


def earlier_version(rev: str, tmp: Path) -> Version:
    """The earlier revision in a worktree, with a virtual environment of its own."""
    code = tmp / "earlier"
    subprocess.run(["git", "-C", str(PROJECT), "worktree", "add", "--detach", "-q", str(code), rev], check=True)
    bundle = PROJECT / "viewer" / "dist"
    if bundle.is_dir():  # built at set-up, not in the repository: the same 3D view for both
        shutil.copytree(bundle, code / "viewer" / "dist")
    venv = tmp / "venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", str(venv)], check=True)
    print(f"installing {rev}'s dependencies into a virtual environment of its own ...", flush=True)
    subprocess.run([str(venv / "bin" / "pip"), "install", "-q", "-c", str(code / "ci" / "constraints.txt"),
                    "-e", str(code), "pytest", "httpx"], check=True)
    return Version(f"{rev}", code, venv / "bin" / "python")


def grade_times(versions: list[Version], files: dict[str, Path], runs: int) -> dict:
    """(version, file, format) -> (median seconds, median peak KiB), runs alternating."""
    times: dict[tuple, list[tuple[float, int]]] = {}
    for v in versions:  # warm each version's caches
        for path in files.values():
            _timed(v, ["grade", str(path), "--format", "html"])
    for i in range(runs):
        for v in (versions if i % 2 == 0 else versions[::-1]):
            for label, path in files.items():
                for fmt in ("json", "html") if i % 2 == 0 else ("html", "json"):
                    times.setdefault((v.name, label, fmt), []).append(_timed(v, ["grade", str(path), "--format", fmt]))
    return {key: (statistics.median(s for s, _ in values), statistics.median(k for _, k in values))
            for key, values in times.items()}


def _timed(v: Version, argv: list[str]) -> tuple[float, int]:
    env = dict(os.environ, PYTHONPATH=str(v.code))
    start = time.monotonic()
    process = Timed([str(v.python), "-m", "grader", *argv], cwd=v.code, env=env, stdout=subprocess.DEVNULL,
                    stderr=subprocess.PIPE)
    _, err = process.communicate()
    elapsed = time.monotonic() - start
    if process.returncode != 0:
        raise SystemExit(f"{v.name}: kfgrade {' '.join(argv)} failed: {err.decode(errors='replace')[-800:]}")
    return elapsed, getattr(process, "peak_kib", 0)


def load_figures(versions: list[Version], count: int, rounds: int) -> dict[str, tuple[list[float], list[float]]]:
    """Each version's own bench/load.py, alternating: (gradings a minute, median waits) a round;
    and this tree's with every report opened as the student page does (``+ reports opened``:
    the earlier version's pages were drawn with the grading, so opening them costs it nothing)."""
    runs = [(v.name, v, ()) for v in versions] + [(f"{versions[-1].name} + reports opened", versions[-1],
                                                   ("--open-reports",))]
    figures: dict[str, tuple[list[float], list[float]]] = {name: ([], []) for name, _, _ in runs}
    for i in range(rounds):
        for name, v, extra in (runs if i % 2 == 0 else runs[::-1]):
            env = dict(os.environ, PYTHONPATH=str(v.code))
            done = subprocess.run([str(v.python), "bench/load.py", "--count", str(count), *extra], cwd=v.code,
                                  env=env, capture_output=True, text=True, timeout=1800)
            throughput = re.search(r"throughput ([\d.]+) a minute", done.stdout)
            median = re.search(r"median ([\d.]+) s", done.stdout)
            if done.returncode != 0 or not throughput or not median:
                raise SystemExit(f"{v.name}: bench/load.py failed:\n{done.stdout[-1500:]}{done.stderr[-1500:]}")
            figures[name][0].append(float(throughput[1]))
            figures[name][1].append(float(median[1]))
    return figures


def batch_figures(versions: list[Version], size: int, rounds: int, tmp: Path) -> dict[str, tuple[list[float], int]]:
    """`kfgrade batch --jobs 2` of one class by each version, alternating: (submissions a minute
    a round, feedback files with pictures in the last round)."""
    zip_path = tmp / "class.zip"
    make_class(zip_path, size, awkward=False)
    figures: dict[str, tuple[list[float], int]] = {v.name: ([], 0) for v in versions}
    for i in range(rounds):
        for v in (versions if i % 2 == 0 else versions[::-1]):
            out = tmp / f"batch-{v.name.replace(' ', '-')}-{i}"
            seconds, _ = _timed(v, ["batch", str(zip_path), "--out", str(out), "--jobs", "2"])
            figures[v.name] = (figures[v.name][0] + [size / seconds * 60], _with_pictures(out))
    return figures


def _with_pictures(out: Path) -> int:
    """The feedback files that carry a picture (a chart, a method strip or a filmstrip)."""
    count = 0
    for path in out.rglob("*.zip"):
        with zipfile.ZipFile(path) as z:
            for name in z.namelist():
                if name.endswith(".html"):
                    page = z.read(name).decode("utf-8", "replace")
                    count += '<figure' in page or 'class="film"' in page
    return count


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def service_memory(v: Version, tmp: Path, files: list[bytes]) -> tuple[int, int]:
    """(the largest peak resident KiB of a grading process, the server's own) after a dozen
    gradings whose reports were opened (their pictures drawn), the server still up."""
    import httpx

    port, data = free_port(), tmp / f"memory-{v.name.replace(' ', '-')}"
    env = dict(os.environ, PYTHONPATH=str(v.code), KFGRADE_INSTRUCTOR_TOKEN=TOKEN)
    server = subprocess.Popen([str(v.python), "-m", "grader", "serve", "--port", str(port), "--data", str(data),
                               "--jobs", "2", "--rate-per-minute", "0"], cwd=v.code, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    url = f"http://127.0.0.1:{port}"
    try:
        for _ in range(600):
            try:
                if httpx.get(url + "/api/health", timeout=2).status_code == 200:
                    break
            except httpx.TransportError:
                time.sleep(0.2)
        with httpx.Client(timeout=30) as http:
            for n in range(12):
                job = http.post(url + "/api/submissions", files={"file": ("keyframe_sample.cpp", files[n % len(files)])})
                job_id = job.json()["id"]
                while http.get(f"{url}/api/submissions/{job_id}").json()["state"] != "done":
                    time.sleep(0.1)
                for _ in range(100):  # opened until whole (a page whose pictures are coming reloads itself)
                    if 'http-equiv="refresh"' not in http.get(f"{url}/api/submissions/{job_id}/report").text:
                        break
                    time.sleep(0.1)
        children = [int(p.name) for p in Path("/proc").iterdir() if p.name.isdigit() and _parent(p) == server.pid]
        return max((_hwm(pid) for pid in children), default=0), _hwm(server.pid)
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=60)


def _parent(proc: Path) -> int:
    try:
        return int(proc.joinpath("stat").read_text().rsplit(")", 1)[1].split()[1])
    except (OSError, IndexError, ValueError):
        return -1


def _hwm(pid: int) -> int:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    except OSError:
        pass
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rev", required=True, help="the earlier revision to compare with")
    parser.add_argument("--runs", type=int, default=5, help="gradings of each file, format and version")
    parser.add_argument("--count", type=int, default=40, help="students at once in each load round")
    parser.add_argument("--rounds", type=int, default=2, help="load rounds and batch rounds of each version")
    parser.add_argument("--class-size", type=int, default=40)
    parser.add_argument("--only-grade", action="store_true", help="part 1 alone (the gradings), its targets")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="kfgrade-verdict-first-") as name:
        tmp = Path(name)
        try:
            earlier = earlier_version(args.rev, tmp)
            this = Version("this tree", PROJECT, PROJECT / ".venv" / "bin" / "python")
            versions = [earlier, this]
            files = {"model answer": PROJECT / "reference" / "keyframe_sample.cpp", "two mistakes": two_mistakes(tmp)}
            grades = grade_times(versions, files, args.runs)
            print(f"\n1. kfgrade grade, medians of {args.runs}, alternating (seconds; peak resident MiB)")
            ratios = {}
            for v in versions:
                for label in files:
                    (js, jk), (hs, hk) = grades[(v.name, label, "json")], grades[(v.name, label, "html")]
                    ratios[(v.name, label)] = hs / js
                    print(f"   {v.name:12s} {label:13s} json {js:5.2f} s ({jk / 1024:5.1f})  html {hs:5.2f} s "
                          f"({hk / 1024:5.1f})  html/json {hs / js:5.2f}")
            if args.only_grade:
                return _report([("html / json at most 1.25 (model answer)", ratios[(this.name, "model answer")] <= 1.25),
                                ("html / json at most 1.25 (two mistakes)", ratios[(this.name, "two mistakes")] <= 1.25)])
            load = load_figures(versions, args.count, args.rounds)
            print(f"\n2. the service under bench/load.py --count {args.count} (2 workers), {args.rounds} rounds each")
            for name, (rate, wait) in load.items():
                print(f"   {name:30s} {statistics.median(rate):6.1f} gradings a minute  median wait "
                      f"{statistics.median(wait):5.1f} s   (rounds: {', '.join(f'{r:.0f}' for r in rate)} a minute)")
            rate_ratio = statistics.median(load[this.name][0]) / statistics.median(load[earlier.name][0])
            wait_ratio = statistics.median(load[this.name][1]) / statistics.median(load[earlier.name][1])
            print(f"   this tree / {args.rev}: gradings a minute {rate_ratio:.2f}x, median wait {wait_ratio:.2f}x")
            opened = f"{this.name} + reports opened"
            print(f"   with every report opened: gradings a minute "
                  f"{statistics.median(load[opened][0]) / statistics.median(load[earlier.name][0]):.2f}x, median wait "
                  f"{statistics.median(load[opened][1]) / statistics.median(load[earlier.name][1]):.2f}x")
            batch = batch_figures(versions, args.class_size, args.rounds, tmp)
            print(f"\n3. kfgrade batch --jobs 2 of {args.class_size} submissions, {args.rounds} rounds each")
            for v in versions:
                rate, pictured = batch[v.name]
                print(f"   {v.name:12s} {statistics.median(rate):6.1f} submissions a minute   "
                      f"{pictured} feedback files with pictures")
            batch_ratio = statistics.median(batch[this.name][0]) / statistics.median(batch[earlier.name][0])
            print(f"   this tree / {args.rev}: {batch_ratio:.2f}x")
            sources = [files["model answer"].read_bytes(), files["two mistakes"].read_bytes()]
            print("\n4. memory (peak resident MiB)")
            for v in versions:
                child, server = service_memory(v, tmp, sources)
                _, html_peak = grades[(v.name, "two mistakes", "html")]
                print(f"   {v.name:12s} grade --format html {html_peak / 1024:6.1f}   service: a grading process "
                      f"{child / 1024:6.1f}, the server {server / 1024:6.1f}")
        finally:
            subprocess.run(["git", "-C", str(PROJECT), "worktree", "remove", "--force", str(tmp / "earlier")],
                           check=False, capture_output=True)
    targets = [("html / json at most 1.25 (model answer)", ratios[(this.name, "model answer")] <= 1.25),
               ("html / json at most 1.25 (two mistakes)", ratios[(this.name, "two mistakes")] <= 1.25),
               ("service: at least 1.6x the gradings a minute", rate_ratio >= 1.6),
               ("service: the median wait at least a third shorter", wait_ratio <= 2 / 3),
               ("batch: at least 1.5x the submissions a minute", batch_ratio >= 1.5),
               ("batch: as many feedback files carry pictures as before",
                batch[this.name][1] >= batch[earlier.name][1] > 0)]
    return _report(targets)


def _report(targets: list[tuple[str, bool]]) -> int:
    print("\ntargets:")
    for label, met in targets:
        print(f"   {'met    ' if met else 'NOT MET'} {label}")
    return 0 if all(met for _, met in targets) else 1


if __name__ == "__main__":
    raise SystemExit(main())
