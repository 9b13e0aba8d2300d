"""What the instructor page shows: the recent submissions, and the class summary of
the batch mode made from every finished job (a student's latest submission only,
when they gave their name or number)."""

from __future__ import annotations

from ..batch import StoredResult
from ..class_summary import summarise
from .jobs import Job, JobStore

SUMMARY_LIMIT = 500  # the newest students' submissions the summary compares


def recent_rows(jobs: list[Job]) -> list[dict]:
    """One row a job: when, who, which file, where it is, its score and diagnosis codes."""
    rows = []
    for job in jobs:
        result = job.result or {}
        rows.append({"id": job.id, "state": job.state.value, "student": job.student, "file": job.file_name,
                     "client": job.client, "submitted_at": job.submitted_at, "finished_at": job.finished_at,
                     "status": result.get("status"), "score": result.get("score"),
                     "max_score": result.get("max_score"),
                     "diagnoses": [d["code"] for p in result.get("parts", []) for d in p["diagnoses"]]})
    return rows


def class_summary(store: JobStore, template: str) -> dict:
    """The class summary (figures, text and a self-contained page) of the finished jobs."""
    latest: dict[str, tuple[Job, bytes]] = {}
    for job, source in store.done_with_sources():
        latest[job.student or job.id] = (job, source)  # later jobs replace earlier ones
    chosen = list(latest.values())[-SUMMARY_LIMIT:]
    results = [StoredResult(job.id, job.student or "-", "", job.file_name, job.result["status"],
                            job.result["score"], job.result["max_score"], (), job.result, "")
               for job, _ in chosen]
    sources = {job.id: source.decode("utf-8", "replace") for job, source in chosen}
    summary = summarise(results, sources, template, [])
    return {"count": summary.count, "histogram": summary.histogram,
            "part_averages": [{"part": p, "average": avg, "max_score": mx} for p, avg, mx in summary.part_averages],
            "diagnoses": summary.diagnoses, "near_identical": summary.pairs,
            "text": summary.text(), "html": summary.html()}
