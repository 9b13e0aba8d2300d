"""Load on the grading service: N students press the button at once.

    .venv/bin/python bench/load.py [--count 40] [--concurrency 40] [--workers 2] [--queue-limit 200]
    .venv/bin/python bench/load.py --queue postgresql://USER@HOST:PORT/DB   (or --queue throwaway)

Starts `kfgrade serve` on 127.0.0.1 over a fresh data folder, then COUNT clients
(CONCURRENCY at a time) each post a submission (the model answer and corpus
mistakes in turn), honour 429's Retry-After, and poll until their job is done, each on a
connection it keeps, as a browser does.
With --open-reports, each client then opens its report until it is whole, as the student
page does (the pictures are drawn when a report is opened); the latency is still submit ->
done, the throughput counts the pictures' time too.
Prints throughput and latency (submit -> done), and checks against the server's
SQLite file that every accepted job was done, and done once. Exit 1 if not.

With --queue, three rounds side by side in one run, the same submissions each: the
embedded default (one `kfgrade serve --jobs 2`), then the shared PostgreSQL queue with a
front end (`--workers 0`) and 2 grading nodes of 1 job each, then 1 node of 2 jobs; the
throughput of each, and the shared queue's cost against the embedded default at the same
number of workers. `--queue throwaway` starts a PostgreSQL cluster of its own for it
(tests/throwaway_postgres.py); a given database has its kfgrade tables emptied per round.
"""

from __future__ import annotations

import argparse
import sqlite3
import statistics
import sys
import tempfile
import threading
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

PROJECT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(PROJECT / "tests"))

import httpx  # noqa: E402
from service_server import Server, submit, wait_done  # noqa: E402
from test_service_api import REFERENCE, corpus_source  # noqa: E402

POLL_S = 0.7  # how often a client asks after its job, as the student page does
MIX = ("slerp_long_path", "euler_no_yaw_wrap", "bezier_no_third", "hermite_swapped_basis",
       "compile_error_missing_semicolon")


def sources() -> list[bytes]:
    """What the clients post, in turn."""
    return [REFERENCE.read_bytes()] + [corpus_source(name) for name in MIX]


def open_report(url: str, job_id: str, http: httpx.Client) -> None:
    """Open the report as the student page does, until it is whole (a page whose pictures are
    still to draw reloads itself every 3 s)."""
    while 'http-equiv="refresh"' in http.get(f"{url}/api/submissions/{job_id}/report?embedded=true").text:
        time.sleep(3)


def one_client(url: str, source: bytes, refusals: Counter, lock: threading.Lock,
               open_reports: bool = False) -> tuple[str, float, float]:
    """Post (again after Retry-After while refused), wait for the result: id, latency, score.
    A student's browser keeps its connection: so does each client here (a new connection a
    poll cost this process 23 ms of CPU each, most of a core at 40 clients, taken from the
    gradings it measures)."""
    start = time.monotonic()
    with httpx.Client(timeout=30) as http:
        while True:
            answer = submit(url, source, client=http)
            if answer.status_code == 202:
                break
            if answer.status_code != 429:
                raise RuntimeError(f"unexpected {answer.status_code}: {answer.text}")
            with lock:
                refusals[answer.json()["error"]] += 1
            time.sleep(float(answer.headers["retry-after"]))
        job_id = answer.json()["id"]
        view = wait_done(url, job_id, timeout_s=1800, every_s=POLL_S, client=http)
        waited = time.monotonic() - start
        if open_reports:
            open_report(url, job_id, http)
    return job_id, waited, view["result"]["score"]


def check(data: Path, accepted: list[str]) -> list[str]:
    """Problems: accepted jobs not done, or done more than once, or done and never accepted."""
    with sqlite3.connect(data / "jobs.sqlite") as db:
        states = dict(db.execute("SELECT id, state FROM jobs").fetchall())
        done = Counter(r[0] for r in db.execute("SELECT job_id FROM completions"))
    problems = _lost_or_repeated(states, done, accepted)
    problems += [f"done but never accepted: {i}" for i in set(done) - set(accepted)]
    return problems


def shared_check(url: str, accepted: list[str]) -> list[str]:
    """check(), against the shared queue's database (a finish discarded after a lease ran out
    is expected there, when a node was slow: only results taken count)."""
    import psycopg

    with psycopg.connect(url) as conn:
        states = dict(conn.execute("SELECT id, state FROM jobs").fetchall())
        done = Counter(r[0] for r in conn.execute("SELECT job_id FROM completions WHERE accepted").fetchall())
    return _lost_or_repeated(states, done, accepted)


def _lost_or_repeated(states: dict[str, str], done: Counter, accepted: list[str]) -> list[str]:
    """Accepted jobs not done; jobs whose completions are not exactly one."""
    problems = [f"lost: {i} ({states.get(i)})" for i in accepted if states.get(i) != "done"]
    return problems + [f"done {n} times: {i}" for i, n in done.items() if n != 1]


def p95(sorted_values: list[float]) -> float:
    """The 95th percentile of sorted values (the nearest rank below)."""
    return sorted_values[int(0.95 * (len(sorted_values) - 1))]


def print_problems(problems: list[str]) -> None:
    for p in problems:
        print(f"  PROBLEM: {p}")
    print("  every accepted job done exactly once" if not problems else f"  {len(problems)} problems")


def _round(url: str, files: list[bytes], count: int, concurrency: int) -> tuple[float, list[float], list[str]]:
    """One timed round, after a warm-up job a worker (a worker's first job finds its grading
    process still warming, and its caches cold: not what a queue costs). Returns wall,
    latencies and the ids."""
    refusals: Counter = Counter()
    lock = threading.Lock()
    with ThreadPoolExecutor(max_workers=2) as pool:
        warm = list(pool.map(lambda n: one_client(url, files[n], refusals, lock), range(2)))
    start = time.monotonic()
    with ThreadPoolExecutor(max_workers=concurrency) as pool:
        outcomes = list(pool.map(lambda n: one_client(url, files[n % len(files)], refusals, lock), range(count)))
    ids = [i for i, _, _ in warm + outcomes]
    return time.monotonic() - start, sorted(latency for _, latency, _ in outcomes), ids


KINDS = (("embedded SQLite, 1 process of 2 workers", None),
         ("shared PostgreSQL, 2 nodes of 1 job", [1, 1]),
         ("shared PostgreSQL, 1 node of 2 jobs", [2]))


def claim_gaps(rows: list[tuple[str, float, float]]) -> tuple[list[float], list[float]]:
    """The queue's own cost, from the database's own times: for each worker, the gap between a
    job's completion and its next claim (claim-to-claim minus the grading), and the gradings
    (claim to completion). ``rows``: (worker, claimed at, completed at) of accepted completions."""
    by_worker: dict[str, list[tuple[float, float]]] = {}
    for worker, claimed, completed in rows:
        by_worker.setdefault(worker, []).append((claimed, completed))
    gaps, gradings = [], []
    for jobs in by_worker.values():
        jobs.sort()
        gradings += [done - claimed for claimed, done in jobs]
        gaps += [nxt[0] - prev[1] for prev, nxt in zip(jobs, jobs[1:]) if nxt[0] >= prev[1]]
    return gaps, gradings


def _embedded_round(folder: Path, files, count: int, concurrency: int):
    with Server(folder, ("--jobs", "2", "--rate-per-minute", "0")) as server:
        wall, latencies, ids = _round(server.url, files, count, concurrency)
    with sqlite3.connect(folder / "jobs.sqlite") as db:
        rows = db.execute("SELECT c.worker, j.started_at, c.at FROM completions c JOIN jobs j ON j.id = c.job_id "
                          "WHERE c.accepted").fetchall()
    return wall, latencies, check(folder, ids), claim_gaps(rows)


def _shared_round(folder: Path, url: str, nodes: list[int], files, count: int, concurrency: int):
    import psycopg
    from grading_node import GradingNode

    with psycopg.connect(url, autocommit=True) as conn:  # each round on empty tables (the program remakes them)
        conn.execute("DROP TABLE IF EXISTS jobs, completions, rate_buckets")
    front = Server(folder, ("--queue", url, "--workers", "0", "--rate-per-minute", "0")).start()
    workers = [GradingNode(url, jobs) for jobs in nodes]  # each ready: its sandbox open, the reference built
    try:
        wall, latencies, ids = _round(front.url, files, count, concurrency)
    finally:
        for w in workers:
            w.stop()
        front.stop()
    with psycopg.connect(url) as conn:
        rows = conn.execute("SELECT c.worker, j.started_at, c.at FROM completions c JOIN jobs j ON j.id = c.job_id "
                            "WHERE c.accepted").fetchall()
    return wall, latencies, shared_check(url, ids), claim_gaps(rows)


def compare_queues(args, files: list[bytes]) -> int:
    """The embedded default against the shared queue with 2 nodes of 1 job and 1 node of 2,
    the rounds interleaved --repeat times (a shared machine drifts: each kind gets early and
    late turns), each kind's median wall time compared."""
    from throwaway_postgres import ThrowawayPostgres

    cluster = ThrowawayPostgres().start() if args.queue == "throwaway" else None
    url = cluster.url if cluster else args.queue
    concurrency = args.concurrency or args.count
    walls: dict[str, list[float]] = {label: [] for label, _ in KINDS}
    latencies: dict[str, list[float]] = {label: [] for label, _ in KINDS}
    gaps: dict[str, list[float]] = {label: [] for label, _ in KINDS}
    gradings: dict[str, list[float]] = {label: [] for label, _ in KINDS}
    problems = []
    try:
        with tempfile.TemporaryDirectory(prefix="kfgrade-load-") as tmp:
            for turn in range(args.repeat):
                order = KINDS if turn % 2 == 0 else KINDS[::-1]
                for label, nodes in order:
                    folder = Path(tmp) / f"{turn}-{len(walls[label])}-{'embedded' if nodes is None else 'front'}"
                    if nodes is None:
                        wall, lat, found, (gap, graded) = _embedded_round(folder, files, args.count, concurrency)
                    else:
                        wall, lat, found, (gap, graded) = _shared_round(folder, url, nodes, files, args.count,
                                                                        concurrency)
                    gaps[label] += gap
                    gradings[label] += graded
                    walls[label].append(wall)
                    latencies[label] += lat
                    problems += found
    finally:
        if cluster:
            cluster.remove()
    base = statistics.median(walls[KINDS[0][0]])
    print(f"{args.count} submissions a round, {concurrency} clients at once, 2 workers in every round, "
          f"{args.repeat} rounds of each kind, interleaved")
    for label, _ in KINDS:
        wall, lat = statistics.median(walls[label]), sorted(latencies[label])
        print(f"  {label:42s} {args.count / wall * 60:6.1f} a minute  median latency "
              f"{statistics.median(lat):5.1f} s  p95 {p95(lat):5.1f} s  "
              f"cost {wall / base - 1:+6.1%}  (walls {', '.join(f'{w:.1f}' for w in walls[label])} s)")
    print("the queue's own cost a job, in the database (a worker's completion to its next claim), "
          "against a grading (claim to completion), medians:")
    for label, _ in KINDS:
        if gaps[label] and gradings[label]:
            gap, graded = statistics.median(gaps[label]), statistics.median(gradings[label])
            print(f"  {label:42s} gap {gap * 1000:6.1f} ms  grading {graded:5.2f} s  "
                  f"gap/grading {gap / graded:6.2%} (target under 5%)")
    print_problems(problems)
    return 1 if problems else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=40)
    parser.add_argument("--concurrency", type=int, default=None, help="clients at once (default: count)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--queue-limit", type=int, default=200)
    parser.add_argument("--queue", default=None, help="postgresql://... (or 'throwaway'): compare the queues")
    parser.add_argument("--repeat", type=int, default=3, help="with --queue: rounds of each kind, interleaved")
    parser.add_argument("--open-reports", action="store_true",
                        help="each client opens its report when done, as the student page does, until it is whole")
    args = parser.parse_args(argv)
    if args.queue:
        return compare_queues(args, sources())
    files = sources()
    refusals: Counter = Counter()
    lock = threading.Lock()
    with tempfile.TemporaryDirectory(prefix="kfgrade-load-") as tmp:
        data = Path(tmp)
        with Server(data, ("--jobs", str(args.workers), "--queue-limit", str(args.queue_limit),
                           "--rate-per-minute", "0")) as server:
            start = time.monotonic()
            with ThreadPoolExecutor(max_workers=args.concurrency or args.count) as pool:
                outcomes = list(pool.map(lambda n: one_client(server.url, files[n % len(files)], refusals, lock,
                                                              args.open_reports), range(args.count)))
            wall = time.monotonic() - start
            counts = httpx.get(server.url + "/api/health").json()["counts"]
        problems = check(data, [job_id for job_id, _, _ in outcomes])
    latencies = sorted(latency for _, latency, _ in outcomes)
    expected = [None] * len(files)
    for n, (_, _, score) in enumerate(outcomes):
        if expected[n % len(files)] is None:
            expected[n % len(files)] = score
        elif expected[n % len(files)] != score:
            problems.append(f"the same file scored {score} and {expected[n % len(files)]}")
    print(f"{args.count} submissions, {args.concurrency or args.count} clients at once, {args.workers} workers, "
          f"queue limit {args.queue_limit}")
    print(f"  wall {wall:.1f} s, throughput {args.count / wall * 60:.1f} a minute ({wall / args.count:.2f} s each)")
    print(f"  latency submit->done: median {statistics.median(latencies):.1f} s, "
          f"p95 {p95(latencies):.1f} s, max {latencies[-1]:.1f} s")
    print(f"  refused with 429 and retried: {sum(refusals.values())} {dict(refusals) or ''}")
    print(f"  server counts at the end: {counts}")
    print_problems(problems)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
