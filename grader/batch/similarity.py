"""Near-identical submissions, for the class summary: JPlag, a detector made for code (its
C/C++ scanner's tokens, compared by Greedy String Tiling), compares every participant's file
with every other's, with the template as base code, so that what two files share through
the template is no match; the pairs whose own code is at least NEAR_IDENTICAL alike, most
similar first. Renamed identifiers, other comments, other layout and a few statements moved
still pair; two solutions written apart do not (bench/near_identical_detectors.py measured
JPlag against copydetect's winnowing and JPlag's C++14 parser, and chose this).

JPlag runs in a JVM of its own (grader/batch/jplag/NearIdentical.java, which ci/install-jplag.sh
builds into the venv), bounded: a class gets COMPARE_SECONDS, then JPlag is stopped and the pairs
it had found are kept, marked incomplete; a heap of JAVA_HEAP; the first MAX_COMPARED_BYTES of
each file. Files of the same text are compared once, as one (a hundred copies of one file cost
two files' work)."""

from __future__ import annotations

import itertools
import re
import shutil
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

NEAR_IDENTICAL = 0.8  # measured: renamed copies 0.98 and more, solutions written apart 0.12 at most
MINIMUM_TOKEN_MATCH = 12  # the shortest run of tokens that counts as shared (JPlag's own for C++)
MAX_COMPARED_BYTES = 256 << 10  # of each file (the assignment's file is about 11 kB)
COMPARE_SECONDS = 30.0  # the most the comparison of a class may take; then it stops, and says so
JAVA_HEAP = "768m"  # a class of 200 used about 300 MB
MAX_PAIRS = 1000  # pairs kept, most similar first
DRIVER_JAR = "kfgrade-near-identical.jar"


class Pairs(list):
    """The near-identical pairs (a, b, similarity), a < b, most similar first. ``complete`` is
    False when the comparison stopped at its time limit (``seconds``: the pairs are those found
    by then) or could not run at all (``failure``: "no_java", "no_jplag" or "jplag_failed", and ``why``);
    ``unread``: the participants whose file JPlag could not read (compared with no one)."""

    def __init__(self, pairs=(), *, complete: bool = True, seconds: float = COMPARE_SECONDS, failure: str = "",
                 why: str = "", unread: tuple[str, ...] = ()):
        super().__init__(pairs)
        self.complete, self.seconds, self.failure, self.why, self.unread = complete, seconds, failure, why, unread

    def only(self, keep) -> Pairs:
        """The pairs for which ``keep(pair)`` holds, with the same completeness."""
        return Pairs((p for p in self if keep(p)), complete=self.complete, seconds=self.seconds,
                     failure=self.failure, why=self.why, unread=self.unread)


def installed_jplag() -> Path:
    """Where ci/install-jplag.sh puts JPlag and its driver: the venv's share/kfgrade/jplag."""
    return Path(sys.prefix) / "share" / "kfgrade" / "jplag"


def compared_text(source: str) -> str:
    """What JPlag is given of a file: its first MAX_COMPARED_BYTES (to the last whole line, if
    one ends near the cut: a string or comment cut open would make the file unreadable to
    JPlag), every character outside ASCII as x, and no digit separators (1'000). JPlag's C/C++
    scanner gives up on a file with a Japanese string literal or a digit separator, and its
    tokens do not depend on the letters of a string, comment or name."""
    head = source.encode("utf-8")[:MAX_COMPARED_BYTES]
    if len(head) == MAX_COMPARED_BYTES and b"\n" in head[-4096:]:
        head = head[:head.rindex(b"\n") + 1]
    text = head.decode("utf-8", "ignore")
    return re.sub(r"(?<=\d)'(?=\d)", "", re.sub(r"[^\x00-\x7f]", "x", text))


def near_identical(sources: dict[str, str], template: str, seconds: float = COMPARE_SECONDS,
                   jplag: Path | None = None) -> Pairs:
    """Pairs of participants whose own code (what is not the template's) is near-identical,
    by JPlag (installed in ``jplag``, by default installed_jplag()) within ``seconds``."""
    jplag = jplag or installed_jplag()
    java = shutil.which("java")
    if java is None or not (jplag / DRIVER_JAR).is_file():  # say which of the two is missing
        return Pairs(complete=False, seconds=seconds, failure="no_java" if java is None else "no_jplag")
    if len(sources) < 2:
        return Pairs(seconds=seconds)
    copies: dict[str, list[str]] = {}  # text -> its participants, in order
    for pid in sorted(sources):
        copies.setdefault(compared_text(sources[pid]), []).append(pid)
    groups = list(copies.values())
    with tempfile.TemporaryDirectory(prefix="kfgrade-jplag-") as work:
        folder = Path(work)
        (folder / "submissions").mkdir()
        base = folder / "base" if compared_text(template).strip() else None  # JPlag refuses an empty one
        if base is not None:
            base.mkdir()
            (base / "keyframe_sample.cpp").write_text(compared_text(template), encoding="utf-8")
        for n, (text, group) in enumerate(copies.items()):
            # a copy beside the first of a group: JPlag says whether the two have own code in common
            for name in [f"{n}.cpp"] + ([f"{n}-copy.cpp"] if len(group) > 1 else []):
                (folder / "submissions" / name).write_text(text, encoding="utf-8")
        found, unread, complete, why = _run_jplag(java, jplag, folder, base, seconds)
    pairs = []
    for a, b, similarity in found:
        if a == b:  # a group's first and its copy: they have own code in common, and all of it
            pairs += [(x, y, 1.0) for x, y in itertools.combinations(groups[a], 2)]
        else:
            pairs += [(*sorted((x, y)), similarity) for x in groups[a] for y in groups[b]]
    result = sorted(pairs, key=lambda p: (-p[2], p[0], p[1]))[:MAX_PAIRS]
    return Pairs(result, complete=complete and not why, seconds=seconds, failure="jplag_failed" if why else "",
                 why=why, unread=tuple(sorted(pid for n in unread for pid in groups[n])))


def _run_jplag(java: str, jplag: Path, folder: Path, base: Path | None, seconds: float
               ) -> tuple[list[tuple[int, int, float]], set[int], bool, str]:
    """Run the driver on ``folder``'s submissions/ with ``base`` as base code for at most ``seconds``:
    (group, group, similarity) of each pair found, the groups it could not read, whether it
    finished, and why it failed ('' if it did not)."""
    command = [java, f"-Xmx{JAVA_HEAP}", "-XX:-UsePerfData", f"-Djava.io.tmpdir={folder}", "-cp",
               f"{jplag}/*", "kfgrade.NearIdentical", "cpp", str(folder / "submissions"), str(base or "-"),
               str(MINIMUM_TOKEN_MATCH), repr(NEAR_IDENTICAL)]
    lines: list[str] = []
    with open(folder / "stderr.txt", "wb") as errors:
        process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=errors,
                                   cwd=folder)
        reader = threading.Thread(target=lambda: lines.extend(line.decode("utf-8", "replace").rstrip("\n")
                                                              for line in process.stdout), daemon=True)
        reader.start()
        out_of_time = False
        try:
            process.wait(timeout=max(0.0, seconds))
        except subprocess.TimeoutExpired:
            out_of_time = True
            process.kill()
            process.wait()
        reader.join(timeout=5)
    finished = bool(lines) and lines[-1] == "done"
    why = ""
    if not out_of_time and not (process.returncode == 0 and finished):
        tail = (folder / "stderr.txt").read_bytes()[-2000:].decode("utf-8", "replace").strip().splitlines()
        why = (tail[-1] if tail else f"exit status {process.returncode}")[:300]
    found, unread = [], set()
    for line in list(lines):
        fields = line.split("\t")
        if fields[0] == "pair" and len(fields) == 4:
            a, b = (int(name.split("-")[0].removesuffix(".cpp")) for name in fields[1:3])
            twin = fields[1].endswith("-copy.cpp") or fields[2].endswith("-copy.cpp")
            if a == b or not twin:
                found.append((a, b, round(float(fields[3]), 3)))
        elif fields[0] == "unparsed" and len(fields) == 2:
            unread.add(int(fields[1].split("-")[0].removesuffix(".cpp")))
    return found, unread, finished, why
