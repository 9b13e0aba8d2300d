"""What the service decides about a job, or notices of its database, one line each on
stderr, for an operator to grep: `kfgrade event=NAME job=ID worker=NAME ...` (key=value;
a value with spaces or quotes is JSON-quoted).

Events: claimed, taken_over (a claim of a job whose node's lease ran out), finished,
discarded (a result not stored, and why), given_back (and why), give_back_failed,
store_failed, child_died, child_not_started, database_lost, database_back, stopping, stopped, stopped_at_once,
pictures_drawn and pictures_failed (a report's pictures, after its verdict: how=wanted, background or
"graded again"), swept_left_folders (at a start: the folders of gradings killed before they ended,
removed)."""

from __future__ import annotations

import json
import re
import sys
import threading

_PLAIN = re.compile(r"[A-Za-z0-9_.:/@+-]+")
_LOCK = threading.Lock()


def _value(value: object) -> str:
    text = str(value).lower() if isinstance(value, bool) else str(value)
    return text if _PLAIN.fullmatch(text) else json.dumps(text, ensure_ascii=False)


def log_event(event: str, **fields: object) -> None:
    """One event line (fields in the order given; None ones left out)."""
    line = " ".join(["kfgrade", f"event={event}"] + [f"{k}={_value(v)}" for k, v in fields.items() if v is not None])
    with _LOCK:
        print(line, file=sys.stderr, flush=True)
