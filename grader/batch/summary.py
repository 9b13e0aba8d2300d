"""The class summary: score histogram, per-part averages, the most common
diagnoses, who could not be graded and why, and pairs of near-identical
submissions (the template's own code left out) for the instructor to look at."""

from __future__ import annotations

import html
from collections import Counter
from dataclasses import dataclass

from ..reporters.charts import bar_chart
from ..reporters.words import one_line
from .similarity import near_identical
from .store import StoredResult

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
