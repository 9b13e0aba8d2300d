"""Where the grader keeps what it builds once per content (the harness's objects, the
reference, the precompiled header, the sandbox's seccomp filter)."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Callable


def default_cache_dir() -> Path:
    """$KFGRADE_CACHE, else /var/cache/kfgrade for root (prisoner uids read the precompiled
    header there, and cannot pass /root), else ~/.cache/kfgrade."""
    if os.environ.get("KFGRADE_CACHE"):
        return Path(os.environ["KFGRADE_CACHE"])
    return Path("/var/cache/kfgrade") if os.geteuid() == 0 else Path.home() / ".cache" / "kfgrade"


def built_once(cache_dir: Path, name: str, build: Callable[[Path], None]) -> Path:
    """The folder ``cache_dir/name``, made by build(tmpdir) the first time: in a temporary
    folder beside it, renamed into place at once, so that a reader never sees half of it and
    two processes building it at the same time both end with one whole copy."""
    final = cache_dir / name
    if final.is_dir():
        return final
    cache_dir.mkdir(mode=0o755, parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=cache_dir))
    try:
        build(tmp)
        os.rename(tmp, final)
    except OSError:
        if not final.is_dir():
            raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return final
