"""The per-student HTML report: self-contained (inline CSS, SVG pictures, the filmstrip's PNGs),
a banner with what the grading came to, the score table, each diagnosis with its hint and
its C++, and pictures of what went wrong: for each part that went wrong, the model where
the student's function puts it (method_strip.py) and a chart (plots.py); then the
program's own drawing (the OSMesa filmstrip)."""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass

from .. import catalogue
from ..result import Report, Status
from ..filmstrip import METHOD_KEYS
from .method_strip import drawable, method_strips
from .plots import charts
from .viewer import script_hash, viewer_html
from .words import (compiler_errors, diagnosis_words, explained, first_error, first_error_meaning, notices,
                    partial_credit_applies, printable, status_message, stopped_program, stopped_sentence, stub_parts,
                    table_heads)
from .wrapping import phrases_html

# The report holds the student's own compiler and program output: no script but the 3D view's
# own (allowed by its hash), nothing fetched, so whatever the submission printed stays text.
POLICY = "default-src 'none'; style-src 'unsafe-inline'; img-src data:"
STYLE = """body{font-family:sans-serif;margin:1em;color:#222;line-height:1.5}
main{max-width:60em;margin:0 auto}h1{font-size:1.4em;overflow-wrap:anywhere}p,div{overflow-wrap:anywhere}
table{border-collapse:collapse;max-width:100%}td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left}
td.n{text-align:right;white-space:nowrap}td,th{word-break:auto-phrase}th{word-break:keep-all}
tr.full td:first-child{border-left:6px solid #2e7d32}tr.partial td:first-child{border-left:6px solid #e69b00}
tr.none td:first-child{border-left:6px solid #c62828}tr.note td:first-child{border-left:6px solid #7b8794}
.banner{padding:.8em 1em;border-radius:6px;margin:.8em 0;font-size:1.05em}
.banner b{display:block;font-size:1.2em}
.banner.graded.full{background:#e8f5e9;border:1px solid #2e7d32}.banner.graded{background:#fff8e1;border:1px solid #e69b00}
.banner.compile_error{background:#ffebee;border:1px solid #c62828}.banner.rejected{background:#f3e5f5;border:1px solid #6a1b9a}
.banner.internal_error{background:#eceff1;border:1px solid #455a64}
.banner.graded.stopped{background:#fff3e0;border:2px solid #d84315}
.d .hint{background:#fff8c4;border-left:4px solid #e0a800;padding:.3em .6em;margin:.4em 0;font-weight:bold}
.d .numbers{color:#333}.d details{margin:.3em 0}.banner .warning{font-weight:bold;color:#bf360c;margin:.3em 0 0}
pre.first-error{white-space:pre;overflow-x:auto}.meaning{background:#fff8c4;padding:.3em .6em}
.film h4{margin:.4em 0 .2em}.film-row{display:flex;gap:.5em;overflow-x:auto;scroll-snap-type:x mandatory}
.film-row figure{margin:0;flex:0 0 auto;scroll-snap-align:start}.film-row img{width:320px;max-width:80vw;height:auto;display:block}
.film-row figcaption{font-size:.85em;color:#555}.film .none{display:inline-block;width:320px;max-width:80vw;height:240px;
background:#f4f4f4;color:#555;padding:1em;box-sizing:border-box}
.film h3,.film h4,th{word-break:keep-all;overflow-wrap:normal}figcaption{overflow-wrap:anywhere}
.bad{color:#b00}.ok{color:#2e7d32}
.d{margin:.6em 0;padding:.5em .8em;border-left:4px solid #c62828;background:#fafafa}
.d h3{margin:0 0 .3em;font-size:1em}h1,h2,h3,.banner b{word-break:keep-all;overflow-wrap:anywhere}.d code.id{font-size:.8em;color:#666;font-weight:normal;margin-left:.5em}
.d p{margin:.2em 0}
pre{background:#f4f4f4;padding:.6em;overflow-x:auto;max-width:100%}
.pics svg,.film img{max-width:100%;height:auto}.pics svg{margin:.3em;border:1px solid #eee}
.methods figure{margin:.6em 0}.methods svg{max-width:100%;height:auto}
figure.chart{margin:.6em 0}figure.chart svg{max-width:100%;height:auto}
.kf-viewer{margin:.6em 0}.kf-controls{display:flex;flex-wrap:wrap;gap:.5em;align-items:center}
.kf-controls input[type=range]{flex:1;min-width:8em}"""


@dataclass(frozen=True)
class Drawings:
    """The report's pictures drawn from its numbers (draw()): what render() puts in the page."""

    lang: str
    methods: str  # the method strips, as the page's HTML
    charts: tuple[str, ...]  # each chart's figure
    viewer: str | None = None  # the 3D view's HTML, if drawn


def draw(report: Report, lang: str, with_viewer: bool = True) -> Drawings:
    """The pictures of the parts that went wrong (none for a report without dense samples),
    and the 3D view (with_viewer)."""
    return Drawings(lang, methods(report, lang), tuple(pictures(report, lang)),
                    viewer_html(report, lang) if with_viewer else None)


class DrawnWhileFilming:
    """A report's pictures drawn while its program films its filmstrip: pass it as
    grade_submission's ``while_filming``; then page() of the filmed report (the same pictures)."""

    def __init__(self, lang: str, with_viewer: bool = True):
        self.lang, self.with_viewer = lang, with_viewer
        self.drawn: Drawings | None = None

    def __call__(self, report: Report) -> None:
        self.drawn = draw(report, self.lang, self.with_viewer)

    def page(self, report: Report, **options) -> str:
        """render() of ``report``, with the pictures drawn while filming (if any were)."""
        return render(report, self.lang, with_viewer=self.with_viewer, drawn=self.drawn, **options)


def pictures(report: Report, lang: str) -> list[str]:
    """A chart for each part that went wrong (plots.py)."""
    return [f'<figure class="chart" data-part="{part}">{svg}<figcaption>{html.escape(caption)}</figcaption></figure>'
            for part, svg, caption in charts(report.motion, wrong(report), lang)]


def filmstrip(report: Report, lang: str) -> str:
    """The program's own drawing (OSMesa) playing the methods that went wrong, the submission's
    above the reference's, at a few instants, captioned with what it plays; a row that
    scrolls sideways where the screen is narrow."""
    if not report.filmstrip:
        return ""
    e = html.escape

    def img(png: bytes | None, alt: str) -> str:
        return (f'<img alt="{e(alt)}" width="320" height="240" src="data:image/png;base64,{base64.b64encode(png).decode()}">'
                if png else f'<span class="none">{e(catalogue.phrase("filmstrip_nothing", lang))}</span>')

    mine, ref = catalogue.phrase("filmstrip_yours", lang), catalogue.phrase("filmstrip_reference", lang)
    position, orientation = (catalogue.part_title(m, lang) for m in (report.filmed or ("linear", "euler")))
    caption = catalogue.phrase("filmstrip_caption", lang, position=position, orientation=orientation,
                               keys=" ".join(METHOD_KEYS[m] for m in report.filmed or ("linear", "euler")))
    rows = []
    for label, index in ((mine, 1), (ref, 2)):
        cells = "".join(f"<figure>{img(shot[index], f'{label} t = {shot[0]:.2f} s')}<figcaption>t = {shot[0]:.2f} s"
                        f"</figcaption></figure>" for shot in report.filmstrip)
        rows.append(f'<h4>{e(label)}</h4><div class="film-row">{cells}</div>')
    return (f'<section class="film"><h3>{e(catalogue.phrase("filmstrip_title", lang))}</h3>'
            f'<p class="caption">{e(caption)}</p>{"".join(rows)}</section>')


def has_pictures(report: Report) -> bool:
    """Whether a graded report has pictures to draw beyond its 3D view: a filmstrip to shoot
    (a method went wrong), or a part that went wrong with samples to draw. None for a report
    where nothing went wrong, or that was not graded: there is nothing to show."""
    if report.status is not Status.GRADED:
        return False
    parts = wrong(report)
    return bool(report.filmed) or any(t.part in parts and drawable(t) for t in report.motion)


def wrong(report: Report) -> set[str]:
    """The parts that lost points or were diagnosed (the given linear and Euler parts have none
    to lose), but for those still the template's stub: they have nothing to show."""
    return {p.id for p in report.parts if p.score < p.max_score or p.diagnoses} - set(stub_parts(report))


def methods(report: Report, lang: str) -> str:
    """The methods that went wrong, as the submission's functions move the model, over the
    reference's, at the moments they differ most."""
    if not report.motion:
        return ""
    figures = []
    for part, svg in method_strips(report.motion, wrong(report), lang):
        caption = catalogue.phrase("method_compared", lang, method=catalogue.part_title(part, lang))
        figures.append(f'<figure data-part="{part}" role="img" aria-label="{html.escape(caption)}">{svg}'
                       f"<figcaption>{html.escape(caption)}</figcaption></figure>")
    return f'<div class="methods">{"".join(figures)}</div>'


def row_class(score: float, max_score: float, noted: bool) -> str:
    """A part's row by its points: all of them, some, none; a part of no points with a note."""
    if max_score <= 0:
        return "note" if noted else "full"
    return "full" if score >= max_score else ("partial" if score > 0 else "none")


def banner_state(report: Report) -> str:
    """The banner's state: the status, "stopped" for a graded program that freezes or crashes
    when run (never shown as success, whatever its points), "full" for all the points."""
    if stopped_program(report) is not None:
        return f"{report.status.value} stopped"
    full = report.status is Status.GRADED and report.score >= report.max_score
    return f"{report.status.value}{' full' if full else ''}"


def banner(report: Report, lang: str, final: bool = False) -> str:
    """The state of the grading, in its own colour, with the sentence every surface shows. A
    ``final`` report (the batch's feedback file, beside the grade it gives) says a compile
    error's 0 and that a file not graded has no grade; else (a self-check) "no score yet"."""
    e = html.escape
    state, max_score = catalogue.status_title(report.status.value, lang), report.max_score
    if report.status is Status.GRADED or (final and report.status is Status.COMPILE_ERROR):
        headline = catalogue.phrase("banner", lang, state=state, score=report.score, max_score=max_score)
    else:
        headline = catalogue.phrase("banner_not_graded" if final else "banner_no_score", lang, state=state)
    stopped = stopped_sentence(report, lang)
    warning = f'<p class="warning">{e(stopped)}</p>' if stopped else ""
    return (f'<div class="banner {banner_state(report)}" role="status">'
            f"<b>{phrases_html(headline)}</b>{warning}{e(status_message(report, lang, with_stop=False))}</div>")


def compile_error(report: Report, lang: str) -> str:
    """The first error with its line of code, gcc's caret and fix-it lines, what it usually
    means, then all the compiler's messages, folded."""
    e = html.escape
    output = printable(report.compiler_output)
    first = first_error(output)
    code = f'<pre class="first-error">{e(chr(10).join(first.quoted))}</pre>' if first and first.quoted else ""
    explained_first = first_error_meaning(first, lang)
    meaning = (f'<p class="meaning"><b>{e(catalogue.phrase("compile_error_meaning", lang))}</b> {e(explained_first)}</p>'
               if explained_first else "")
    rest = e("\n".join(compiler_errors(output)))
    return (f"{code}{meaning}<details><summary>{e(catalogue.phrase('compile_error_rest', lang))}</summary>"
            f"<pre>{rest}</pre></details>")


def diagnosis(part: str, d, lang: str) -> str:
    """A diagnosis: its title as the heading (the code a small identifier beside it), what is
    wrong, the numbers, the hint on its own highlighted line, then the details folded (the
    scenarios it was seen in, the C++ that shows the same numbers)."""
    e = html.escape
    words = diagnosis_words(part, d, lang)
    body = f'<p class="what">{e(words.what)}</p>' + "".join(f'<p class="numbers">{e(x)}</p>' for x in words.numbers)
    if words.hint:
        body += f'<p class="hint">{e(words.hint)}</p>'
    details = f"<p>{e(words.scenarios)}</p>" if words.scenarios else ""
    if words.reproduce:
        details += f"<p>{e(catalogue.phrase('reproduce', lang))}</p><pre>{e(chr(10).join(words.reproduce))}</pre>"
    if details:
        body += f"<details><summary>{e(catalogue.phrase('details', lang))}</summary>{details}</details>"
    return (f'<div class="d" data-code="{e(d.code)}"><h3>{phrases_html(words.heading)}<code class="id">{e(d.code)}</code>'
            f"</h3>{body}</div>")


LATER_REFRESH = '<meta http-equiv="refresh" content="3">'  # a page whose pictures are still to draw asks again


def later_notice(lang: str) -> str:
    """Where the pictures will be, on a page drawn before them (render(pictures_later=True))."""
    return f'<p class="pictures-later">{html.escape(catalogue.phrase("pictures_later", lang))}</p>'


def without_pictures_to_come(page: str, lang: str) -> str:
    """A page drawn before its pictures, once they will not come: it stops asking, and says so."""
    unavailable = f'<p class="pictures-later">{html.escape(catalogue.phrase("pictures_unavailable", lang))}</p>'
    return page.replace(LATER_REFRESH, "", 1).replace(later_notice(lang), unavailable, 1)


def render(report: Report, lang: str, student: str = "", with_viewer: bool = True, final: bool = False,
           drawn: Drawings | None = None, pictures_later: bool = False) -> str:
    """The whole page: the banner, then (in a section the service's page hides, as it shows
    them itself) the score table and the diagnoses, then the pictures; the 3D view unless
    ``with_viewer`` is false (a class's feedback files, which would each carry its half a
    megabyte of script); ``final`` for the batch's feedback files (banner()); ``drawn``, the
    pictures already drawn from this report's numbers (draw(), while the program filmed);
    ``pictures_later``, a page of the verdict alone, whose pictures are drawn when wanted (the
    service's): it says so where they will be, and reloads itself until they are there."""
    e = html.escape
    title = f"kfgrade — {student or report.file}"
    body = [f"<h1>{e(title)}</h1>", *(f'<p class="bad"><b>{e(n)}</b></p>' for n in notices(report, lang))]
    summary = [banner(report, lang, final)]
    if report.status is Status.COMPILE_ERROR:
        summary.append(compile_error(report, lang))
    elif report.status is Status.GRADED:
        head = table_heads(lang)
        rows = "".join(
            f'<tr class="{row_class(p.score, p.max_score, bool(p.diagnoses))}"><td>{e(catalogue.part_title(p.id, lang))}</td>'
            f'<td class="n">{p.score:g} / {p.max_score:g}</td>'
            f'<td class="n">{sum(s.passed for s in p.scenarios)} / {len(p.scenarios)}</td></tr>' for p in report.parts)
        summary.append(f"<table><tr>{''.join(f'<th>{e(h)}</th>' for h in head)}</tr>{rows}</table>")
        if partial_credit_applies(report):
            summary.append(f"<p>{e(catalogue.phrase('partial_credit', lang))}</p>")
        summary += [diagnosis(part, d, lang) for part, d in explained(report)]
    body.append(f'<section class="summary">{"".join(summary)}</section>')
    if report.status is Status.GRADED and pictures_later:
        body.append(later_notice(lang))
    elif report.status is Status.GRADED:
        drawn = drawn if drawn is not None and drawn.lang == lang else draw(report, lang, with_viewer)
        body.append((drawn.viewer if drawn.viewer is not None else viewer_html(report, lang)) if with_viewer else "")
        body.append(drawn.methods)
        body.append(filmstrip(report, lang))
        pics = drawn.charts
        if pics:
            body.append(f'<div class="pics">{"".join(pics)}</div>')
    if report.status is Status.GRADED:
        if report.program_output:
            body += [f"<p>{e(catalogue.phrase('program_output', lang, size=len(report.program_output.encode())))}</p>",
                     f"<pre>{e(printable(report.program_output))}</pre>"]
    viewer = with_viewer and not pictures_later and script_hash() and report.motion
    policy = f"{POLICY}; script-src {script_hash()}" if viewer else POLICY
    refresh = LATER_REFRESH if pictures_later and report.status is Status.GRADED else ""
    return (f'<!DOCTYPE html><html lang="{lang}"><head><meta charset="utf-8">{refresh}'
            f'<meta http-equiv="Content-Security-Policy" content="{policy}">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1"><title>{e(title)}</title>'
            f"<style>{STYLE}</style></head><body><main>{''.join(body)}</main></body></html>\n")
