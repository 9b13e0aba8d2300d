"""The service's front door and its instructor summary under hostile clients: half-sent
requests, uploads over the rate, addresses of one IPv6 network, and files made to make
the class summary slow. Each against a real `kfgrade serve`."""

from __future__ import annotations

import contextlib
import resource
import socket
import threading
import time

import httpx
import pytest

from conftest import PROJECT
from grader.service.front_door import client_bucket
from service_server import TOKEN, Server, submit, wait_done

REFERENCE = PROJECT / "reference" / "keyframe_sample.cpp"


def test_a_client_is_an_ipv4_address_or_an_ipv6_64():
    assert client_bucket("192.0.2.7") == "192.0.2.7"
    assert client_bucket("2001:db8:1:2:aaaa::1") == client_bucket("2001:db8:1:2:ffff:1:2:3") == "2001:db8:1:2::/64"
    assert client_bucket("2001:db8:1:3::1") != client_bucket("2001:db8:1:2::1")
    assert client_bucket("::ffff:192.0.2.7") == "192.0.2.7"
    assert client_bucket(None) == "unknown"


def half_request(source: str, port: int, headers_end: bool = True) -> socket.socket:
    """A connection from ``source`` that sends a POST's headers (all of them, or without their
    end), announces a body of a megabyte, and sends none of it."""
    conn = socket.create_connection(("127.0.0.1", port), timeout=10, source_address=(source, 0))
    conn.sendall(b"POST /api/submissions HTTP/1.1\r\nHost: kfgrade\r\nAccept-Language: ja\r\n"
                 b"Content-Type: multipart/form-data; boundary=x\r\nContent-Length: 1000000\r\n" +
                 (b"\r\n" if headers_end else b""))
    return conn


def is_open(conn: socket.socket) -> bool:
    """Whether the server has not closed the connection (what it sent read, and no end yet:
    a refusal, 429 over the rate, comes before the end)."""
    conn.setblocking(False)
    try:
        while conn.recv(65536):
            pass
        return False
    except BlockingIOError:
        return True
    except OSError:
        return False


def test_a_client_over_its_rate_is_refused_before_its_upload_is_read(tmp_path):
    """Broken copy tried: with the rate taken in the handler (after the upload is parsed, as
    before), the second upload's refusal never comes: the server waits for the body."""
    with Server(tmp_path, ("--rate-per-minute", "1", "--rate-burst", "1", "--workers", "0")) as s:
        assert submit(s.url, REFERENCE.read_bytes()).status_code == 202
        conn = half_request("127.0.0.1", s.port)
        conn.settimeout(5)
        answer = b""
        while chunk := conn.recv(65536):  # (the refusal closes the connection)
            answer += chunk
        conn.close()
        answer = answer.decode("utf-8", "replace")
    assert answer.startswith("HTTP/1.1 429"), answer
    assert "retry-after:" in answer.lower() and "秒後" in answer


@contextlib.contextmanager
def server_of_1024_descriptors(tmp_path):
    """A server limited to 1,024 descriptors, and a list for the connections the test holds
    against it (this process may hold more), closed at the end."""
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    resource.setrlimit(resource.RLIMIT_NOFILE, (max(soft, min(hard, 4096)), hard))
    held: list[socket.socket] = []
    try:
        with Server(tmp_path, ("--workers", "0"), wrapper=("prlimit", "--nofile=1024:1024", "--")) as s:
            yield s, held
    finally:
        for conn in held:
            conn.close()


def open_after(held: list[socket.socket], most: int, seconds: float) -> int:
    """How many of ``held`` the server keeps open, once at most ``most`` are or ``seconds`` have passed."""
    deadline = time.monotonic() + seconds
    while (count := sum(is_open(c) for c in held)) > most and time.monotonic() < deadline:
        time.sleep(0.2)
    return count


def test_half_sent_requests_keep_neither_descriptors_nor_the_door(tmp_path):
    """1,100 connections from one client that never finish their request (most never end
    their headers, some announce a body and send none), against a server limited to 1,024
    descriptors: /api/health still answers at once, and a half request is
    closed when its time is up. Broken copy tried: with uvicorn's own protocol (no
    http=guarded_http), the server runs out of descriptors (EMFILE) and health times out."""
    with server_of_1024_descriptors(tmp_path) as (s, held):
        for i in range(1100):
            try:
                held.append(half_request("127.0.0.2", s.port, headers_end=i % 10 == 0))
            except OSError:  # closed at the door before the headers went: what the cap does
                continue
        start = time.monotonic()
        health = httpx.get(s.url + "/api/health", timeout=5)
        print(f"health answered in {time.monotonic() - start:.2f} s")
        assert health.status_code == 200 and time.monotonic() - start < 5
        still_open = open_after(held, 64, 10)  # (the last ones may still wait in the listen backlog)
        assert still_open <= 64, f"{still_open} half requests of one client kept open"
        slow = socket.create_connection(("127.0.0.1", s.port), timeout=30, source_address=("127.0.0.3", 0))
        slow.sendall(b"GET /api/health HTTP/1.1\r\nHost: kfgrade\r\n")  # and the headers never end
        start = time.monotonic()
        assert slow.recv(65536) == b"" and 9 < time.monotonic() - start < 20  # closed after the headers' 10 s


def test_many_clients_holding_connections_leave_room_for_one_more(tmp_path):
    """The review's attack: twenty clients (as from twenty /64s) holding 64 connections each
    (1,280, over the 1,024 descriptors the server has), each a request whose headers never
    end: a new client still gets in and /api/health answers in under 5 s, because the
    connections are capped below the descriptors and a newcomer takes the place of a
    waiting connection of the client holding the most, and asyncio accepts no more at a time
    than the descriptors kept spare. Broken copy tried: with uvicorn's backlog of 2,048, the
    server reaches EMFILE, where asyncio's accept loop retries for every waiting connection
    and does nothing else: health times out."""
    with server_of_1024_descriptors(tmp_path) as (s, held):
        for client in range(20):
            for _ in range(64):
                try:
                    held.append(half_request(f"127.0.1.{client + 1}", s.port, headers_end=False))
                except OSError:
                    continue
        start = time.monotonic()
        health = httpx.get(s.url + "/api/health", timeout=5)
        assert health.status_code == 200 and time.monotonic() - start < 5
        assert open_after(held, 1024 - 128, 5) <= 1024 - 128  # front_door.SPARE_DESCRIPTORS kept for its own


@pytest.mark.slow
def test_files_made_to_slow_the_summary_cost_it_seconds(tmp_path):
    """The issue's attack: one graded file with 20,000 repeated lines, uploaded twice (a
    near-identical pair, shown side by side), then the instructor page asking forty times at
    once: the summary answers in under 15 s and /api/health in under 2 s meanwhile.
    Broken copy tried: with difflib's SequenceMatcher aligning the pair (as before), the
    summary did not answer within the test's minutes."""
    padded = REFERENCE.read_text(encoding="utf-8") + "// padding\n" * 20000
    assert 180_000 < len(padded.encode()) < 2 << 20
    with Server(tmp_path, ("--workers", "1", "--rate-per-minute", "0")) as s:
        for student in ("s0001", "s0002"):  # two students (an anonymous job is in no pair)
            wait_done(s.url, submit(s.url, padded.encode(), student=student).json()["id"])
        answers, health_s = [], []

        def ask() -> None:
            start = time.monotonic()
            got = httpx.get(s.url + "/api/instructor/summary", headers={"Authorization": f"Bearer {TOKEN}"},
                            timeout=60)
            answers.append((got.status_code, time.monotonic() - start, got.json() if got.status_code == 200 else None))

        askers = [threading.Thread(target=ask) for _ in range(40)]
        for t in askers:
            t.start()
        while any(t.is_alive() for t in askers):
            start = time.monotonic()
            assert httpx.get(s.url + "/api/health", timeout=10).status_code == 200
            health_s.append(time.monotonic() - start)
            time.sleep(0.2)
        for t in askers:
            t.join()
    assert len(answers) == 40 and all(code == 200 for code, _, _ in answers)
    assert max(seconds for _, seconds, _ in answers) < 15
    assert max(health_s) < 2
    summary = answers[0][2]
    assert summary["count"] == 2 and len(summary["near_identical"]) == 1
    assert "side-by-side" in summary["html"]
