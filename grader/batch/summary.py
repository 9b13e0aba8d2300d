"""The class summary, for the instructor: a table of every student (sortable, each with a
link to the report file beside the summary), the score histogram with "not graded" kept
apart, each part's distribution, each diagnosis with who has it, how many failed each
scenario, the report PDF's check, and near-identical pairs with their files side by side
(the template's own code left out). In the batch's language; titles, never codes."""

from __future__ import annotations

import html
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from functools import cached_property

from .. import catalogue
from ..reporters.charts import bar_chart
from ..reporters.words import one_line, shortened
from .side_by_side import side_by_side
from .similarity import near_identical
from .store import StoredResult

SIDE_BY_SIDE = 20  # pairs shown with their files side by side; the others are listed
PDF_LINES = 20  # report PDFs' differences printed at a batch's end; the others are in summary.html
NOT_GRADED_COLOUR, COMPILE_ERROR_COLOUR, GRADED_COLOUR = "#b0b0b0", "#d08a3c", "#4a7ab5"
NOT_GRADED_CHARS = 500  # of why a file was not graded, in the list (whole sentences or phrases)


@dataclass(frozen=True)
class PartFigures:
    """One part across the class (graded files only)."""

    id: str
    title: str
    max_score: float
    average: float
    distribution: list[tuple[str, int]]  # score -> how many; a part of no points: passed / not
    passed: int  # with full marks and no diagnosis
    count: int


@dataclass(frozen=True)
class DiagnosisFigures:
    """One diagnosis across the class: its heading and who has it."""

    code: str
    heading: str  # "part: title"
    who: list[tuple[str, str]]  # (participant id, name)


@dataclass(frozen=True)
class Pair:
    """Two near-identical submissions."""

    a: str
    b: str
    similarity: float
    name_a: str
    name_b: str


@dataclass(frozen=True)
class ClassSummary:
    """Figures for the whole class, and the two ways of showing them."""

    lang: str
    count: int
    results: list[StoredResult]
    histogram: list[tuple[str, int]]  # graded files' scores, by tenths
    not_graded_count: int
    parts: list[PartFigures]
    found: list[DiagnosisFigures]
    scenarios: list[tuple[str, str, int, int]]  # part title, scenario, failed, of
    not_graded: list[tuple[str, str, str]]  # participant, name, why: no grade (store.NOT_GRADED)
    notes: list[str]
    pairs: list[tuple[str, str, float]]
    sources: dict[str, str] = field(repr=False, default_factory=dict)
    template: str = field(repr=False, default="")
    report_links: dict[str, str] = field(default_factory=dict)  # participant id -> the report file, relative
    links_open_apart: bool = False  # the reports open in a tab of their own (a page shown inside another)
    compile_errors: list[tuple[str, str, str]] = field(default_factory=list)  # participant, name, why: a 0

    @property
    def compile_error_count(self) -> int:
        """How many files did not compile (each a result of 0, apart in the histogram)."""
        return len(self.compile_errors)

    @property
    def part_averages(self) -> list[tuple[str, float, float]]:
        """(part id, average, max) of each part (the service's JSON)."""
        return [(p.id, p.average, p.max_score) for p in self.parts]

    @property
    def diagnoses(self) -> list[tuple[str, int]]:
        """(code, how many) of each diagnosis, most common first (the service's JSON)."""
        return [(d.code, len(d.who)) for d in self.found]

    def word(self, key: str, **facts) -> str:
        """A word of the summary in its language."""
        return catalogue.summary_word(key, self.lang, **facts)

    @cached_property
    def _names(self) -> dict[str, str]:
        return {r.participant_id: r.name for r in self.results}

    def _label(self, participant_id: str) -> str:
        """A participant as a pair names them: the id and the name."""
        return f"{participant_id} {self._names.get(participant_id, '')}".strip()

    def text(self) -> str:
        """The summary printed at the end of a batch."""
        w = self.word
        lines = [w("participants", count=self.count)]
        colon = catalogue.phrase("colon", self.lang)
        lines.append(w("scores_line", bins="  ".join(f"{label}{colon}{n}" for label, n in self.histogram),
                       not_graded=self.not_graded_count, compile_errors=self.compile_error_count))
        lines.append(w("per_part_line", parts="  ".join(
            f"{p.title} {p.average:.1f}/{p.max_score:g}" for p in self.parts if p.max_score)))
        if self.found:
            lines.append(w("most_common", found=", ".join(f"{d.heading} ×{len(d.who)}" for d in self.found[:8])))
        lines += [w("not_graded_line", id=pid, name=name, why=why) for pid, name, why in self.not_graded]
        lines += [w("compile_error_line", id=pid, name=name, why=why) for pid, name, why in self.compile_errors]
        lines += [w("note_line", note=n) for n in self.notes]
        differing = [(r, d) for r in self.results for d in r.result.get("report_pdf", {}).get("differences", [])]
        lines += [w("pdf_line", who=self._label(r.participant_id), difference=self._pdf_difference(d))
                  for r, d in differing[:PDF_LINES]]
        if len(differing) > PDF_LINES:
            lines.append(w("pdf_lines_more", count=len(differing) - PDF_LINES))
        lines += [w("pair_line", a=self._label(a), b=self._label(b), similarity=s) for a, b, s in self.pairs[:20]]
        if len(self.pairs) > 20:
            lines.append(w("pairs_more", count=len(self.pairs) - 20))
        lines += [sentence for sentence in (self.pairs_cut, self.pairs_unread) if sentence]
        # names, file names and notes come from the download: no terminal escape reaches the terminal
        return "".join(one_line(line) + "\n" for line in lines)

    @property
    def pairs_cut(self) -> str:
        """The sentence saying the comparison did not run (JPlag missing or failed) or stopped at
        its time limit, or '' if it ran to the end."""
        pairs = self.pairs
        if getattr(pairs, "failure", ""):
            return self.word(f"pairs_{pairs.failure}", why=pairs.why)
        return "" if getattr(pairs, "complete", True) else self.word("pairs_cut", seconds=f"{pairs.seconds:g}")

    @property
    def pairs_unread(self) -> str:
        """The sentence naming whose files JPlag could not read (compared with no one), or ''."""
        unread = getattr(self.pairs, "unread", ())
        who = ("、" if self.lang == "ja" else ", ").join(map(self._label, unread))
        return self.word("pairs_unread", who=who) if unread else ""

    def html(self) -> str:
        """summary.html, self-contained (its one script sorts the table)."""
        w, e = self.word, html.escape
        chart = bar_chart(w("scores"), [w("not_graded_bar"), w("compile_error_bar")]
                          + [label for label, _ in self.histogram],
                          [self.not_graded_count, self.compile_error_count] + [n for _, n in self.histogram],
                          colours=[NOT_GRADED_COLOUR, COMPILE_ERROR_COLOUR] + [GRADED_COLOUR] * len(self.histogram))
        body = [f"<h1>{e(w('heading', count=self.count))}</h1>", chart,
                f"<h2 id='students'>{e(w('students'))}</h2><p class='hint'>{e(w('sort_hint'))}</p>",
                self._table(), f"<h2>{e(w('per_part'))}</h2>", self._parts(),
                f"<h2>{e(w('diagnoses'))}</h2>", self._found(),
                f"<h2>{e(w('scenarios'))}</h2>", self._scenarios(),
                f"<h2 id='pdfs'>{e(w('pdf_section'))}</h2>", self._pdfs(),
                f"<h2>{e(w('not_graded'))}</h2>", self._who_why(self.not_graded),
                f"<h2>{e(w('compile_errors'))}</h2>", self._who_why(self.compile_errors),
                f"<h2>{e(w('notes'))}</h2><ul>" + ("".join(f"<li>{e(n)}</li>" for n in self.notes)
                                                    or f"<li>{e(w('none'))}</li>") + "</ul>",
                f"<h2>{e(w('pairs'))}</h2>", self._pairs()]
        return (f"<!DOCTYPE html><html lang='{self.lang}'><head><meta charset='utf-8'><title>{e(w('title'))}</title>"
                f"<style>{STYLE}</style></head><body>{''.join(body)}<script>{SORT_SCRIPT}</script></body></html>\n")

    def _table(self) -> str:
        """The students, a line each (nothing in a row wraps: long cells are cut, whole on hover),
        the name column kept in view while the table scrolls sideways, short heads with their
        full titles on hover, sortable, each row linking to that student's report."""
        e, w, lang = html.escape, self.word, self.lang
        part_heads = [(p["id"], p["max_score"]) for p in (self.results[0].result["parts"] if self.results else [])]
        heads = [(w("col_name"), w("col_name"), "text"), (w("col_report"), w("col_report_full"), "text"),
                 (w("col_id"), w("col_id"), "number"),
                 (w("col_status"), w("col_status"), "text"), (w("col_score"), w("col_score_full"), "number")]
        for pid, mx in part_heads:
            title = catalogue.part_title(pid, lang)
            heads.append((catalogue.part_short_title(pid, lang) + (f" {mx:g}" if mx else ""),
                          w("col_part_full", title=title, max_score=mx) if mx else w("col_check_full", title=title),
                          "number"))
        heads += [(w("col_found"), w("col_found_full"), "text"), (w("col_pdf"), w("col_pdf_full"), "text")]
        head = "".join(f"<th data-type='{kind}' tabindex='0' title='{e(full)}' scope='col'>{e(short)}</th>"
                       for short, full, kind in heads)
        rows = []
        for r in self.results:
            parts = {p["id"]: p for p in r.result["parts"]}
            graded = r.status == "graded"
            cells = [(r.name, r.name), (r.participant_id, _number(r.participant_id)),
                     (catalogue.status_title(r.status, lang), r.status),
                     (f"{r.score:g}" if r.is_a_grade else "—", r.score if r.is_a_grade else -1)]
            for pid, mx in part_heads:
                p = parts.get(pid)
                if p is None or not graded:
                    cells.append(("—", -1))
                elif mx:
                    cells.append((f"{p['score']:g}", p["score"]))
                else:
                    ok = not p["diagnoses"]
                    cells.append((w("check_ok") if ok else w("check_bad"), 1 if ok else 0))
            found = list(dict.fromkeys(self._heading(p, d) for p in r.result["parts"] for d in p["diagnoses"]))
            cells.append(((" / " if lang == "en" else "／").join(found), len(found)))
            pdf = r.result.get("report_pdf", {})
            cells.append((w(f"pdf_{pdf['status']}") if pdf.get("status") else "—", pdf.get("status", "")))
            link = self.report_links.get(r.participant_id)
            apart = " target='_blank' rel='noopener'" if self.links_open_apart else ""
            report = f"<a href='{e(link)}'{apart}>{e(w('open_report'))}</a>" if link else "—"
            tds = [f"<th scope='row' data-sort='{e(str(cells[0][1]))}' title='{e(cells[0][0])}'>{e(cells[0][0])}</th>",
                   f"<td data-sort=''>{report}</td>"]  # beside the name: in view whatever the window's width
            tds += [f"<td data-sort='{e(str(key))}'>{e(text)}</td>" for text, key in cells[1:-2]]
            tds += [f"<td class='long' data-sort='{e(str(key))}' title='{e(text)}'>{e(text)}</td>"
                    for text, key in cells[-2:-1]]
            tds.append(f"<td class='long' data-sort='{e(str(cells[-1][1]))}' title='{e(self._pdf_text(pdf))}'>"
                       f"{self._pdf_link(r.participant_id, pdf, cells[-1][0])}</td>")
            rows.append(f"<tr id='p-{e(r.participant_id)}' class='{e(r.status)}'>{''.join(tds)}</tr>")
        return (f"<div class='table-wrap'><table id='students-table' class='sortable students'><thead><tr>{head}</tr>"
                f"</thead><tbody>{''.join(rows)}</tbody></table></div>")

    def _heading(self, part: dict, diagnosis: dict) -> str:
        """"part: title" of a diagnosis, in the summary's language (whatever a result's own)."""
        return catalogue.phrase("diagnosis_heading", self.lang, part=catalogue.part_title(part["id"], self.lang),
                                title=catalogue.diagnosis_title(diagnosis["code"], self.lang,
                                                                diagnosis.get("title", "")))

    def _pdf_difference(self, d: dict) -> str:
        """Where a report PDF quotes a function with other code: the program's line and the PDF's."""
        return self.word("pdf_difference", function=d["function"], line=d["submitted_line_number"],
                         submitted=d["submitted_line"], quoted=d["quoted_line"], page=d["quoted_page"], file=d["file"])

    def _who_why(self, rows: list[tuple[str, str, str]]) -> str:
        """A list of students, each with why (linking to their line of the table)."""
        e, colon = html.escape, catalogue.phrase("colon", self.lang)
        return "<ul>" + ("".join(f"<li><a href='#p-{e(pid)}'>{e(pid)} {e(name)}</a>{colon}{e(why)}</li>"
                                 for pid, name, why in rows) or f"<li>{e(self.word('none'))}</li>") + "</ul>"

    def _pdf_lines(self, pdf: dict) -> list[tuple[str, str]]:
        """The report PDF's check, a line each with its class on the page: its status, the PDF
        that holds the code, the differences, the functions not quoted, the other PDFs."""
        w = self.word
        lines = [("", self._pdf_status(pdf))] + ([("hint", w("pdf_file", file=pdf["file"]))] if pdf.get("file") else [])
        lines += [("pdf-difference", self._pdf_difference(d)) for d in pdf.get("differences", [])]
        if pdf.get("functions_missing"):
            lines.append(("hint", w("pdf_missing_functions", names=", ".join(pdf["functions_missing"]))))
        lines += [("hint", w("pdf_other", file=o["file"], status=self._pdf_status(o))) for o in pdf.get("pdfs", [])
                  if o["file"] != pdf.get("file")]
        return lines

    def _pdf_text(self, pdf: dict) -> str:
        """The report PDF's check in plain words (the table cell's hover)."""
        return "\n".join(text for _, text in self._pdf_lines(pdf)) if pdf.get("status") else ""

    def _pdf_status(self, pdf: dict) -> str:
        """A PDF's status in words, with why it could not be read where it says."""
        status = self.word(f"pdf_{pdf['status']}")
        why = pdf.get("why")
        if why and f"pdf_why_{why}" in catalogue.SUMMARY_WORDS:
            return f"{status}{catalogue.phrase('colon', self.lang)}{self.word(f'pdf_why_{why}')}"
        return status

    def _pdf_link(self, participant_id: str, pdf: dict, status: str) -> str:
        """The table cell's words: the status, linking to the student's line of the report PDFs'
        section when there is more to say than the status."""
        e = html.escape
        if self._pdf_says_more(pdf):
            return f"<a href='#pdf-{e(participant_id)}'>{e(status)}</a>"
        return e(status)

    def _pdfs(self) -> str:
        """The report PDFs' section: each student whose PDFs say more than a status (a function
        quoted with other code, several PDFs), with all of it."""
        e, w, colon = html.escape, self.word, catalogue.phrase("colon", self.lang)
        items = [f"<li id='pdf-{e(r.participant_id)}'>{e(self._label(r.participant_id))}{colon}{self._pdf_cell(pdf)}</li>"
                 for r in self.results if self._pdf_says_more(pdf := r.result.get("report_pdf", {}))]
        return "<ul class='pdfs'>" + ("".join(items) or f"<li>{e(w('none'))}</li>") + "</ul>"

    @staticmethod
    def _pdf_says_more(pdf: dict) -> bool:
        """Whether a PDF check has more to say than its status (differences, functions not
        quoted, why it could not be read, other PDFs)."""
        return bool(pdf.get("differences") or pdf.get("functions_missing") or pdf.get("why")
                    or len(pdf.get("pdfs", [])) > 1)

    def _pdf_cell(self, pdf: dict) -> str:
        """The report PDF's check on the page: the status, then each other line in its class."""
        e = html.escape
        if not pdf.get("status"):
            return "—"
        (_, status), *rest = self._pdf_lines(pdf)
        return e(status) + "".join(f"<div class='{kind}'>{e(text)}</div>" for kind, text in rest)

    def _parts(self) -> str:
        e, w = html.escape, self.word
        out = []
        for p in self.parts:
            if p.max_score:
                figure = w("average", average=p.average, max_score=p.max_score)
                chart = bar_chart(p.title, [label for label, _ in p.distribution], [n for _, n in p.distribution])
            else:
                figure, chart = w("checks", passed=p.passed, count=p.count), ""
            out.append(f"<section class='part'><h3>{e(p.title)}</h3><p>{e(figure)}</p>{chart}</section>")
        return "".join(out)

    def _found(self) -> str:
        e, w = html.escape, self.word
        if not self.found:
            return f"<p>{e(w('none'))}</p>"
        items = []
        for d in self.found:
            who = ", ".join(f"<a href='#p-{e(pid)}'>{e(name)}</a>" for pid, name in d.who)
            items.append(f"<details><summary>{e(d.heading)}: {e(w('diagnosis_count', count=len(d.who)))}</summary>"
                         f"<p class='who'>{who}</p></details>")
        return "".join(items)

    def _scenarios(self) -> str:
        e, w = html.escape, self.word
        rows = [f"<tr><td>{e(part)}</td><td>{e(catalogue.scenario_title(name, self.lang))}</td><td data-sort='{failed}'>"
                f"{e(w('scenario_failed', failed=failed, count=count))}</td></tr>"
                for part, name, failed, count in self.scenarios if failed]
        return f"<table class='scenarios'>{''.join(rows)}</table>" if rows else f"<p>{e(w('none'))}</p>"

    def _pairs(self) -> str:
        e, w = html.escape, self.word
        cut = "".join(f"<p class='hint'>{e(sentence)}</p>" for sentence in (self.pairs_cut, self.pairs_unread)
                      if sentence)
        if not self.pairs:  # "none" only where the comparison was made
            return cut + ("" if getattr(self.pairs, "failure", "") else f"<p>{e(w('pairs_none'))}</p>")
        label = self._label
        given = set(self.template.splitlines())
        shown = [cut]
        for a, b, s in self.pairs[:SIDE_BY_SIDE]:
            heading = w("pair", a=label(a), b=label(b), similarity=s)
            shown.append(f"<details class='pair'><summary>{e(heading)}</summary><p class='hint'>{e(w('pair_shared'))}"
                         f"</p>{side_by_side(self.sources.get(a, ''), self.sources.get(b, ''), given)}</details>")
        rest = self.pairs[SIDE_BY_SIDE:]
        if rest:
            shown.append(f"<p>{e(w('pairs_unshown', count=len(rest)))}</p><ul>" + "".join(
                f"<li>{e(w('pair', a=label(a), b=label(b), similarity=s))}</li>" for a, b, s in rest) + "</ul>")
        return "".join(shown)


def _number(text: str):
    return int(text) if text.isdigit() else text


def why_not_graded(r: StoredResult, lang: str) -> str:
    """Why a file was not graded, in ``lang``: the result's message where it is in that language,
    else what can be said anew (a compile error's line and gcc's words) or the message quoted as
    the student was shown it (the service's students choose their language)."""
    message = shortened(str(r.result.get("message") or r.status), NOT_GRADED_CHARS)
    if r.result.get("lang", lang) == lang:
        return message
    error = r.result.get("compile_error")
    if r.status == "compile_error" and isinstance(error, dict) and error.get("message"):
        return catalogue.summary_word("why_compile", lang, line=error.get("line", "?"),
                                      message=shortened(str(error["message"]), NOT_GRADED_CHARS))
    return catalogue.summary_word("why_other_language", lang, status=catalogue.status_title(r.status, lang),
                                  message=message)


def summarise(results: list[StoredResult], sources: dict[str, str], template: str, extra_notes: list[str],
              lang: str = "en", report_links: dict[str, str] | None = None, authors: dict[str, str | None] | None = None,
              links_open_apart: bool = False) -> ClassSummary:
    """The summary of a batch's (or the service's) results, all in ``lang`` whatever language
    each result was written in. ``authors`` (the service's) says who each participant id is
    likely to be: an id whose author is None (anonymous) is in no pair, and two of one
    author (the same browser, under two names) are no pair either."""
    lang = lang if lang in catalogue.LANGS else "en"
    graded = [r for r in results if r.status == "graded"]
    bins = Counter(min(9, int((r.score / r.max_score if r.max_score else 0.0) * 10)) for r in graded)
    histogram = [(f"{10 * b}-{10 * b + 10}%", bins[b]) for b in range(10)]
    parts: list[PartFigures] = []
    for i, first in enumerate(results[0].result["parts"] if results else []):
        rows = [r.result["parts"][i] for r in graded if i < len(r.result["parts"])]
        scores = Counter(p["score"] for p in rows)
        passed = sum(1 for p in rows if p["score"] >= p["max_score"] and not p["diagnoses"])
        if first["max_score"]:
            distribution = [(f"{s:g}", scores[s]) for s in sorted(scores)]
        else:
            distribution = [(catalogue.summary_word("check_ok", lang), passed),
                            (catalogue.summary_word("check_bad", lang), len(rows) - passed)]
        average = sum(p["score"] for p in rows) / len(rows) if rows else 0.0
        parts.append(PartFigures(first["id"], catalogue.part_title(first["id"], lang), first["max_score"], average,
                                 distribution, passed, len(rows)))
    who: dict[str, list[tuple[str, str]]] = defaultdict(list)
    headings: dict[str, str] = {}
    for r in results:
        for p in r.result["parts"]:
            for d in p["diagnoses"]:
                headings.setdefault(d["code"], catalogue.phrase(
                    "diagnosis_heading", lang, part=catalogue.part_title(p["id"], lang),
                    title=catalogue.diagnosis_title(d["code"], lang, d.get("title", ""))))
                if (r.participant_id, r.name) not in who[d["code"]]:
                    who[d["code"]].append((r.participant_id, r.name))
    found = sorted((DiagnosisFigures(code, headings[code], people) for code, people in who.items()),
                   key=lambda d: (-len(d.who), d.heading))
    failed: dict[tuple[str, str], list[int]] = {}
    for r in graded:
        for p in r.result["parts"]:
            for sc in p.get("scenarios", []):
                tally = failed.setdefault((p["id"], sc["name"]), [0, 0])  # one line whatever a result's language
                tally[0] += not sc["passed"]
                tally[1] += 1
    scenarios = sorted(((catalogue.part_title(part, lang), name, f, n) for (part, name), (f, n) in failed.items()),
                       key=lambda t: (-t[2], t[0], t[1]))
    not_graded = [(r.participant_id, r.name, why_not_graded(r, lang)) for r in results if not r.is_a_grade]
    compile_errors = [(r.participant_id, r.name, why_not_graded(r, lang)) for r in results
                      if r.status == "compile_error"]
    colon = catalogue.phrase("colon", lang)
    notes = extra_notes + [f"{r.participant_id} {r.name}{colon}{n}" for r in results for n in r.notes]
    compared = {r.participant_id: sources[r.participant_id] for r in graded if r.participant_id in sources
                and (authors is None or authors.get(r.participant_id) is not None)}
    pairs = near_identical(compared, template)
    if authors is not None:
        pairs = pairs.only(lambda p: authors[p[0]] != authors[p[1]])
    return ClassSummary(lang, len(results), results, histogram, len(not_graded), parts, found, scenarios,
                        not_graded, notes, pairs, sources, template, report_links or {}, links_open_apart,
                        compile_errors)


STYLE = """body{font-family:sans-serif;max-width:80em;margin:2em auto;padding:0 1em}
td,th{padding:.2em .5em;text-align:left;vertical-align:top}
table.sortable thead th{cursor:pointer;background:#eef;position:sticky;top:0;z-index:2}
.table-wrap{overflow:auto;max-height:85vh;border:1px solid #ddd}
table.students{border-collapse:separate;border-spacing:0}
table.students th,table.students td{white-space:nowrap;line-height:1.4;border-bottom:1px solid #eee}
table.students tbody th{position:sticky;left:0;background:#fff;z-index:1;font-weight:normal;max-width:14em;
overflow:hidden;text-overflow:ellipsis}
table.students thead th:first-child{left:0;z-index:3}
table.students td.long{max-width:22em;overflow:hidden;text-overflow:ellipsis}
table.sortable th[aria-sort=ascending]::after{content:" ▲"}table.sortable th[aria-sort=descending]::after{content:" ▼"}
tr.compile_error,tr.rejected,tr.internal_error{background:#f3f3f3;color:#555}
tr.compile_error th,tr.rejected th,tr.internal_error th{background:#f3f3f3}
tr:target{outline:2px solid #d80}
.hint{color:#555;font-size:.9em}
.pdf-difference{font-size:.9em;max-width:40em}
section.part{display:inline-block;vertical-align:top;margin:0 1em 1em 0}
table.side-by-side{border-collapse:collapse;font-size:.8em;width:100%}
table.side-by-side pre{margin:0;white-space:pre-wrap}
table.side-by-side td{border-top:1px solid #eee;padding:0 .3em}
tr.shared td{background:#fff1a8}tr.given td{color:#999}
details{margin:.3em 0}"""

# Sorting the students' table: by each cell's data-sort, as a number where the column holds
# numbers; the second click on a head reverses.
SORT_SCRIPT = """document.querySelectorAll('table.sortable').forEach(function (table) {
  var heads = table.tHead.rows[0].cells;
  Array.prototype.forEach.call(heads, function (th, column) {
    function sort() {
      var ascending = th.getAttribute('aria-sort') !== 'ascending';
      Array.prototype.forEach.call(heads, function (h) { h.removeAttribute('aria-sort'); });
      th.setAttribute('aria-sort', ascending ? 'ascending' : 'descending');
      var numeric = th.dataset.type === 'number';
      var rows = Array.prototype.slice.call(table.tBodies[0].rows);
      rows.sort(function (a, b) {
        var x = a.cells[column].dataset.sort, y = b.cells[column].dataset.sort;
        var order = numeric ? (parseFloat(x) - parseFloat(y)) || 0 : x.localeCompare(y);
        return ascending ? order : -order;
      });
      rows.forEach(function (row) { table.tBodies[0].appendChild(row); });
    }
    th.addEventListener('click', sort);
    th.addEventListener('keydown', function (event) { if (event.key === 'Enter') sort(); });
  });
});"""
