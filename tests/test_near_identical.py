"""The class summary's near-identical pairs (JPlag, with the template as base code) and their
files side by side: which copies pair and which solutions do not, the bounds in time, and the
whole `kfgrade batch` of a class with two copies of a 180 kB file.

tests/near_identical/ holds copies made the way a student hides one: identifiers renamed,
comments rewritten, a few statements moved (reference_renamed.cpp: the model answer's four
functions; matrix_forms_renamed.cpp: tests/corpus/correct_matrix_forms.cpp's and
correct_explog_slerp.cpp's), and one rewritten further, statements split and branches turned
round (reference_disguised.cpp, which the bench measures and JPlag does not pair)."""

from __future__ import annotations

import dataclasses
import shutil
import subprocess
import time

import pytest

from conftest import PROJECT
from cpp_source import replace_functions
from grader.batch.side_by_side import MAX_LINES, side_by_side
from grader.batch.similarity import (DRIVER_JAR, MAX_COMPARED_BYTES, MAX_PAIRS, NEAR_IDENTICAL, installed_jplag,
                                     near_identical)
from grader.batch.store import StoredResult
from grader.batch.summary import summarise
from grader.ingest import MAX_SOURCE_BYTES
from moodle_class import make_class_of

TEMPLATE = (PROJECT / "student_template" / "keyframe_sample.cpp").read_text(encoding="utf-8")
REFERENCE = (PROJECT / "reference" / "keyframe_sample.cpp").read_text(encoding="utf-8")
CORPUS = PROJECT / "tests" / "corpus"
COPIES = PROJECT / "tests" / "near_identical"
KFGRADE = str(PROJECT / ".venv" / "bin" / "kfgrade")


def on_template(*patches: str) -> str:
    """The template with the functions of these files (under tests/) in place of its own."""
    return replace_functions(TEMPLATE, "\n".join((PROJECT / "tests" / p).read_text(encoding="utf-8") for p in patches))


RENAMED = on_template("near_identical/reference_renamed.cpp")
WRITTEN_APART = on_template("corpus/correct_matrix_forms.cpp", "corpus/correct_explog_slerp.cpp")
WRITTEN_APART_RENAMED = on_template("near_identical/matrix_forms_renamed.cpp")


@pytest.fixture(scope="module", autouse=True)
def jplag_installed():
    """JPlag and Java, as ci/setup.sh installs them: without them these tests fail, loudly."""
    assert shutil.which("java"), "no java on PATH: run ci/setup.sh (it installs Debian's openjdk-17)"
    assert (installed_jplag() / DRIVER_JAR).is_file(), f"JPlag is not in {installed_jplag()}: run ci/install-jplag.sh"


def test_a_renamed_copy_is_paired_and_solutions_written_apart_are_not():
    """The model answer and its copy with identifiers renamed, comments rewritten and a few
    statements moved pair, and so do another solution and its copy; those two solutions,
    written apart, do not, nor do two untouched templates (nothing of their own). Broken
    copies tried: the hand-written comparison kfgrade had before pairs neither copy (84%
    against its 90%); JPlag without the template as base code pairs everything with
    everything (the untouched templates at 100%)."""
    sources = {"1": REFERENCE, "2": RENAMED, "3": WRITTEN_APART, "4": WRITTEN_APART_RENAMED, "5": TEMPLATE,
               "6": TEMPLATE}
    pairs = near_identical(sources, TEMPLATE)
    assert pairs.complete and not pairs.unread
    assert sorted(p[:2] for p in pairs) == [("1", "2"), ("3", "4")], pairs
    assert all(similarity >= 0.95 for _, _, similarity in pairs)


OWN_HERMITE = """
glm::vec3 MyTangent(const std::vector<Keyframe>& keys, int i) {
    if (i == 0) return (keys[1].pos - keys[0].pos) / (keys[1].time - keys[0].time);
    return (keys[i + 1].pos - keys[i - 1].pos) / (keys[i + 1].time - keys[i - 1].time);
}
"""
OTHER_HERMITE = """
static float h00(float s) { return 2 * s * s * s - 3 * s * s + 1; }
static float h10(float s) { return s * s * s - 2 * s * s + s; }
static float h01(float s) { return -2 * s * s * s + 3 * s * s; }
"""


def test_what_two_files_share_only_through_the_template_makes_no_pair():
    """Two students who each added their own code to the template share thousands of the
    template's tokens: paired when the template is not given as base code (the check that
    this test can fail), not paired when it is."""
    sources = {"1": TEMPLATE + OWN_HERMITE, "2": TEMPLATE + OTHER_HERMITE}
    assert [p[:2] for p in near_identical(sources, "")] == [("1", "2")]
    assert near_identical(sources, TEMPLATE) == []


def test_japanese_strings_and_digit_separators_are_compared():
    """JPlag's C/C++ scanner gives up on a Japanese string literal and on 1'000: such a file
    is still compared (broken copy tried: without compared_text's replacements both files
    are unread and the pair is lost)."""
    own = '\nstatic const char* kTitle = "キーフレーム補間";\nstatic const long kFrames = 1\'000\'000;\n'
    pairs = near_identical({"1": REFERENCE + own, "2": RENAMED + own}, TEMPLATE)
    assert not pairs.unread and [p[:2] for p in pairs] == [("1", "2")]


def test_a_file_jplag_cannot_read_is_named_and_the_others_are_still_compared():
    """A file JPlag's scanner refuses (an unterminated string literal, here in a file that does
    not compile) is compared with no one, and the summary names it, in the batch's language;
    files too short to share anything with anyone (which JPlag leaves out too) are not named.
    Broken copies tried: the driver's "unparsed" lines ignored (the file silently left out);
    every file JPlag leaves out named as unreadable (the short ones too)."""
    sources = {"1": REFERENCE, "2": RENAMED, "3": REFERENCE + '\nconst char* broken = "no end\n', "4": "// 4\n",
               "5": "int x;\n"}
    pairs = near_identical(sources, TEMPLATE)
    assert [p[:2] for p in pairs] == [("1", "2")] and pairs.unread == ("3",)
    summary = dataclasses.replace(summarise([], {}, TEMPLATE, [], "ja"), pairs=pairs)
    assert "JPlag が 3 のファイルを読めなかったため" in summary.text()
    assert "JPlag could not read the file of 3" in dataclasses.replace(summary, lang="en").html()


def test_identical_copies_are_compared_once_and_a_long_comparison_stops_and_says_so():
    """The comparison is bounded: a hundred identical large files (a helper's attack on the
    old comparison: 273 s and 841 MB for 100) are one file and its copy to JPlag, so the pairs
    come complete; a comparison out of time stops, with what it found, and the summary says
    so in the batch's language. Broken copy tried: every file given to JPlag took 32 s."""
    big = REFERENCE + "int table[] = {" + ",".join(map(str, range(44000))) + "};\n"
    assert len(big.encode()) > MAX_COMPARED_BYTES  # cut to the bound
    start = time.monotonic()
    copies = near_identical({f"{i:03d}": big for i in range(100)}, TEMPLATE)
    assert time.monotonic() - start < 20
    assert copies.complete and len(copies) == min(MAX_PAIRS, 4950) and copies[0] == ("000", "001", 1.0)
    near = {f"{i:03d}": big.replace("{0,", "{%d," % (i * 7919), 1) for i in range(30)}
    cut = near_identical(near, TEMPLATE, seconds=0.5)
    assert not cut.complete and not cut.failure
    summary = dataclasses.replace(summarise([], {}, TEMPLATE, [], "ja"), pairs=cut)
    cut_sentence = "比較は 0.5 秒で打ち切りました"
    assert cut_sentence in summary.text() and cut_sentence in summary.html()


def test_without_jplag_or_when_it_fails_the_summary_says_the_check_was_not_made(tmp_path, monkeypatch):
    """No JPlag where it is looked for, or a JPlag that fails (here a driver jar that is no
    jar): no pairs, and a sentence saying why, not "none" (broken copy tried: the failure
    unsaid, the summary read as a comparison out of time)."""
    pairs = near_identical({"1": REFERENCE, "2": REFERENCE}, TEMPLATE, jplag=tmp_path)
    assert pairs == [] and pairs.failure == "no_jplag"
    summary = dataclasses.replace(summarise([], {}, TEMPLATE, [], "en"), pairs=pairs)
    pairs_section = summary.html().split("Near-identical submissions")[1]
    assert "not checked, JPlag is not installed" in summary.text() and "<p>none</p>" not in pairs_section
    assert "JPlag がインストールされていないため" in dataclasses.replace(summary, lang="ja").html()
    monkeypatch.setenv("PATH", str(tmp_path))  # no java on the PATH: Java is what is missing, not JPlag
    no_java = near_identical({"1": REFERENCE, "2": REFERENCE}, TEMPLATE)
    assert no_java.failure == "no_java"
    assert "Java is not installed" in dataclasses.replace(summary, pairs=no_java).text()
    monkeypatch.undo()
    (tmp_path / DRIVER_JAR).write_bytes(b"not a jar")
    failed = near_identical({"1": REFERENCE, "2": RENAMED}, TEMPLATE, jplag=tmp_path)
    assert failed == [] and failed.failure == "jplag_failed" and "NearIdentical" in failed.why, failed.why
    assert "JPlag が失敗したため" in dataclasses.replace(summary, lang="ja", pairs=failed).text()


def test_the_services_authors_rule_drops_one_authors_pairs_and_leaves_out_the_anonymous(grade_json):
    """summarise(authors=...): two files of one author are no pair, an anonymous file is in
    none; the pairs between authors stay, and so does the comparison's completeness (broken
    copy tried: the rule left out, one author's two files pair)."""
    graded = grade_json(REFERENCE)
    results = [StoredResult(pid, pid, "", "keyframe_sample.cpp", "graded", graded["score"], graded["max_score"], (),
                            graded, "") for pid in ("a1", "a2", "b", "anon")]
    sources = {"a1": REFERENCE, "a2": RENAMED, "b": REFERENCE, "anon": REFERENCE}
    authors = {"a1": ("typed", "s1", "10.0.0.1"), "a2": ("typed", "s1", "10.0.0.1"), "b": ("typed", "s2", "10.0.0.2"),
               "anon": None}
    every = summarise(results, sources, TEMPLATE, [], "en").pairs
    assert {p[:2] for p in every} >= {("a1", "a2"), ("a1", "anon")}  # without the rule: the check can fail
    pairs = summarise(results, sources, TEMPLATE, [], "en", authors=authors).pairs
    assert [p[:2] for p in pairs] == [("a1", "b"), ("a2", "b")] and pairs.complete


def repeated_lines(count: int, every: int) -> str:
    """``count`` lines of one line, with a line of its own every ``every`` lines."""
    return "".join(f"// step {i}\n" if i % every == 0 else "    x += 1;\n" for i in range(count))


def test_the_side_by_side_view_is_bounded_on_repeated_lines():
    """Two files of 20,000 lines, nearly all one repeated line, aligned differently (the
    worst case of difflib's matcher, which took hours on the whole files): the view is made
    in seconds (0.24 s measured) and shows at most MAX_LINES a file; lines both wrote are
    marked, the template's are not. Broken copy tried: aligned_rows on difflib's
    SequenceMatcher took 8.5 s on the first MAX_LINES alone."""
    a, b = repeated_lines(20_000, 7), repeated_lines(20_000, 11)
    start = time.monotonic()
    page = side_by_side(a, b, set())
    assert time.monotonic() - start < 5
    assert page.count("<tr") <= 2 * MAX_LINES and "x += 1;" in page
    small = side_by_side("int given;\nint mine;\n", "int given;\nint mine;\nint extra;\n", {"int given;"})
    assert small.count("class='given'") == 1 and small.count("class='shared'") == 1 and "extra" in small


def padded(source: str, size: int, every: int) -> str:
    """``source`` and then one line repeated to at least ``size`` bytes (every ``every``-th
    line another one; every=0: none)."""
    same, other = 'static_assert(sizeof(float) == 4, "a float has 32 bits");\n', "static_assert(sizeof(int) == 4);\n"
    lines, length = [source, "\n"], len(source.encode()) + 1
    while length < size:
        lines.append(other if every and len(lines) % every == 0 else same)
        length += len(lines[-1])
    return "".join(lines)


@pytest.mark.slow
def test_a_class_of_five_with_two_copies_of_a_180_kb_file_is_summarised_within_90_s(tmp_path):
    """The whole `kfgrade batch` of five: two 180 kB files, the model answer and its renamed
    copy, each padded with about 3,000 lines of one repeated line (in the copy, every eleventh line
    another), which ingest accepts (its bound is 1 MiB), and three other submissions; it
    finishes within 90 s and lists the pair, and only it. Broken copy tried: the side-by-side
    view on difflib's SequenceMatcher (autojunk off), uncapped: the batch took 112 s."""
    big, big_copy = padded(REFERENCE, 180_000, every=0), padded(RENAMED, 180_000, every=11)
    assert 180_000 <= min(len(big.encode()), len(big_copy.encode())) < MAX_SOURCE_BYTES
    glm_slerp = replace_functions(REFERENCE, (CORPUS / "correct_glm_slerp.cpp").read_text(encoding="utf-8"))
    ids = make_class_of(tmp_path / "download.zip",
                        [s.encode() for s in (big, WRITTEN_APART, big_copy, glm_slerp, TEMPLATE)])
    start = time.monotonic()
    done = subprocess.run([KFGRADE, "batch", tmp_path / "download.zip", "--out", tmp_path / "out"],
                          capture_output=True, text=True, timeout=600)
    seconds = time.monotonic() - start
    assert done.returncode == 0, done.stderr
    assert seconds < 90, seconds
    listed = [line for line in done.stdout.splitlines() if line.startswith("near-identical")]
    assert len(listed) == 1 and listed[0].startswith(f"near-identical: {ids[0]} Taro Yamada and {ids[2]} Ken Sato ("), \
        listed
    assert "side-by-side" in (tmp_path / "out" / "summary.html").read_text(encoding="utf-8")
