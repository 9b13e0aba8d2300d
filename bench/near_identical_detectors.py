"""The candidates for the class summary's near-identical check, measured side by side: what
each makes of copies and of solutions written apart (all on the template, which each is told
is shared code), and what a class costs it.

    .venv/bin/python bench/near_identical_detectors.py [--skip-slow]

Candidates: JPlag 4.3.0 (installed by ci/install-jplag.sh) with its C/C++ scanner ("cpp", as
kfgrade runs it: compared_text() first, minimum token match 12; and at 9 and 15) and with its
C++14 parser ("cpp2"); copydetect's winnowing (`.venv/bin/pip install copydetect==0.5.0`, not a
dependency of kfgrade: skipped when absent) at a few k-gram and window sizes; and the
hand-written comparison kfgrade had before (shingles of normalised tokens, Jaccard), read from
git at PREVIOUS. Printed for each:

- copies: the least similarity of the two renamed copies (tests/near_identical/*_renamed.cpp
  against what they copy): identifiers renamed, comments rewritten, statements moved a little;
- disguised: reference_disguised.cpp against the model answer (statements split, branches
  turned round): beyond "a little";
- apart: the most similarity between solutions written apart (the model answer and its copies
  against tests/corpus/correct_matrix_forms.cpp with two slerps of the corpus);
- margin: copies - apart (how far a threshold can sit from both);
- ja/1'000: whether a copy pair whose files hold a Japanese string literal and a digit
  separator is still found (at 0.8);
- class of 200 and 180 kB pair: wall seconds (CPU seconds) of a class of 200 corpus files, and
  of five files (a, b: the 180 kB copies, the model answer and 2,900 lines of one repeated line;
  c: the model answer; d: a solution written apart; e: the template), with the pairs it finds
  there at 0.8 (a-b alone is right).
"""

from __future__ import annotations

import argparse
import importlib.util
import itertools
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT / "tests"))
sys.path.insert(0, str(PROJECT))

from corpus_entries import corpus_entries  # noqa: E402
from cpp_source import replace_functions  # noqa: E402
from grader.batch import similarity  # noqa: E402

PREVIOUS = "83e2935"  # the last commit with the hand-written comparison
TEMPLATE = (PROJECT / "student_template" / "keyframe_sample.cpp").read_text(encoding="utf-8")
REFERENCE = (PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8")
FOUND = 0.8


def on_template(*patches: str) -> str:
    return replace_functions(TEMPLATE, "\n".join((PROJECT / "tests" / p).read_text(encoding="utf-8") for p in patches))


FILES = {
    "reference": REFERENCE,
    "renamed": on_template("near_identical/reference_renamed.cpp"),
    "disguised": on_template("near_identical/reference_disguised.cpp"),
    "apart": on_template("corpus/correct_matrix_forms.cpp", "corpus/correct_explog_slerp.cpp"),
    "apart_renamed": on_template("near_identical/matrix_forms_renamed.cpp"),
    "apart_hand": on_template("corpus/correct_matrix_forms.cpp", "corpus/correct_hand_conversion_slerp.cpp"),
}
OWN = '\nstatic const char* kTitle = "キーフレーム補間";\nstatic const long kFrames = 1\'000\'000;\n'
FILES["ja_a"], FILES["ja_b"] = FILES["reference"] + OWN, FILES["renamed"] + OWN
COPIES = [("reference", "renamed"), ("apart", "apart_renamed")]
DISGUISED = ("reference", "disguised")
APART = [(a, b) for a in ("reference", "renamed", "disguised") for b in ("apart", "apart_renamed", "apart_hand")]
LINE = 'static_assert(sizeof(float) == 4, "a float has 32 bits");\n'
BIG = REFERENCE + "\n" + LINE * ((180_000 - len(REFERENCE.encode())) // len(LINE) + 1)


def class_of_200() -> dict[str, str]:
    """The batch tests' class: corpus files (the model answer with a function or two
    changed), each with a line of its own."""
    entries = [e for e in corpus_entries() if not e.name.startswith("compile_")]
    return {f"s{i:03d}": entries[i % len(entries)].source() + f"\nstatic int own_{i}() {{ return {i}; }}\n"
            for i in range(200)}


def big_pair() -> dict[str, str]:
    return {"a": BIG, "b": BIG, "c": REFERENCE, "d": FILES["apart"], "e": TEMPLATE}


# Each candidate: files -> {frozenset((name, name)): similarity} for every pair.

def jplag(language: str, minimum: int, kfgrade_text: bool):
    java, folder = shutil.which("java"), similarity.installed_jplag()

    def run(files: dict[str, str]) -> dict[frozenset, float]:
        with tempfile.TemporaryDirectory() as work:
            work = Path(work)
            (work / "s").mkdir()
            (work / "b").mkdir()
            prepare = similarity.compared_text if kfgrade_text else (lambda t: t)
            (work / "b" / "keyframe_sample.cpp").write_text(prepare(TEMPLATE), encoding="utf-8")
            for name, text in files.items():
                (work / "s" / f"{name}.cpp").write_text(prepare(text), encoding="utf-8")
            out = subprocess.run([java, f"-Xmx{similarity.JAVA_HEAP}", "-cp", f"{folder}/*", "kfgrade.NearIdentical",
                                  language, str(work / "s"), str(work / "b"), str(minimum), "0"],
                                 capture_output=True, text=True, check=True).stdout
        found = {frozenset(pair): 0.0 for pair in itertools.combinations(files, 2)}
        for line in out.splitlines():
            fields = line.split("\t")
            if fields[0] == "pair":
                found[frozenset((fields[1][:-4], fields[2][:-4]))] = float(fields[3])
        return found
    return run if java and (folder / similarity.DRIVER_JAR).is_file() else None


def copydetect(k: int, window: int):
    if importlib.util.find_spec("copydetect") is None:
        return None

    def run(files: dict[str, str]) -> dict[frozenset, float]:
        import io

        import numpy as np
        from copydetect import CodeFingerprint, compare_files

        def fingerprint(text: str, boilerplate=None):
            return CodeFingerprint("keyframe_sample.cpp", k, window, boilerplate=boilerplate, language="cpp",
                                   fp=io.StringIO(text))
        boilerplate = np.unique(np.array(list(fingerprint(TEMPLATE).hashes)))
        prints = {name: fingerprint(text, boilerplate) for name, text in files.items()}
        found = {}
        for a, b in itertools.combinations(files, 2):
            _, (first, second), _ = compare_files(prints[a], prints[b])
            found[frozenset((a, b))] = (first + second) / 2
        return found
    return run


def previous_shingles():
    """The hand-written comparison as it was at PREVIOUS (Jaccard of own shingles)."""
    try:
        code = subprocess.run(["git", "-C", str(PROJECT), "show", f"{PREVIOUS}:grader/batch/similarity.py"],
                              capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    module: dict = {"__name__": "previous_similarity"}
    exec(compile(code, "previous_similarity.py", "exec"), module)

    def run(files: dict[str, str]) -> dict[frozenset, float]:
        given = module["shingles"](module["normalised_tokens"](TEMPLATE))
        own = {n: module["shingles"](module["normalised_tokens"](t)) - given for n, t in files.items()}
        return {frozenset((a, b)): len(own[a] & own[b]) / max(1, len(own[a] | own[b]))
                for a, b in itertools.combinations(files, 2)}
    return run


def timed(run, files) -> tuple[str, dict]:
    """Wall seconds (CPU seconds, this process's and its children's) of one run, and its result."""
    def cpu() -> float:
        mine, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return mine.ru_utime + mine.ru_stime + children.ru_utime + children.ru_stime
    start, start_cpu = time.monotonic(), cpu()
    found = run(files)
    return f"{time.monotonic() - start:6.1f} ({cpu() - start_cpu:5.1f})", found


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--skip-slow", action="store_true", help="no class timings for JPlag cpp2 and copydetect")
    args = parser.parse_args()
    candidates = [("JPlag cpp, mtm 12 (kfgrade)", jplag("cpp", 12, True), False),
                  ("JPlag cpp, mtm 9", jplag("cpp", 9, True), False),
                  ("JPlag cpp, mtm 15", jplag("cpp", 15, True), False),
                  ("JPlag cpp, mtm 12, raw text", jplag("cpp", 12, False), False),
                  ("JPlag cpp2, mtm 12", jplag("cpp2", 12, False), True),
                  ("JPlag cpp2, mtm 9", jplag("cpp2", 9, False), True),
                  ("copydetect k 15 w 1", copydetect(15, 1), True),
                  ("copydetect k 25 w 1", copydetect(25, 1), True),
                  ("copydetect k 25 w 6", copydetect(25, 6), True),
                  (f"hand-written shingles ({PREVIOUS})", previous_shingles(), False)]
    print(f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
    print(f"{'candidate':32} {'copies':>6} {'disguised':>9} {'apart':>6} {'margin':>7} {'ja/1000':>7}   "
          f"{'class of 200 s (cpu)':>20} {'180 kB pair s (cpu)':>20}  pairs there")
    for name, run, slow in candidates:
        if run is None:
            print(f"{name:32} not installed")
            continue
        found = run(FILES)
        copies = min(found[frozenset(p)] for p in COPIES)
        apart = max(found[frozenset(p)] for p in APART)
        robust = "yes" if found[frozenset(("ja_a", "ja_b"))] >= FOUND else "no"
        skip = slow and args.skip_slow
        whole = "skipped" if skip else timed(run, class_of_200())[0]
        big, paired = ("skipped", "") if skip else timed(run, big_pair())
        paired = " ".join(sorted("-".join(sorted(p)) for p, value in paired.items() if value >= FOUND))
        print(f"{name:32} {copies:6.3f} {found[frozenset(DISGUISED)]:9.3f} {apart:6.3f} {copies - apart:+7.3f} "
              f"{robust:>7}   {whole:>20} {big:>20}  {paired}", flush=True)
    run = lambda files: similarity.near_identical(files, TEMPLATE)  # noqa: E731
    (whole, _), (big, paired) = timed(run, class_of_200()), timed(run, big_pair())
    print(f"kfgrade's near_identical() itself (copies of one text compared once): class of 200 {whole.strip()} s, "
          f"180 kB pair {big.strip()} s, paired {' '.join(f'{a}-{b}' for a, b, _ in paired)}")


if __name__ == "__main__":
    main()
