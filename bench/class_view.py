"""The class view's cost beyond the grading, for a class of 200 (bench/performance.py's).

    .venv/bin/python bench/class_view.py [--count 200] [--runs 5] [--keep FOLDER]

Grades the class once (`kfgrade batch --jobs 2`), then measures, each as the median of
--runs, side by side:
1. the batch run again with nothing left to grade: the intake and every output
   (grades.csv, results/, reports/, feedback.zip, summary.html), Python's start included;
2. summary.html alone: the summary made from the stored results and written.
Both are printed against the 2 s target. --keep reuses (or leaves) the graded folder.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT / "tests"))
sys.path.insert(0, str(PROJECT))

from moodle_class import make_class  # noqa: E402

KFGRADE = str(PROJECT / ".venv" / "bin" / "kfgrade")
TARGET_S = 2.0


def summary_alone(folder: Path) -> float:
    """Make summary.html from the stored results, as the batch does, and write it."""
    from grader.batch.intake import group_submissions, read_input
    from grader.batch.store import ResultStore
    from grader.batch.summary import summarise
    from grader.shipped import template_dir

    download = read_input(folder / "class.zip")
    students, _ = group_submissions(download.files, download.budget)
    store = ResultStore(folder / "out" / "results.sqlite")
    results = store.results()
    store.close()
    template = (template_dir() / "keyframe_sample.cpp").read_text(encoding="utf-8")
    start = time.perf_counter()
    sources = {s.participant_id: s.source.decode("utf-8", "replace") for s in students if s.source}
    links = {r.participant_id: f"reports/{r.participant_id}.html" for r in results}
    page = summarise(results, sources, template, [], "ja", links).html()
    (folder / "out" / "summary-bench.html").write_text(page, encoding="utf-8")
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--keep", type=Path, default=None)
    args = parser.parse_args()
    folder = args.keep or Path(tempfile.mkdtemp(prefix="kfgrade-class-view-"))
    folder.mkdir(parents=True, exist_ok=True)
    batch = [KFGRADE, "batch", str(folder / "class.zip"), "--out", str(folder / "out"), "--jobs", "2", "--lang", "ja"]
    if not (folder / "class.zip").exists():
        make_class(folder / "class.zip", args.count, awkward=False)
    start = time.perf_counter()
    subprocess.run(batch, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    print(f"grading (or finding it stored) {args.count} submissions: {time.perf_counter() - start:.1f} s")
    reruns, alone = [], []
    for _ in range(args.runs):
        start = time.perf_counter()
        subprocess.run(batch, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        reruns.append(time.perf_counter() - start)
        alone.append(summary_alone(folder))
    rerun, page = statistics.median(reruns), statistics.median(alone)
    size = (folder / "out" / "summary.html").stat().st_size
    print(f"1. every output, nothing to grade   {rerun:6.2f} s  ({rerun / TARGET_S:.2f} of the 2 s target)")
    print(f"2. summary.html alone               {page:6.2f} s  ({page / TARGET_S:.2f} of the 2 s target; "
          f"{size / 1e6:.1f} MB)")
    print(f"folder: {folder}")


if __name__ == "__main__":
    main()
