"""What the instructor page shows: the recent submissions, and the class summary of
the batch mode made from every finished job.

A name typed on the student page is not an identity: anyone can type anyone's. So
every view marks a typed name as unverified, and the summary keeps a typed name's
latest submission per client address, never letting one from elsewhere replace it;
a verified record (none can exist yet) is never replaced by a typed one."""

from __future__ import annotations

import asyncio
import threading
import unicodedata
import time
from concurrent.futures import Future, ThreadPoolExecutor

from .. import catalogue
from ..batch.similarity import MAX_COMPARED_BYTES
from ..batch.store import StoredResult
from ..batch.summary import summarise
from .jobs import Job, JobStore

SUMMARY_LIMIT = 500  # the newest students' submissions the summary compares
SUMMARY_FRESH_S = 5.0  # a summary this young is answered again rather than made anew
UNVERIFIED = "(typed name, unverified)"


def recent_rows(jobs: list[Job], lang: str = "en") -> list[dict]:
    """One row a job: when, who, which file, where it is, its score and diagnosis codes (and
    their titles, in ``lang``: the instructor's, whatever the student's)."""
    rows = []
    for job in jobs:
        result = job.result or {}
        rows.append({"id": job.id, "state": job.state.value, "student": job.student, "verified": job.verified,
                     "shown_as": shown_name(job), "file": job.file_name,
                     "client": job.client, "submitted_at": job.submitted_at, "finished_at": job.finished_at,
                     "status": result.get("status"), "score": result.get("score"),
                     "max_score": result.get("max_score"), "status_title": result.get("status_title"),
                     "diagnoses": [d["code"] for p in result.get("parts", []) for d in p["diagnoses"]],
                     "diagnosis_titles": list(dict.fromkeys(
                         catalogue.phrase("diagnosis_heading", lang, part=catalogue.part_title(p["id"], lang),
                                          title=catalogue.diagnosis_title(d["code"], lang, d.get("title", "")))
                         for p in result.get("parts", []) for d in p["diagnoses"]))})
    return rows


def shown_name(job: Job) -> str:
    """The name as an instructor view shows it: a typed one says that it is unverified."""
    if not job.student:
        return "-"
    return job.student if job.verified else f"{job.student} {UNVERIFIED}"


def same_name(name: str) -> str:
    """A typed name as one student's, whatever its case, width and spaces ("S0001 " and
    "ｓ0001" are "s0001")."""
    return "".join(unicodedata.normalize("NFKC", name).casefold().split())


def summary_key(job: Job) -> tuple:
    """Whose line of the summary a job is: a verified student's, or a typed name's (same_name)
    from one client address (so a submission from elsewhere under the same name is a line of
    its own); an anonymous job is a line of its own."""
    if job.verified:
        return ("verified", same_name(job.student))
    if job.student:
        return ("typed", same_name(job.student), job.client)
    return ("anonymous", job.id)


def author(job: Job) -> tuple | None:
    """Who a job's program is taken to be by, for the near-identical pairs: no one known for an
    anonymous job (it is in no pair); else its line of the summary (summary_key: one student's
    tries from one browser are no copy; the same name from another address, or another name
    from the same lab's address, may be one)."""
    return summary_key(job) if job.student else None


def class_summary(store: JobStore, template: str, lang: str = "en") -> dict:
    """The class summary (figures, text and a self-contained page) of the finished jobs."""
    latest: dict[tuple, tuple[Job, bytes]] = {}
    for job, source in store.done_with_sources(MAX_COMPARED_BYTES):
        latest[summary_key(job)] = (job, source)  # a later job of the same line replaces an earlier one
    chosen = list(latest.values())[-SUMMARY_LIMIT:]
    clients: dict[str, set[str]] = {}
    for job, _ in chosen:
        if job.student and not job.verified:
            clients.setdefault(same_name(job.student), set()).add(job.client)
    results = [StoredResult(job.id, _summary_name(job, clients, lang), "", job.file_name, job.result["status"],
                            job.result["score"], job.result["max_score"], (), job.result, "")
               for job, _ in chosen]
    sources = {job.id: source.decode("utf-8", "replace") for job, source in chosen}
    notes = [catalogue.summary_word("typed_unverified", lang)] if clients else []
    notes += [catalogue.summary_word("many_addresses", lang, name=name, count=len(addresses))
              for name, addresses in sorted(clients.items()) if len(addresses) > 1]
    authors = {job.id: author(job) for job, _ in chosen}
    links = {job.id: f"/api/submissions/{job.id}/report" for job, _ in chosen}
    summary = summarise(results, sources, template, notes, lang, links, authors=authors, links_open_apart=True)
    return {"count": summary.count, "histogram": summary.histogram,
            "part_averages": [{"part": p, "average": avg, "max_score": mx} for p, avg, mx in summary.part_averages],
            "diagnoses": summary.diagnoses, "near_identical": summary.pairs,
            "text": summary.text(), "html": summary.html()}


def _summary_name(job: Job, clients: dict[str, set[str]], lang: str) -> str:
    """A job's name in the summary: the name (typed ones are said to be unverified once, in a
    note), "anonymous", and the address where one typed name came from several."""
    if not job.student:
        return catalogue.summary_word("anonymous", lang)
    if not job.verified and len(clients.get(same_name(job.student), ())) > 1:
        return catalogue.summary_word("from_address", lang, name=job.student, client=job.client)
    return job.student


class SummaryMaker:
    """The class summary, made off the request path: in one thread of its own, one at a time
    (a request that comes while one is being made waits for that one, without holding a
    thread of the server's), and answered again while it is younger than SUMMARY_FRESH_S.
    Forty instructor pages asking at once cost one summary, and nothing else waits for it."""

    def __init__(self, make):
        self._make = make  # lang -> the summary
        self._thread = ThreadPoolExecutor(max_workers=1, thread_name_prefix="class-summary")
        self._lock = threading.Lock()
        self._made: dict[str, tuple[float, Future]] = {}  # lang -> (when it was asked for, the summary)

    async def get(self, lang: str) -> dict:
        """The summary in ``lang``: a fresh one, or the one being made."""
        with self._lock:
            asked, made = self._made.get(lang, (0.0, None))
            if made is None or (made.done() and (time.monotonic() - asked > SUMMARY_FRESH_S
                                                 or made.exception() is not None)):
                made = self._thread.submit(self._make, lang)
                self._made[lang] = (time.monotonic(), made)
        return await asyncio.wrap_future(made)

    def close(self) -> None:
        """Stop making summaries (one under way is finished)."""
        self._thread.shutdown(wait=False, cancel_futures=True)
