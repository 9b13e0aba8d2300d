"""The per-student HTML report: self-contained (inline CSS, SVG charts and PNG pictures),
a banner with what the grading came to, the score table, each diagnosis with its hint and
its C++, and pictures of what went wrong: for each part that went wrong, the model where
the student's function puts it (method_strip.py) and a chart (plots.py); then the
program's own drawing (the OSMesa filmstrip)."""

from __future__ import annotations

import base64
import html

from .. import catalogue
from ..result import Report, Status
from .method_strip import method_strips
from .plots import charts
from .viewer import script_hash, viewer_html
from .words import (compiler_errors, diagnosis_heading, first_error, message_parts, notices, printable, reproduction,
                    status_message, table_heads)
from .wrapping import phrases_html

# The report holds the student's own compiler and program output: no script but the 3D view's
# own (allowed by its hash), nothing fetched, so whatever the submission printed stays text.
POLICY = "default-src 'none'; style-src 'unsafe-inline'; img-src data:"
STYLE = """body{font-family:sans-serif;margin:1em;color:#222;line-height:1.5}
main{max-width:60em;margin:0 auto}h1{font-size:1.4em;overflow-wrap:anywhere}p,div{overflow-wrap:anywhere}
table{border-collapse:collapse;max-width:100%}td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left}
td.n{text-align:right;white-space:nowrap}
tr.full td:first-child{border-left:6px solid #2e7d32}tr.partial td:first-child{border-left:6px solid #e69b00}
tr.none td:first-child{border-left:6px solid #c62828}tr.note td:first-child{border-left:6px solid #7b8794}
.banner{padding:.8em 1em;border-radius:6px;margin:.8em 0;font-size:1.05em}
.banner b{display:block;font-size:1.2em}
.banner.graded.full{background:#e8f5e9;border:1px solid #2e7d32}.banner.graded{background:#fff8e1;border:1px solid #e69b00}
.banner.compile_error{background:#ffebee;border:1px solid #c62828}.banner.rejected{background:#f3e5f5;border:1px solid #6a1b9a}
.banner.internal_error{background:#eceff1;border:1px solid #455a64}
.bad{color:#b00}.ok{color:#2e7d32}
.d{margin:.6em 0;padding:.5em .8em;border-left:4px solid #c62828;background:#fafafa}
.d h3{margin:0 0 .3em;font-size:1em}h1,h2,h3,.banner b{word-break:keep-all;overflow-wrap:anywhere}.d code.id{font-size:.8em;color:#666;font-weight:normal;margin-left:.5em}
.d p{margin:.2em 0}
pre{background:#f4f4f4;padding:.6em;overflow-x:auto;max-width:100%}
.pics svg,.film img{max-width:100%;height:auto}.pics svg{margin:.3em;border:1px solid #eee}
.film{overflow-x:auto;display:block}
.methods figure{margin:.6em 0}.methods img{max-width:100%;height:auto;border:1px solid #eee}
figure.chart{margin:.6em 0}figure.chart svg{max-width:100%;height:auto}
.kf-viewer{margin:.6em 0}.kf-controls{display:flex;flex-wrap:wrap;gap:.5em;align-items:center}
.kf-controls input[type=range]{flex:1;min-width:8em}"""


def pictures(report: Report, lang: str) -> list[str]:
    """A chart for each part that went wrong (plots.py)."""
    return [f'<figure class="chart" data-part="{part}">{svg}</figure>' for part, svg in charts(report.motion, wrong(report), lang)]


def filmstrip(report: Report, lang: str) -> str:
    """The drawn model, the submission's above the reference's, at a few instants."""
    if not report.filmstrip:
        return ""
    def img(png: bytes | None) -> str:
        return (f'<img alt="" src="data:image/png;base64,{base64.b64encode(png).decode()}">' if png
                else "<span>—</span>")
    mine, ref = ("yours", "reference") if lang == "en" else ("あなた", "参照解")
    cells = "".join(f"<th>t = {t:.2f} s</th>" for t, _, _ in report.filmstrip)
    row_mine = "".join(f"<td>{img(a)}</td>" for _, a, _ in report.filmstrip)
    row_ref = "".join(f"<td>{img(b)}</td>" for _, _, b in report.filmstrip)
    return (f"<table class='film'><tr><th></th>{cells}</tr><tr><th>{mine}</th>{row_mine}</tr>"
            f"<tr><th>{ref}</th>{row_ref}</tr></table>")


def wrong(report: Report) -> set[str]:
    """The parts that lost points or were diagnosed (the given linear and Euler parts have none to lose)."""
    return {p.id for p in report.parts if p.score < p.max_score or p.diagnoses}


def methods(report: Report, lang: str) -> str:
    """The methods that went wrong, as the submission's functions move the model, over the
    reference's, at the moments they differ most."""
    if not report.motion:
        return ""
    figures = []
    for part, png in method_strips(report.motion, wrong(report), lang):
        caption = catalogue.phrase("method_compared", lang, method=catalogue.part_title(part, lang))
        figures.append(f'<figure data-part="{part}">'
                       f'<img alt="{html.escape(caption)}" src="data:image/png;base64,{base64.b64encode(png).decode()}">'
                       f"<figcaption>{html.escape(caption)}</figcaption></figure>")
    return f'<div class="methods">{"".join(figures)}</div>'


def row_class(score: float, max_score: float, noted: bool) -> str:
    """A part's row by its points: all of them, some, none; a part of no points with a note."""
    if max_score <= 0:
        return "note" if noted else "full"
    return "full" if score >= max_score else ("partial" if score > 0 else "none")


def banner(report: Report, lang: str) -> str:
    """The state of the grading, in its own colour, with the sentence every surface shows."""
    e = html.escape
    full = report.status is Status.GRADED and report.score >= report.max_score
    state, max_score = catalogue.status_title(report.status.value, lang), report.max_score
    return (f'<div class="banner {report.status.value}{" full" if full else ""}" role="status">'
            f"<b>{phrases_html(catalogue.phrase('banner', lang, state=state, score=report.score, max_score=max_score))}</b>"
            f"{e(status_message(report, lang))}</div>")


def compile_error(report: Report, lang: str) -> str:
    """The first error with its line of code, then all the compiler's messages, folded."""
    e = html.escape
    output = printable(report.compiler_output)
    first = first_error(output)
    code = f"<pre>{first.line:>5} | {e(first.code)}</pre>" if first and first.code else ""
    rest = e("\n".join(compiler_errors(output)))
    return f"{code}<details><summary>{e(catalogue.phrase('compile_error_rest', lang))}</summary><pre>{rest}</pre></details>"


def diagnosis(part: str, d, lang: str) -> str:
    """A diagnosis: its title as the heading (the code a small identifier beside it), its sentences."""
    e = html.escape
    heading = diagnosis_heading(part, d.code, lang)
    sentences = "".join(f"<p>{e(s)}</p>" for s in message_parts(d, lang))
    code = reproduction(part, d.location, lang) if d.location else []
    if code:
        sentences += (f"<details><summary>{e(catalogue.phrase('reproduce', lang))}</summary>"
                      f"<pre>{e(chr(10).join(code))}</pre></details>")
    return (f'<div class="d" data-code="{e(d.code)}"><h3>{phrases_html(heading)}<code class="id">{e(d.code)}</code></h3>'
            f"{sentences}</div>")


def render(report: Report, lang: str, student: str = "", with_viewer: bool = True) -> str:
    """The whole page: the banner, then (in a section the service's page hides, as it shows
    them itself) the score table and the diagnoses, then the pictures; the 3D view unless
    ``with_viewer`` is false (a class's feedback files, which would each carry its half a
    megabyte of script)."""
    e = html.escape
    title = f"kfgrade — {student or report.file}"
    body = [f"<h1>{e(title)}</h1>", *(f'<p class="bad"><b>{e(n)}</b></p>' for n in notices(report, lang))]
    summary = [banner(report, lang)]
    if report.status is Status.COMPILE_ERROR:
        summary.append(compile_error(report, lang))
    elif report.status is Status.GRADED:
        head = table_heads(lang)
        rows = "".join(
            f'<tr class="{row_class(p.score, p.max_score, bool(p.diagnoses))}"><td>{e(catalogue.part_title(p.id, lang))}</td>'
            f'<td class="n">{p.score:g} / {p.max_score:g}</td>'
            f'<td class="n">{sum(s.passed for s in p.scenarios)} / {len(p.scenarios)}</td></tr>' for p in report.parts)
        summary.append(f"<table><tr>{''.join(f'<th>{e(h)}</th>' for h in head)}</tr>{rows}</table>")
        if any(p.diagnoses and p.max_score for p in report.parts):
            summary.append(f"<p>{e(catalogue.phrase('partial_credit', lang))}</p>")
        summary += [diagnosis(p.id, d, lang) for p in report.parts for d in p.diagnoses]
    body.append(f'<section class="summary">{"".join(summary)}</section>')
    if report.status is Status.GRADED:
        body.append(viewer_html(report, lang) if with_viewer else "")
        body.append(methods(report, lang))
        body.append(filmstrip(report, lang))
        pics = pictures(report, lang)
        if pics:
            body.append(f'<div class="pics">{"".join(pics)}</div>')
        if report.program_output:
            body += [f"<p>{e(catalogue.phrase('program_output', lang, size=len(report.program_output.encode())))}</p>",
                     f"<pre>{e(printable(report.program_output))}</pre>"]
    policy = f"{POLICY}; script-src {script_hash()}" if with_viewer and script_hash() and report.motion else POLICY
    return (f'<!DOCTYPE html><html lang="{lang}"><head><meta charset="utf-8">'
            f'<meta http-equiv="Content-Security-Policy" content="{policy}">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1"><title>{e(title)}</title>'
            f"<style>{STYLE}</style></head><body><main>{''.join(body)}</main></body></html>\n")
