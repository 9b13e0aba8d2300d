"""Reporters: a Report in words, for a terminal, for JSON readers, for Moodle VPL."""

from . import json_report, text, vpl

RENDERERS = {"text": text.render, "json": json_report.render, "vpl": vpl.render}

__all__ = ["RENDERERS", "json_report", "text", "vpl"]
