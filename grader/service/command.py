"""`kfgrade serve`: open the sandbox, build the shared parts, resume the queue, serve; and
`kfgrade worker`: a grading node of a shared PostgreSQL queue, serving nothing."""

from __future__ import annotations

import fcntl
import os
import secrets
import sys
from pathlib import Path

from ..build import Toolchain
from ..rubric import Assignment
from ..sandbox import open_sandbox_or_refuse
from .app import ServiceConfig, create_app
from .front_door import BACKLOG, guarded_http
from .events import log_event
from .guards import SharedRateLimiter
from .jobs import JobStore
from .workers import Grading, WorkerPool

POSTGRES_SCHEMES = ("postgresql://", "postgres://")
ALIVE_EVERY_S = 5.0  # how often a node touches its --alive-file
LEASE_ENV = "KFGRADE_LEASE_S"  # the shared queue's lease, in seconds (default pg_jobs.LEASE_S)


def is_shared(queue: str | None) -> bool:
    """Whether --queue names a PostgreSQL database (else it is a SQLite file, or the default)."""
    return bool(queue) and queue.startswith(POSTGRES_SCHEMES)


def open_store(args):
    """The job store --queue names: the data folder's jobs.sqlite by default, a SQLite path,
    or a postgresql:// URL (the shared queue)."""
    if is_shared(args.queue):
        from .pg_jobs import PostgresJobStore  # psycopg, only for the shared queue

        lease = float(os.environ.get(LEASE_ENV) or 0) or None  # tests and operators may shorten it
        return PostgresJobStore(args.queue, max_queued=args.queue_limit, **({"lease_s": lease} if lease else {}))
    return JobStore(Path(args.queue) if args.queue else args.data / "jobs.sqlite", max_queued=args.queue_limit)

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

    shared = is_shared(args.queue)
    workers = args.jobs if args.workers is None else args.workers
    # a front end of the shared queue that grades nothing (--workers 0) runs no submission:
    # it needs no sandbox (its container has none of the sandbox's security options)
    sandbox = open_sandbox_or_refuse(allow_unsafe, "serve") if workers or not shared else None
    if sandbox is None and (workers or not shared):
        return 1
    if not args.data.exists():  # the queue holds every submitted program, typed name and address: its own only
        args.data.mkdir(parents=True, mode=0o700)
    lock = open(args.data / "server.lock", "w")  # held while serving: resume() takes every running job
    if not shared:  # (the shared queue resumes nothing: a dead node's jobs come back by their leases)
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            print(f"kfgrade: another kfgrade serve uses {args.data}; give this one its own --data", file=sys.stderr)
            return 1
    token, token_from = instructor_token(args.data)
    if workers:
        toolchain.reference_binary()  # build the shared parts once, before the workers race for them
    store = open_store(args)
    resumed = store.resume()
    config = ServiceConfig(data_dir=args.data, instructor_token=token, workers=workers,
                           max_queued=args.queue_limit, max_upload_bytes=args.max_upload_kib * 1024,
                           rate_per_minute=args.rate_per_minute, rate_burst=args.rate_burst)
    pool = WorkerPool(store, Grading(assignment, toolchain, sandbox), config.workers,
                      background_pictures=not args.pictures_when_opened_only)
    limiter = SharedRateLimiter(store.impatient(), args.rate_per_minute, args.rate_burst) if shared else None
    app = create_app(config, store, pool, assignment.template.read_text(encoding="utf-8"), limiter)
    where = "the shared queue" if shared else f"{resumed} unfinished jobs resumed"
    confined = sandbox.mode.value if sandbox else "no sandbox: grades nothing"
    print(f"kfgrade: serving {assignment.id} on http://{args.host}:{args.port}/ with {config.workers} workers "
          f"({confined}); {where}; instructor page /instructor, "
          f"token in {token_from}", file=sys.stderr, flush=True)
    try:
        # X-Forwarded-For is believed only from the proxies the operator names: by default
        # uvicorn believes 127.0.0.1, and anyone on the host could then choose a rate bucket.
        proxies = args.forwarded_allow_ips.strip()
        http = guarded_http(args.connections_per_client, frozenset(p.strip() for p in proxies.split(",") if p.strip()))
        uvicorn.run(app, host=args.host, port=args.port, log_level="warning", timeout_graceful_shutdown=5,
                    proxy_headers=bool(proxies), forwarded_allow_ips=proxies or "", http=http, backlog=BACKLOG)
    finally:
        store.close()
        lock.close()
    return 0


def run_worker(args, assignment: Assignment, toolchain: Toolchain, allow_unsafe: bool) -> int:
    """A grading node: take jobs from the shared queue until SIGTERM or SIGINT."""
    import signal
    import threading

    if not is_shared(args.queue):
        print("kfgrade: worker takes jobs from a shared queue: --queue postgresql://...", file=sys.stderr)
        return 2
    sandbox = open_sandbox_or_refuse(allow_unsafe, "grade")
    if sandbox is None:
        return 1
    toolchain.reference_binary()
    store = open_store(args)
    pool = WorkerPool(store, Grading(assignment, toolchain, sandbox), args.jobs,
                      background_pictures=not args.pictures_when_opened_only)
    stop = threading.Event()

    def on_signal(signum, _frame):
        if stop.is_set():  # a second signal: stop now (the leases give the jobs back)
            log_event("stopped_at_once", node=pool.node, signal=signal.Signals(signum).name,
                      running=",".join(pool.running_jobs()) or "-")
            os._exit(128 + signum)
        stop.set()

    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, on_signal)
    # the first line says what the node is; its events (a sweep's at its start) come after it
    print(f"kfgrade: grading {assignment.id} from the shared queue with {args.jobs} workers ({sandbox.mode.value}), "
          f"node {pool.node}", file=sys.stderr, flush=True)
    pool.start()
    if args.alive_file is not None:
        args.alive_file.touch()
    while not stop.wait(ALIVE_EVERY_S):
        if args.alive_file is not None and pool.alive():
            args.alive_file.touch()
    pool.stop(wait_s=10.0)  # the running jobs given back before the store closes
    store.close()
    return 0
