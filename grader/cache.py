"""Where the grader keeps what it builds once per content (the harness's objects, the
reference, the precompiled header, the sandbox's seccomp filter)."""

from __future__ import annotations

import os
from pathlib import Path


def default_cache_dir() -> Path:
    """$KFGRADE_CACHE, else /var/cache/kfgrade for root (prisoner uids read the precompiled
    header there, and cannot pass /root), else ~/.cache/kfgrade."""
    if os.environ.get("KFGRADE_CACHE"):
        return Path(os.environ["KFGRADE_CACHE"])
    return Path("/var/cache/kfgrade") if os.geteuid() == 0 else Path.home() / ".cache" / "kfgrade"
