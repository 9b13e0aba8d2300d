"""The corpus of sample submissions: tests/corpus/NAME.cpp holds the functions a
student wrote differently from the model answer; NAME.expected.json beside it the
parts that differ from full marks, with their scores and diagnosis codes."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from cpp_source import replace_functions

CORPUS_DIR = Path(__file__).parent / "corpus"
REFERENCE = Path(__file__).parent.parent / "reference" / "keyframe_sample.cpp"


@dataclass(frozen=True)
class CorpusEntry:
    """One sample submission and what should happen to it."""

    name: str
    patch: Path

    @property
    def expected_file(self) -> Path:
        """NAME.expected.json."""
        return self.patch.with_suffix(".expected.json")

    def source(self) -> str:
        """The whole keyframe_sample.cpp: the model answer with the patch's functions."""
        return replace_functions(REFERENCE.read_text(encoding="utf-8"), self.patch.read_text(encoding="utf-8"))

    def expected(self) -> dict:
        """{"status": ..., "parts": {part: {"score": x, "codes": [...]}}}."""
        return json.loads(self.expected_file.read_text(encoding="utf-8"))


def corpus_entries() -> list[CorpusEntry]:
    """Every entry, by name."""
    return [CorpusEntry(p.stem, p) for p in sorted(CORPUS_DIR.glob("*.cpp"))]


def summary(result: dict) -> dict:
    """What an expected file records of a JSON result: status, and parts not at full marks."""
    parts = {p["id"]: {"score": p["score"], "codes": [d["code"] for d in p["diagnoses"]]}
             for p in result["parts"] if p["diagnoses"] or p["score"] != p["max_score"]}
    return {"status": result["status"], "score": result["score"], "parts": parts}
