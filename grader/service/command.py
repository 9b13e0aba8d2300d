"""`kfgrade serve`: open the sandbox, build the shared parts, resume the queue, serve."""

from __future__ import annotations

import fcntl
import os
import secrets
import sys
from pathlib import Path

from ..build import Toolchain
from ..rubric import Assignment
from ..sandbox import SandboxUnavailable, open_sandbox
from .app import ServiceConfig, create_app
from .jobs import JobStore
from .workers import Grading, WorkerPool

TOKEN_ENV = "KFGRADE_INSTRUCTOR_TOKEN"


def instructor_token(data_dir: Path) -> tuple[str, str]:
    """The instructor's token and where it comes from: $KFGRADE_INSTRUCTOR_TOKEN, else a
    file in the data folder, made (readable by its owner only) the first time."""
    if os.environ.get(TOKEN_ENV):
        return os.environ[TOKEN_ENV], f"${TOKEN_ENV}"
    path = data_dir / "instructor-token"
    if not path.exists():
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        with os.fdopen(fd, "w") as f:
            f.write(secrets.token_urlsafe(24) + "\n")
    return path.read_text().strip(), str(path)


def run(args, assignment: Assignment, toolchain: Toolchain, allow_unsafe: bool) -> int:
    """Serve until stopped; exit 1 if submissions could not be confined."""
    import uvicorn  # the web stack, only for this command

    try:
        sandbox = open_sandbox(allow_unsafe)
    except SandboxUnavailable as e:
        print(f"kfgrade: refusing to serve without a sandbox: {e}", file=sys.stderr)
        return 1
    args.data.mkdir(parents=True, exist_ok=True)
    lock = open(args.data / "server.lock", "w")  # held while serving: resume() takes every running job
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        print(f"kfgrade: another kfgrade serve uses {args.data}; give this one its own --data", file=sys.stderr)
        return 1
    token, token_from = instructor_token(args.data)
    toolchain.reference_binary()  # build the shared parts once, before the workers race for them
    store = JobStore(args.data / "jobs.sqlite", max_queued=args.queue_limit)
    resumed = store.resume()
    config = ServiceConfig(data_dir=args.data, instructor_token=token, workers=args.jobs,
                           max_queued=args.queue_limit, max_upload_bytes=args.max_upload_kib * 1024,
                           rate_per_minute=args.rate_per_minute, rate_burst=args.rate_burst)
    pool = WorkerPool(store, Grading(assignment, toolchain, sandbox), config.workers)
    app = create_app(config, store, pool, assignment.template.read_text(encoding="utf-8"))
    print(f"kfgrade: serving {assignment.id} on http://{args.host}:{args.port}/ with {config.workers} workers "
          f"({sandbox.mode.value}); {resumed} unfinished jobs resumed; instructor page /instructor, "
          f"token in {token_from}", file=sys.stderr, flush=True)
    try:
        # X-Forwarded-For is believed only from the proxies the operator names: by default
        # uvicorn believes 127.0.0.1, and anyone on the host could then choose a rate bucket.
        proxies = args.forwarded_allow_ips.strip()
        uvicorn.run(app, host=args.host, port=args.port, log_level="warning", timeout_graceful_shutdown=5,
                    proxy_headers=bool(proxies), forwarded_allow_ips=proxies or "")
    finally:
        store.close()
        lock.close()
    return 0
