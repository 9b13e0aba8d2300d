"""The corpus of sample submissions: tests/corpus/NAME.cpp holds the functions a
student wrote differently from the model answer; NAME.expected.json beside it the
parts that differ from full marks, with their scores and diagnosis codes."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from cpp_source import replace_functions

CORPUS_DIR = Path(__file__).parent / "corpus"
HOSTILE_DIR = Path(__file__).parent / "hostile"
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

    def source(self, substitutions: dict[str, str] | None = None) -> str:
        """The whole keyframe_sample.cpp: the model answer with the patch's functions
        (and its top-level code); ``@NAME@`` in the patch becomes substitutions[NAME]."""
        patch = self.patch.read_text(encoding="utf-8")
        for name, value in (substitutions or {}).items():
            patch = patch.replace(f"@{name}@", value)
        return replace_functions(REFERENCE.read_text(encoding="utf-8"), patch)

    def expected(self) -> dict:
        """{"status": ..., "parts": {part: {"score": x, "codes": [...]}}}."""
        return json.loads(self.expected_file.read_text(encoding="utf-8"))


def corpus_entries(folder: Path = CORPUS_DIR) -> list[CorpusEntry]:
    """Every entry of a folder (default: the corpus; tests/hostile holds the attacks), by name."""
    return [CorpusEntry(p.stem, p) for p in sorted(folder.glob("*.cpp"))]


def summary(result: dict) -> dict:
    """What an expected file records of a JSON result: status, and parts not at full marks."""
    parts = {p["id"]: {"score": p["score"], "codes": [d["code"] for d in p["diagnoses"]]}
             for p in result["parts"] if p["diagnoses"] or p["score"] != p["max_score"]}
    return {"status": result["status"], "score": result["score"], "parts": parts}
