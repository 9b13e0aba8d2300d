"""The catalogue is complete: every diagnosis a mutant can give, and every entry, has its
words and a title in both languages; the Japanese uses the CG word モデル and no stray
half-width space after a sentence. (Broken copy tried: a mutant registered under a kind
with no entry, and a title removed, each fail here.)"""

from __future__ import annotations

import re

from conftest import PROJECT
from grader import catalogue

MUTANTS = re.findall(r'\{"(\w+)", "(\w+)(?:~\w+)?", \w+\}', (PROJECT / "reference" / "mutants.cpp").read_text())


def test_every_mutant_kind_has_words_and_a_title():
    assert len(MUTANTS) > 30
    for part, kind in MUTANTS:
        code = f"{part}.{kind}"
        assert catalogue.what(code, "ja") and catalogue.what(code, "en"), code
        assert catalogue.title(code, "ja") and catalogue.title(code, "en"), code


def test_every_entry_has_a_title_and_every_title_an_entry():
    assert set(catalogue.CATALOGUE) == set(catalogue.TITLES)


def test_japanese_words():
    texts = [e.what_ja + e.hint_ja for e in catalogue.CATALOGUE.values()]
    texts += [ja for _, ja in (*catalogue.TITLES.values(), *catalogue.PHRASES.values(), *catalogue.PATTERNS.values(),
                               *catalogue.FAILURES.values(), *catalogue.STATUS_TITLES.values())]
    for text in texts:
        assert "模型" not in text, text
        assert not re.search(r"[。、：]\s", text), text
    for e in catalogue.CATALOGUE.values():
        assert re.search(r"[ぁ-んァ-ン一-龯]", e.what_ja), e.what_ja


def test_every_public_scenario_has_words_in_both_languages():
    """A list of the hardest scenarios names each in words, not by its identifier alone
    (broken copy tried: a scenario added to scenarios.toml without its title)."""
    from grader.rubric import ASSIGNMENTS_DIR
    from grader.scenarios import load_scenarios

    book = load_scenarios(ASSIGNMENTS_DIR / "scenarios.toml")
    names = set(book.functions) | set(book.playbacks)
    assert names == set(catalogue.SCENARIO_TITLES)
    assert catalogue.scenario_title("big_turns", "ja") == "big_turns（キー間の回転が 125〜140°）"
    assert catalogue.scenario_title("random_7", "en") == "random_7"
