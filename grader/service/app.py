"""The HTTP API and the two pages (FastAPI). Handlers only accept, queue and read:
grading happens in the worker pool, whose results they read from the job store."""

from __future__ import annotations

import contextlib
import hmac
import json
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from fastapi import FastAPI, File, Form, Header, Request, UploadFile
from fastapi.exceptions import RequestValidationError
from fastapi.responses import HTMLResponse, JSONResponse
from starlette.exceptions import HTTPException
from starlette.concurrency import run_in_threadpool

from .. import catalogue
from ..reporters import html_report, viewer
from .front_door import client_bucket
from .guards import DATABASE_RETRY_AFTER_S, BodyLimit, RateLimiter, SubmissionRateLimit, retry_after
from .instructor import SummaryMaker, class_summary, recent_rows
from .jobs import Job, JobState, JobStore, NewJob, Pictures, QueueFull, StoreUnavailable
from .workers import WorkerPool

SUBMISSIONS = "/api/submissions"
# The report's own policy (html_report.POLICY, with the 3D view's script by its hash), sent
# as a header too.
REPORT_POLICY = html_report.POLICY + (f"; script-src {viewer.script_hash()}" if viewer.script_hash() else "")


@dataclass(frozen=True)
class ServiceConfig:
    """How the service is run (the options of `kfgrade serve`)."""

    data_dir: Path
    instructor_token: str
    workers: int = 2
    max_queued: int = 200
    max_upload_bytes: int = 2 * 1024 * 1024
    rate_per_minute: float = 12.0  # submissions a client, on average; 0 for no limit
    rate_burst: int = 6
    stop_wait_s: float = 30.0


def _page(name: str) -> str:
    return resources.files("grader.service").joinpath("pages", name).read_text(encoding="utf-8")


def _lang(form_lang: str | None, accept: str | None) -> str:
    if form_lang in catalogue.LANGS:
        return form_lang
    return "ja" if (accept or "").lower().startswith("ja") else "en"


# NUL, C0, C1, line and direction marks, and the lone surrogates undecodable bytes become
# and the invisible ones (zero-width, direction marks, the Arabic letter mark, the BOM)
CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f\u061c\u200b-\u200f\u2028-\u202e\u2060-\u2069\ufeff\ud800-\udfff]")
JOB_ID = re.compile(r"[A-Za-z0-9_-]{1,64}")  # what secrets.token_urlsafe gives: anything else is no job


def clean_text(text: str | None, limit: int) -> str:
    """A name as the service stores it, on either queue: no control characters (NUL, terminal
    escapes, line and direction marks), at most ``limit`` characters, trimmed."""
    return CONTROL.sub("", text or "")[:limit].strip()


def _file_name(uploaded: str | None) -> str:
    """The uploaded file's own name (no folders, no control characters), as `kfgrade grade` reports it."""
    return clean_text(re.split(r"[\\/]", uploaded or "")[-1], 120) or "keyframe_sample.cpp"


def _refusal(status: int, error: str, lang: str, headers: dict | None = None, **facts) -> JSONResponse:
    return JSONResponse({"error": error, "message": catalogue.phrase(f"service_{error}", lang, **facts)},
                        status_code=status, headers=headers)


def _request_lang(request: Request) -> str:
    """The language of an answer made without the form: ?lang=, else Accept-Language."""
    return _lang(request.query_params.get("lang"), request.headers.get("accept-language"))


def job_view(job: Job) -> dict:
    """The API's view of a job: id, state and, when done, the contract's result."""
    view = {"id": job.id, "state": job.state.value, "result": job.result if job.state is JobState.DONE else None,
            "file": job.file_name, "lang": job.lang, "submitted_at": job.submitted_at,
            "started_at": job.started_at, "finished_at": job.finished_at}
    if job.position is not None:
        view["position"] = job.position
    return view


def create_app(config: ServiceConfig, store: JobStore, pool: WorkerPool, template: str,
               limiter: RateLimiter | None = None) -> FastAPI:
    """The application; it starts the pool when it starts and stops it when it stops."""
    limiter = limiter or RateLimiter(config.rate_per_minute, config.rate_burst)
    # a client's request waits a few seconds for the shared queue's database, then gets 503;
    # the grading workers (pool) keep the patient store
    front = store.impatient()
    summaries = SummaryMaker(lambda lang: class_summary(front, template, lang))

    @contextlib.asynccontextmanager
    async def lifespan(_app):
        pool.start()
        yield
        summaries.close()
        pool.stop(config.stop_wait_s)

    app = FastAPI(title="kfgrade", lifespan=lifespan, docs_url="/api/docs", openapi_url="/api/openapi.json")
    app.add_middleware(BodyLimit, path=SUBMISSIONS, max_bytes=config.max_upload_bytes)
    app.add_middleware(SubmissionRateLimit, path=SUBMISSIONS, limiter=limiter)  # outermost: before the body

    # every error of every route has the service's shape: {"error", "message"} in the client's language
    @app.exception_handler(RequestValidationError)
    async def unreadable(request: Request, error: RequestValidationError):
        query = sorted({str(e["loc"][1]) for e in error.errors() if len(e.get("loc", ())) > 1 and e["loc"][0] == "query"})
        if query:
            return _refusal(400, "bad_parameter", _request_lang(request), names=", ".join(query))
        return _refusal(400, "bad_request", _request_lang(request))

    @app.exception_handler(HTTPException)
    async def http_error(request: Request, error: HTTPException):
        if error.status_code == 400:  # e.g. a form whose multipart body does not parse
            return _refusal(400, "bad_request", _request_lang(request))
        return _refusal(error.status_code, "http_error", _request_lang(request), getattr(error, "headers", None),
                        code=error.status_code)

    @app.exception_handler(Exception)
    async def unexpected(request: Request, _error: Exception):  # (logged by the server as well)
        return _refusal(500, "internal", _request_lang(request))

    @app.exception_handler(StoreUnavailable)
    async def database_away(request: Request, _error: StoreUnavailable):
        return _refusal(503, "database_away", _request_lang(request), {"Retry-After": str(DATABASE_RETRY_AFTER_S)},
                        seconds=DATABASE_RETRY_AFTER_S)

    # the pages touch no database, and run on the event loop: they load while it is away
    @app.api_route("/", methods=["GET", "HEAD"], response_class=HTMLResponse)
    async def student_page():
        # The page's words come from the catalogue, as JSON in a script of the page's own.
        words = json.dumps(catalogue.page_words(), ensure_ascii=False).replace("<", "\\u003c")
        return _page("student.html").replace("/*CATALOGUE_WORDS*/{}", words)

    @app.api_route("/instructor", methods=["GET", "HEAD"], response_class=HTMLResponse)
    async def instructor_page():
        words = json.dumps(catalogue.instructor_words(), ensure_ascii=False).replace("<", "\\u003c")
        return _page("instructor.html").replace("/*CATALOGUE_WORDS*/{}", words)

    def queue_wait() -> tuple[float, int]:
        """How long the queue takes to drain, and how many wait: the queued jobs over the
        graders now at work (the running jobs: every one is busy when the queue is full;
        this server's own workers at least), at the recent mean grading time."""
        counts = front.counts()
        graders = max(config.workers, counts[JobState.RUNNING.value], 1)
        queued = counts[JobState.QUEUED.value]
        return queued * (front.mean_seconds() or 2.0) / graders, queued

    @app.post(SUBMISSIONS, status_code=202)
    async def submit(request: Request, file: UploadFile | None = File(None), lang: str | None = Form(None),
                     student: str = Form(""), accept_language: str | None = Header(None)):
        lang = _lang(lang, accept_language)
        client = request.client.host if request.client else "unknown"
        if file is None:
            limiter.refund(client_bucket(client))  # (SubmissionRateLimit took it)
            return _refusal(400, "no_file", lang)
        source = await file.read()
        job = NewJob(source, _file_name(file.filename), lang, client, clean_text(student, 100))
        try:
            job_id = await run_in_threadpool(front.submit, job)  # never the event loop: the database may wait
        except QueueFull:
            await run_in_threadpool(limiter.refund, client_bucket(client))
            wait, queued = await run_in_threadpool(queue_wait)
            return _refusal(429, "queue_full", lang, {"Retry-After": retry_after(wait)}, queued=queued,
                            seconds=retry_after(wait))
        except StoreUnavailable:
            await run_in_threadpool(limiter.refund, client_bucket(client))
            raise
        pool.notify()
        return JSONResponse({"id": job_id}, status_code=202, headers={"Location": f"{SUBMISSIONS}/{job_id}"})

    @app.get(SUBMISSIONS + "/{job_id}")
    def status(job_id: str, accept_language: str | None = Header(None)):
        job = front.get(job_id) if JOB_ID.fullmatch(job_id) else None
        if job is None:
            return _refusal(404, "not_found", _lang(None, accept_language))
        return job_view(job)

    @app.get(SUBMISSIONS + "/{job_id}/report", response_class=HTMLResponse)
    def report(job_id: str, embedded: bool = False, accept_language: str | None = Header(None)):
        job = front.get(job_id) if JOB_ID.fullmatch(job_id) else None
        lang = _lang(None, accept_language)
        if job is None:
            return _refusal(404, "not_found", lang)
        if job.state is not JobState.DONE:
            return _refusal(409, "not_done", lang)
        html, pictures = front.report_page(job_id)  # opening it wants its pictures, if still to draw
        if pictures is Pictures.WANTED:
            pool.notify()  # this server's workers (a shared queue's nodes hear it from the database)
        html = html or ""
        if embedded:  # inside the student page, which shows the banner, the table and the diagnoses itself
            html = html.replace("</style>", ".summary,h1{display:none}</style>", 1)
        return HTMLResponse(html, headers={"Content-Security-Policy": REPORT_POLICY})

    def authorised(authorization: str | None) -> bool:
        given = (authorization or "").removeprefix("Bearer ").strip()
        return bool(given) and hmac.compare_digest(given.encode(), config.instructor_token.encode())

    @app.get("/api/instructor/submissions")
    def instructor_submissions(limit: int = 100, lang: str | None = None, authorization: str | None = Header(None),
                               accept_language: str | None = Header(None)):
        if not authorised(authorization):
            return _refusal(401, "token", _lang(lang, accept_language))
        return {"counts": front.counts(),
                "submissions": recent_rows(front.recent(max(1, min(limit, 1000))), _lang(lang, accept_language))}

    @app.get("/api/instructor/summary")
    async def instructor_summary(lang: str | None = None, authorization: str | None = Header(None),
                                 accept_language: str | None = Header(None)):
        if not authorised(authorization):
            return _refusal(401, "token", _lang(lang, accept_language))
        return await summaries.get(_lang(lang, accept_language))

    @app.get("/api/health")
    def health():
        return {"ok": True, "workers": config.workers, "counts": front.counts()}

    return app
