"""What keeps the service up when a class, or one script, presses at once: a per-client
rate limit on submissions, checked before a byte of the upload is read, and a cap on the
size of an upload (checked as the bytes arrive, before any is parsed). A client is an
IPv4 address or an IPv6 /64 (front_door.client_bucket). The connections themselves are
guarded in front_door.py."""

from __future__ import annotations

import json
import math

import threading
import time

import anyio

from .. import catalogue
from .front_door import client_bucket
from .jobs import StoreUnavailable


class RateLimiter:
    """A token bucket a client: ``burst`` submissions at once, then one every 60/per_minute s.
    per_minute 0 turns the limit off."""

    def __init__(self, per_minute: float, burst: int, clock=time.monotonic):
        self.per_minute, self.burst, self.clock = per_minute, burst, clock
        self._buckets: dict[str, tuple[float, float]] = {}  # client -> (tokens, when)
        self._lock = threading.Lock()

    def take(self, client: str) -> float:
        """0 if the client may submit now (and a token is taken), else seconds until it may."""
        if self.per_minute <= 0:
            return 0.0
        rate = self.per_minute / 60.0
        now = self.clock()
        with self._lock:
            tokens, when = self._buckets.get(client, (float(self.burst), now))
            tokens = min(float(self.burst), tokens + (now - when) * rate)
            if tokens >= 1.0:
                self._buckets[client] = (tokens - 1.0, now)
                if len(self._buckets) > 10000:  # forget full buckets: they are the default anyway
                    self._buckets = {c: b for c, b in self._buckets.items() if b[0] < self.burst - 1e-9}
                return 0.0
            self._buckets[client] = (tokens, now)
            return (1.0 - tokens) / rate


    def refund(self, client: str) -> None:
        """Give back the token of a submission that was refused for another reason."""
        with self._lock:
            if client in self._buckets:
                tokens, when = self._buckets[client]
                self._buckets[client] = (min(float(self.burst), tokens + 1.0), when)


class SharedRateLimiter:
    """RateLimiter's buckets kept in the shared queue's database, so that every front end
    counts a client's submissions together (pg_jobs.PostgresJobStore.take_token)."""

    def __init__(self, store, per_minute: float, burst: int):
        self.store, self.per_minute, self.burst = store, per_minute, burst

    def take(self, client: str) -> float:
        """0 if the client may submit now (and a token is taken), else seconds until it may."""
        return self.store.take_token(client, self.per_minute, self.burst)

    def refund(self, client: str) -> None:
        """Give back the token of a submission that was refused for another reason."""
        if self.per_minute > 0:
            self.store.refund_token(client, self.burst)


DATABASE_RETRY_AFTER_S = 10  # what a client is told to wait while the shared queue's database is away


def retry_after(seconds: float) -> str:
    """A Retry-After header value: whole seconds, at least 1."""
    return str(max(1, math.ceil(seconds)))


def _lang(headers: dict[bytes, bytes], query: bytes = b"") -> str:
    """The language of a refusal made before the body (and its form's lang) is read: the
    query's lang=, else Accept-Language (the student page sends both)."""
    for pair in query.split(b"&"):
        if pair in (b"lang=ja", b"lang=en"):
            return pair[5:].decode()
    return "ja" if headers.get(b"accept-language", b"").lower().startswith(b"ja") else "en"


async def _refuse(send, status: int, error: str, lang: str, extra_headers: list | None = None, **facts) -> None:
    body = json.dumps({"error": error, "message": catalogue.phrase(f"service_{error}", lang, **facts)},
                      ensure_ascii=False).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json; charset=utf-8"), (b"connection", b"close"),
                            *(extra_headers or [])]})
    await send({"type": "http.response.body", "body": body})


class SubmissionRateLimit:
    """ASGI middleware: a POST to ``path`` from a client over its rate gets 429 with
    Retry-After before any of its body is read (the token is taken here; the handler gives
    it back when it refuses the submission for another reason)."""

    def __init__(self, app, path: str, limiter):
        self.app, self.path, self.limiter = app, path, limiter

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http" or scope["method"] != "POST" or scope["path"] != self.path:
            return await self.app(scope, receive, send)
        client = client_bucket((scope.get("client") or (None,))[0])
        lang = _lang(dict(scope.get("headers") or []), scope.get("query_string", b""))
        try:
            wait = await anyio.to_thread.run_sync(self.limiter.take, client)  # the shared one asks its database
        except StoreUnavailable:
            return await _refuse(send, 503, "database_away", lang,
                                 [(b"retry-after", str(DATABASE_RETRY_AFTER_S).encode())],
                                 seconds=DATABASE_RETRY_AFTER_S)
        if wait:
            return await _refuse(send, 429, "rate_limited", lang, [(b"retry-after", retry_after(wait).encode())],
                                 seconds=retry_after(wait))
        return await self.app(scope, receive, send)


class TooLarge(Exception):
    """The body went past the limit."""


class BodyLimit:
    """ASGI middleware: a POST to ``path`` whose body is over ``max_bytes`` gets 413 (by its
    Content-Length at once, or as soon as the streamed bytes pass the limit)."""

    def __init__(self, app, path: str, max_bytes: int):
        self.app, self.path, self.max_bytes = app, path, max_bytes

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http" or scope["method"] != "POST" or scope["path"] != self.path:
            return await self.app(scope, receive, send)
        headers = dict(scope.get("headers") or [])
        lang = _lang(headers)
        length = headers.get(b"content-length", b"")
        if length.isdigit() and int(length) > self.max_bytes:
            return await self._refuse(send, lang)
        seen, over = 0, False

        async def counted_receive():
            nonlocal seen, over
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.max_bytes:
                    over = True
                    raise TooLarge()
            return message

        async def watched_send(message):
            if not over:  # once over, whatever the app answers (its parser's 400) gives way to 413
                await send(message)

        try:
            await self.app(scope, counted_receive, watched_send)
        except TooLarge:
            pass
        if over:
            await self._refuse(send, lang)

    async def _refuse(self, send, lang: str) -> None:
        await _refuse(send, 413, "too_large", lang, limit_kib=self.max_bytes // 1024)
