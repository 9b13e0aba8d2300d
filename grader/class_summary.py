"""The class summary: score histogram, per-part averages, the most common
diagnoses, who could not be graded and why, and pairs of near-identical
submissions (the template's own code left out) for the instructor to look at."""

from __future__ import annotations

import html
import math
import re
from collections import Counter, defaultdict
from dataclasses import dataclass

from .reporters.words import one_line
from .batch import StoredResult
from .reporters.charts import bar_chart

TOKEN = re.compile(r"[A-Za-z_]\w*|\d+(?:\.\d*)?(?:[eE][-+]?\d+)?f?|\S")
KEYWORDS = set("""auto bool break case char const continue default do double else enum extern float for if int long
return short signed sizeof static struct switch typedef unsigned void volatile while class namespace new delete
template typename using std glm vec3 mat3 mat4 quat""".split())
SHINGLE = 10
NEAR_IDENTICAL = 0.9


def normalised_tokens(source: str) -> list[str]:
    """Tokens without comments and whitespace, every identifier but keywords and GLM's names as 'ID'."""
    source = re.sub(r"//[^\n]*|/\*.*?\*/", " ", source, flags=re.S)
    return [t if not (t[0].isalpha() or t[0] == "_") or t in KEYWORDS else "ID" for t in TOKEN.findall(source)]


def shingles(tokens: list[str]) -> set[int]:
    """Hashes of every run of SHINGLE tokens."""
    return {hash(tuple(tokens[i:i + SHINGLE])) for i in range(max(0, len(tokens) - SHINGLE + 1))}


def near_identical(sources: dict[str, str], template: str) -> list[tuple[str, str, float]]:
    """Pairs of participants whose own code (what is not the template's) is near-identical:
    Jaccard similarity of their shingles at least NEAR_IDENTICAL, most similar first."""
    given = shingles(normalised_tokens(template))
    own = {pid: shingles(normalised_tokens(text)) - given for pid, text in sources.items()}
    return similar_pairs({pid: s for pid, s in own.items() if len(s) >= 20})  # less is too little to compare


def similar_pairs(sets: dict[str, set[int]], threshold: float = NEAR_IDENTICAL) -> list[tuple[str, str, float]]:
    """Every pair of sets with a Jaccard similarity of at least threshold, without comparing
    every pair (a class of n would take n^2/2): prefix filtering (Bayardo et al., "Scaling
    up all pairs similarity search", 2007). Two such sets share at least threshold x the
    larger's size, so, with every set's elements ordered rarest first, the first
    n - ceil(threshold x n) + 1 elements of each must meet; and a set is compared only with
    sets of at least threshold x its size. Exact: the same pairs as comparing all of them."""
    frequency = Counter(e for s in sets.values() for e in s)
    seen: dict[int, list[str]] = defaultdict(list)  # element -> the sets (so far) with it in their prefix
    pairs = []
    for pid in sorted(sets, key=lambda p: (len(sets[p]), p)):  # the smaller first: each meets only those before
        mine = sets[pid]
        size = len(mine)
        least = threshold * size - 1e-9  # the least size, and shared count, of a match (rounding in its favour)
        candidates = set()
        for element in sorted(mine, key=lambda e: (frequency[e], e))[:size - math.ceil(least) + 1]:
            candidates.update(other for other in seen[element] if len(sets[other]) >= least)
            seen[element].append(pid)
        for other in candidates:
            shared = len(mine & sets[other])
            similarity = shared / (size + len(sets[other]) - shared)
            if similarity >= threshold:
                pairs.append((*sorted((pid, other)), round(similarity, 3)))
    return sorted(pairs, key=lambda p: (-p[2], p[0], p[1]))


@dataclass(frozen=True)
class ClassSummary:
    """Figures for the whole class."""

    count: int
    histogram: list[tuple[str, int]]
    part_averages: list[tuple[str, float, float]]  # part id, average, max
    diagnoses: list[tuple[str, int]]
    not_graded: list[tuple[str, str, str]]  # participant, name, status or note
    notes: list[str]
    pairs: list[tuple[str, str, float]]

    def text(self) -> str:
        """The summary printed at the end of a batch."""
        lines = [f"{self.count} participants"]
        lines.append("scores: " + "  ".join(f"{label}: {n}" for label, n in self.histogram))
        lines.append("per part: " + "  ".join(f"{p} {avg:.1f}/{mx:g}" for p, avg, mx in self.part_averages if mx))
        if self.diagnoses:
            lines.append("most common: " + ", ".join(f"{code} ×{n}" for code, n in self.diagnoses[:8]))
        lines += [f"not graded: {pid} {name}: {why}" for pid, name, why in self.not_graded]
        lines += [f"note: {n}" for n in self.notes]
        lines += [f"near-identical: {a} and {b} ({s:.0%} of their own code)" for a, b, s in self.pairs[:20]]
        if len(self.pairs) > 20:
            lines.append(f"near-identical: {len(self.pairs) - 20} more pairs in summary.html")
        # names, file names and notes come from the download: no terminal escape reaches the terminal
        return "".join(one_line(line) + "\n" for line in lines)

    def html(self) -> str:
        """summary.html, self-contained."""
        e = html.escape
        rows = "".join(f"<tr><td>{e(p)}</td><td>{avg:.2f} / {mx:g}</td></tr>" for p, avg, mx in self.part_averages)
        codes = "".join(f"<tr><td>{e(c)}</td><td>{n}</td></tr>" for c, n in self.diagnoses)
        missing = "".join(f"<li>{e(pid)} {e(name)}: {e(why)}</li>" for pid, name, why in self.not_graded)
        notes = "".join(f"<li>{e(n)}</li>" for n in self.notes)
        pairs = "".join(f"<li>{e(a)} — {e(b)}: {s:.0%}</li>" for a, b, s in self.pairs)
        chart = bar_chart("scores", [label for label, _ in self.histogram], [n for _, n in self.histogram])
        return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>kfgrade class summary</title>"
                "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}td{padding:.2em .6em}</style>"
                f"</head><body><h1>Class summary ({self.count})</h1>{chart}<h2>Per part</h2><table>{rows}</table>"
                f"<h2>Most common diagnoses</h2><table>{codes}</table><h2>Not graded</h2><ul>{missing}</ul>"
                f"<h2>Notes</h2><ul>{notes}</ul><h2>Near-identical submissions</h2><ul>{pairs or '<li>none</li>'}</ul>"
                "</body></html>\n")


def summarise(results: list[StoredResult], sources: dict[str, str], template: str, extra_notes: list[str]) -> ClassSummary:
    """The summary of a batch's results."""
    bins = Counter()
    for r in results:
        share = r.score / r.max_score if r.max_score else 0.0
        bins[min(9, int(share * 10))] += 1
    histogram = [(f"{10 * b}-{10 * b + 10}%", bins[b]) for b in range(10)]
    parts: dict[str, list[float]] = {}
    maxima: dict[str, float] = {}
    for r in results:
        for p in r.result["parts"]:
            parts.setdefault(p["id"], []).append(p["score"])
            maxima[p["id"]] = p["max_score"]
    averages = [(pid, sum(v) / len(v), maxima[pid]) for pid, v in parts.items()]
    codes = Counter(d["code"] for r in results for p in r.result["parts"] for d in p["diagnoses"])
    not_graded = [(r.participant_id, r.name, r.result.get("message", r.status)[:200]) for r in results
                  if r.status != "graded"]
    notes = extra_notes + [f"{r.participant_id} {r.name}: {n}" for r in results for n in r.notes]
    return ClassSummary(len(results), histogram, averages, codes.most_common(), not_graded, notes,
                        near_identical(sources, template))
