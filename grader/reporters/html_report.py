"""The per-student HTML report: self-contained (inline CSS and SVG pictures), the
score table, each diagnosis with its hint, and pictures of what went wrong: the
trajectory against the reference for each position method, and the orientation
error over time."""

from __future__ import annotations

import base64
import html

import numpy as np

from .. import catalogue, geometry
from ..result import Report, Status, Trace
from ..rubric import POSITION_PARTS
from .charts import line_chart
from .words import compiler_errors, message, notices

STYLE = """body{font-family:sans-serif;max-width:60em;margin:2em auto;color:#222}
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.3em .6em}
.bad{color:#b00}.ok{color:#070}.d{margin:.6em 0;padding:.5em;border-left:4px solid #b00;background:#fafafa}
pre{background:#f4f4f4;padding:.6em;overflow-x:auto}.pics svg{margin:.3em;border:1px solid #eee}"""
STUDENT, REFERENCE = "#c0392b", "#2c7bb6"


def position_picture(trace: Trace, lang: str) -> str:
    """The trajectory seen from above (x, z), the submission's against the reference's."""
    got, expected = np.asarray(trace.got), np.asarray(trace.expected)
    mine = "yours" if lang == "en" else "あなた"
    ref = "reference" if lang == "en" else "参照解"
    return line_chart(f"{catalogue.part_title(trace.part, lang)}: {trace.scenario}", "x", "z",
                      [(ref, REFERENCE, list(expected[:, 0]), list(expected[:, 2])),
                       (mine, STUDENT, list(got[:, 0]), list(got[:, 2]))], dashed=(ref,))


def orientation_picture(trace: Trace, lang: str) -> str:
    """The angle between the submission's rotation and the reference's, over animation time."""
    got, expected = np.asarray(trace.got), np.asarray(trace.expected)
    finite = np.isfinite(got).all(axis=(1, 2))
    angles = np.full(len(got), np.nan)
    angles[finite] = np.degrees(geometry.rotation_angle_between(got[finite], expected[finite]))
    label = "error (deg)" if lang == "en" else "誤差（度）"
    return line_chart(f"{catalogue.part_title(trace.part, lang)}: {trace.scenario}", "t (s)", label,
                      [(label, STUDENT, list(trace.times), list(angles))])


def pictures(report: Report, lang: str) -> list[str]:
    """A picture for each scenario named by a diagnosis."""
    named = {(d.part, s) for p in report.parts for d in p.diagnoses for s in d.scenarios}
    out = []
    for trace in report.traces:
        if (trace.part, trace.scenario) in named:
            out.append(position_picture(trace, lang) if trace.part in POSITION_PARTS else orientation_picture(trace, lang))
    return out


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


def render(report: Report, lang: str, student: str = "") -> str:
    """The whole page."""
    e = html.escape
    title = f"kfgrade — {student or report.file}"
    body = [f"<h1>{e(title)}</h1>", *(f'<p class="bad"><b>{e(n)}</b></p>' for n in notices(report, lang)),
            f"<p><b>{report.score:g} / {report.max_score:g}</b> ({e(report.status.value)})</p>"]
    if report.status is Status.COMPILE_ERROR:
        body += [f"<p>{e(catalogue.phrase('compile_error', lang))}</p>",
                 f"<pre>{e(chr(10).join(compiler_errors(report.compiler_output)))}</pre>"]
    elif report.status is not Status.GRADED:
        key = "rejected" if report.status is Status.REJECTED else "internal_error"
        body.append(f"<p>{e(catalogue.phrase(key, lang, reason=report.reason))}</p>")
    else:
        rows = "".join(
            f'<tr><td class="{"ok" if not p.diagnoses else "bad"}">{e(catalogue.part_title(p.id, lang))}</td>'
            f"<td>{p.score:g} / {p.max_score:g}</td>"
            f"<td>{sum(s.passed for s in p.scenarios)} / {len(p.scenarios)}</td></tr>" for p in report.parts)
        head = ("part", "points", "scenarios correct") if lang == "en" else ("項目", "点数", "正解シナリオ")
        body.append(f"<table><tr>{''.join(f'<th>{e(h)}</th>' for h in head)}</tr>{rows}</table>")
        body.append(f"<p>{e(catalogue.phrase('partial_credit', lang))}</p>")
        for p in report.parts:
            for d in p.diagnoses:
                body.append(f'<div class="d"><b>{e(d.code)}</b><br>{e(message(d, lang))}</div>')
        body.append(filmstrip(report, lang))
        pics = pictures(report, lang)
        if pics:
            body.append(f'<div class="pics">{"".join(pics)}</div>')
        if not any(p.diagnoses for p in report.parts):
            body.append(f'<p class="ok">{e(catalogue.phrase("all_correct", lang))}</p>')
        if report.program_output:
            body += [f"<p>{e(catalogue.phrase('program_output', lang, size=len(report.program_output.encode())))}</p>",
                     f"<pre>{e(report.program_output)}</pre>"]
    return (f'<!DOCTYPE html><html lang="{lang}"><head><meta charset="utf-8"><title>{e(title)}</title>'
            f"<style>{STYLE}</style></head><body>{''.join(body)}</body></html>\n")
