"""Reporters: a Report in words, for a terminal, for JSON readers, for Moodle VPL, as a web page."""

from . import html_report, json_report, text, vpl

RENDERERS = {"text": text.render, "json": json_report.render, "vpl": vpl.render, "html": html_report.render}

__all__ = ["RENDERERS", "html_report", "json_report", "text", "vpl"]
