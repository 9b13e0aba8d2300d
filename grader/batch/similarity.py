"""Near-identical submissions: each participant's own code (the template's left out),
as shingles of normalised tokens, and every pair at least NEAR_IDENTICAL alike."""

from __future__ import annotations

import itertools
import math
import re
import time
from collections import Counter, defaultdict

TOKEN = re.compile(r"[A-Za-z_]\w*|\d+(?:\.\d*)?(?:[eE][-+]?\d+)?f?|\S")
KEYWORDS = set("""auto bool break case char const continue default do double else enum extern float for if int long
return short signed sizeof static struct switch typedef unsigned void volatile while class namespace new delete
template typename using std glm vec3 mat3 mat4 quat""".split())
SHINGLE = 10
NEAR_IDENTICAL = 0.9
MAX_SOURCE_CHARS = 64 << 10  # of each file compared (the assignment's file is about 10 kB)
MAX_TOKENS = 12_000  # of each file compared (the assignment's file has about 3,000)
COMPARE_SECONDS = 8.0  # the most the comparison of a class may take; then it stops, and says so
MAX_PAIRS = 1000  # pairs kept, most similar first


class Pairs(list):
    """The near-identical pairs, most similar first; ``complete`` is False when the
    comparison stopped at its time limit (the pairs found by then)."""

    complete: bool = True


def normalised_tokens(source: str) -> list[str]:
    """Tokens without comments and whitespace, every identifier but keywords and GLM's names as 'ID'
    (of the first MAX_SOURCE_CHARS; an unclosed comment runs to the end, as it does for g++)."""
    source = re.sub(r"//[^\n]*|/\*.*?(?:\*/|\Z)", " ", source[:MAX_SOURCE_CHARS], flags=re.S)
    tokens = itertools.islice(TOKEN.finditer(source), MAX_TOKENS)
    return [t if not (t[0].isalpha() or t[0] == "_") or t in KEYWORDS else "ID" for t in (m[0] for m in tokens)]


def shingles(tokens: list[str]) -> set[int]:
    """Hashes of every run of SHINGLE tokens."""
    return {hash(tuple(tokens[i:i + SHINGLE])) for i in range(max(0, len(tokens) - SHINGLE + 1))}


def near_identical(sources: dict[str, str], template: str, seconds: float = COMPARE_SECONDS) -> Pairs:
    """Pairs of participants whose own code (what is not the template's) is near-identical:
    Jaccard similarity of their shingles at least NEAR_IDENTICAL, most similar first."""
    given = shingles(normalised_tokens(template))
    own = {pid: shingles(normalised_tokens(text)) - given for pid, text in sources.items()}
    return similar_pairs({pid: s for pid, s in own.items() if len(s) >= 20}, seconds=seconds)  # less: too little


def similar_pairs(sets: dict[str, set[int]], threshold: float = NEAR_IDENTICAL,
                  seconds: float | None = None) -> Pairs:
    """Every pair of sets with a Jaccard similarity of at least threshold (the MAX_PAIRS most
    similar), without comparing every pair (a class of n would take n^2/2): identical sets
    are compared once, as one, and the others by prefix filtering (Bayardo et al., "Scaling
    up all pairs similarity search", 2007). Two such sets share at least threshold x the
    larger's size, so, with every set's elements ordered rarest first, the first
    n - ceil(threshold x n) + 1 elements of each must meet; and a set is compared only with
    sets of at least threshold x its size. Exact: the same pairs as comparing all of them,
    unless ``seconds`` run out first (then ``complete`` is False)."""
    copies: dict[frozenset, list[str]] = defaultdict(list)
    for pid in sorted(sets):
        copies[frozenset(sets[pid])].append(pid)
    members = {group[0]: group for group in copies.values()}  # each distinct set by its first holder
    found = _distinct_pairs({first: sets[first] for first in members}, threshold,
                            None if seconds is None else time.monotonic() + seconds)
    pairs = [(*sorted(pair), 1.0) for group in members.values() for pair in itertools.combinations(group, 2)]
    pairs += [(*sorted((x, y)), similarity) for a, b, similarity in found for x in members[a] for y in members[b]]
    result = Pairs(sorted(pairs, key=lambda p: (-p[2], p[0], p[1]))[:MAX_PAIRS])
    result.complete = found.complete
    return result


def _distinct_pairs(sets: dict[str, set[int]], threshold: float, deadline: float | None) -> Pairs:
    """similar_pairs' prefix filtering, until ``deadline`` (time.monotonic())."""
    found = Pairs()
    frequency = Counter(e for s in sets.values() for e in s)
    seen: dict[int, list[str]] = defaultdict(list)  # element -> the sets (so far) with it in their prefix
    for pid in sorted(sets, key=lambda p: (len(sets[p]), p)):  # the smaller first: each meets only those before
        if deadline is not None and time.monotonic() > deadline:
            found.complete = False
            break
        mine = sets[pid]
        size = len(mine)
        least = threshold * size - 1e-9  # the least size, and shared count, of a match (rounding in its favour)
        candidates = set()
        for element in sorted(mine, key=lambda e: (frequency[e], e))[:size - math.ceil(least) + 1]:
            candidates.update(other for other in seen[element] if len(sets[other]) >= least)
            seen[element].append(pid)
        for other in candidates:
            shared = len(mine & sets[other])
            similarity = shared / (size + len(sets[other]) - shared)
            if similarity >= threshold:
                found.append((pid, other, round(similarity, 3)))
    return found
