"""The front door: what a connection may hold before it is a request. uvicorn's own HTTP
protocol (h11) waits for ever for a request that never ends, and counts no one's
connections, so one client sending a thousand half requests kept every descriptor of the
server (slowloris) and nothing else was answered. GuardedHttp adds to it:

- a deadline for the request line and headers (HEADERS_S) and one for the whole request,
  its body included (REQUEST_S), from the moment the server waits for it: past either,
  the connection is closed;
- at most ``per_client`` open connections a client (an IPv4 address, an IPv6 /64, which
  one machine has whole), past which a new connection is closed at once; the proxies
  the operator names (--forwarded-allow-ips) are not counted: every client comes through
  them;
- at most ``total`` open connections in all, below the process's descriptors (an attacker
  with many addresses, or /64s, fills no more): at the limit, a new client's connection
  takes the place of the oldest waiting connection (one whose request has not come
  whole) of the client holding the most, so that the client with the fewest always gets
  in; the new one is closed only if no such connection is left.

What was closed, and why, is counted and logged once a minute at most.
"""

from __future__ import annotations

import ipaddress
import logging
import resource
import time
from collections import Counter, defaultdict

import h11
from uvicorn.protocols.http.h11_impl import H11Protocol

HEADERS_S = 10.0
REQUEST_S = 60.0  # a 2 MiB upload at 40 kB/s
PER_CLIENT = 64  # connections; a browser keeps six at most, a class behind one NAT shares more
LOG_EVERY_S = 60.0
# asyncio accepts up to the listen backlog's number of connections at a time, before any
# reaches GuardedHttp; at EMFILE it retries once for every connection still waiting, each
# retry accepting as many again (CPython 3.11's selector_events._accept_connection), and the
# loop does nothing else. So the backlog is small, and the descriptors left spare are more
# than it: the process never runs out.
BACKLOG = 64
SPARE_DESCRIPTORS = 128  # of the process's, kept from connections: a backlog's worth, the job store, the workers
log = logging.getLogger("kfgrade.front_door")


def client_bucket(host: str | None) -> str:
    """Whose connection or submission this is, for the limits: the IPv4 address, or the
    IPv6 /64 (an IPv4-mapped IPv6 address is its IPv4 address)."""
    try:
        address = ipaddress.ip_address(host or "")
    except ValueError:
        return host or "unknown"
    if address.version == 6:
        if address.ipv4_mapped is not None:
            return str(address.ipv4_mapped)
        return str(ipaddress.ip_network(f"{address}/64", strict=False))
    return str(address)


class FrontDoorLog:
    """Connections closed at the door, by reason, logged at most once every LOG_EVERY_S."""

    def __init__(self):
        self.closed: Counter[str] = Counter()
        self._logged = 0.0

    def count(self, reason: str, client: str) -> None:
        self.closed[reason] += 1
        now = time.monotonic()
        if now - self._logged >= LOG_EVERY_S:
            self._logged = now
            log.warning("closed at the door so far: %s (the last: %s, %s)",
                        ", ".join(f"{n} {r}" for r, n in sorted(self.closed.items())), reason, client)


def connections_for_descriptors() -> int:
    """How many connections the process's descriptors leave room for."""
    soft = resource.getrlimit(resource.RLIMIT_NOFILE)[0]
    return max(16, (soft if soft != resource.RLIM_INFINITY else 65536) - SPARE_DESCRIPTORS)


def guarded_http(per_client: int = PER_CLIENT, exempt: frozenset[str] = frozenset(), headers_s: float = HEADERS_S,
                 request_s: float = REQUEST_S, total: int | None = None) -> type[H11Protocol]:
    """uvicorn's h11 protocol with the front door's limits (one class a server: its counts
    are the server's); ``total`` defaults to what the descriptors leave room for."""
    total = connections_for_descriptors() if total is None else total
    open_by_client: dict[str, dict] = defaultdict(dict)  # client -> its open connections, oldest first
    everyone: set = set()
    closed = FrontDoorLog()

    def make_room(newcomer: str) -> bool:
        """At the total: close the oldest waiting connection of the client holding the most
        (if that is not the newcomer's own); whether there is room now."""
        if len(everyone) < total:
            return True
        mine = len(open_by_client.get(newcomer, ()))
        for client in sorted(open_by_client, key=lambda c: -len(open_by_client[c])):
            if len(open_by_client[client]) <= mine + 1:
                return False
            waiting = next((c for c in open_by_client[client] if c._deadline is not None), None)
            if waiting is not None:
                closed.count("making room for another client", client)
                waiting._close()
                return True
        return False

    class GuardedHttp(H11Protocol):
        """H11Protocol with deadlines for a request and a cap on a client's connections."""

        def connection_made(self, transport) -> None:  # type: ignore[override]
            super().connection_made(transport)
            self._bucket = client_bucket(self.client[0] if self.client else None)
            self._counted = self.client is None or self.client[0] not in exempt
            self._deadline = None
            self._waiting_since = time.monotonic()
            self._finished = None  # the last request cycle that was read whole
            if self._counted and len(open_by_client.get(self._bucket, ())) >= per_client:
                self._refuse("over the connections of one client")
                return
            if not make_room(self._bucket):
                self._refuse("over the connections of the server")
                return
            everyone.add(self)
            if self._counted:
                open_by_client[self._bucket][self] = None
            self._arm(headers_s)

        def _refuse(self, reason: str) -> None:
            self._counted = False
            closed.count(reason, self._bucket)
            self.transport.abort()

        def _forget(self) -> None:
            everyone.discard(self)
            if self._counted:
                self._counted = False
                open_by_client[self._bucket].pop(self, None)
                if not open_by_client[self._bucket]:
                    del open_by_client[self._bucket]

        def connection_lost(self, exc) -> None:
            self._forget()
            self._disarm()
            super().connection_lost(exc)

        def data_received(self, data: bytes) -> None:
            super().data_received(data)
            cycle = self.cycle
            if cycle is not None and cycle is not self._finished:
                if not cycle.more_body:  # read whole: the app has it all
                    self._finished = cycle
                    self._disarm()
                elif self._deadline is not None and self._deadline[1] == "headers":
                    self._arm(request_s - (time.monotonic() - self._waiting_since), "body")

        def on_response_complete(self) -> None:
            super().on_response_complete()
            if not self.transport.is_closing():  # waiting for the next request on a kept connection
                self._waiting_since = time.monotonic()
                self._arm(headers_s)

        def _arm(self, seconds: float, what: str = "headers") -> None:
            self._disarm()
            self._deadline = (self.loop.call_later(max(0.0, seconds), self._too_slow, what), what)

        def _disarm(self) -> None:
            if self._deadline is not None:
                self._deadline[0].cancel()
                self._deadline = None

        def _too_slow(self, what: str) -> None:
            self._deadline = None
            if self.transport.is_closing() or (self.cycle is not None and self.cycle.response_started):
                return
            closed.count(f"{what} not received in time", self._bucket)
            self._close()

        def _close(self) -> None:
            """Close a connection whose request has not come whole (its place is free at once)."""
            self._disarm()
            self._forget()
            try:
                self.conn.send(h11.ConnectionClosed())
            except h11.LocalProtocolError:
                pass
            self.transport.close()

    return GuardedHttp
