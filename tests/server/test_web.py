"""HTTP on the WebSocket port, the Origin rule, `--tls auto` and the start-up URLs: real sockets on
127.0.0.1, the real websockets client."""

from __future__ import annotations

import asyncio
import datetime
import logging
import ssl
import stat
from pathlib import Path
from typing import Any

import pytest
from cryptography import x509
from websockets.asyncio.client import connect
from websockets.exceptions import InvalidStatus
from websockets.typing import Origin

from ahead.client import HeadsetClient
from ahead.config import load_config
from ahead.errors import ConfigError
from ahead.server import web
from ahead.server.tls import auto_certificate
from ahead.server.web import banner, headset_urls, origin_allowed

FAST = {"intent": {"type": "nearest"}, "recording.enabled": False}
TOKEN = "s3cret-token-for-tests"


def _overrides(**more: Any) -> dict[str, Any]:
    return {k.replace(".", "__"): v for k, v in {**FAST, **more}.items()}


@pytest.fixture
def site(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A built client in a temporary dist folder, with a symlink that leads out of it."""
    dist = tmp_path / "dist"
    (dist / "assets").mkdir(parents=True)
    (dist / "index.html").write_text("<!doctype html><title>AHEAD</title>")
    (dist / "app.js").write_text("console.log('ahead');")
    (dist / "assets" / "hand.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    (tmp_path / "secret.txt").write_text("outside dist")
    (dist / "leak.txt").symlink_to(tmp_path / "secret.txt")
    monkeypatch.setattr(web, "DIST", dist)
    return dist


async def fetch(
    port: int, path: str, method: str = "GET", ctx: ssl.SSLContext | None = None
) -> tuple[int, dict[str, str], bytes]:
    """One raw HTTP/1.1 request (the path goes out exactly as given); the server closes after it."""
    reader, writer = await asyncio.open_connection("127.0.0.1", port, ssl=ctx)
    extra = "Content-Length: 0\r\n" if method == "POST" else ""
    writer.write(f"{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n{extra}\r\n".encode())
    async with asyncio.timeout(3):
        data = await reader.read()
    writer.close()
    head, _, body = data.partition(b"\r\n\r\n")
    status_line, *header_lines = head.decode().split("\r\n")
    headers = {k.lower(): v.strip() for k, _, v in (h.partition(":") for h in header_lines)}
    return int(status_line.split()[1]), headers, body


async def test_serves_the_client_files(running_service: Any, site: Path) -> None:
    async with running_service(**_overrides()) as service:
        status, headers, body = await fetch(service.port, "/")
        assert (status, headers["content-type"], body) == (
            200,
            "text/html; charset=utf-8",
            b"<!doctype html><title>AHEAD</title>",
        )
        assert headers["cache-control"] == "no-cache"
        status, headers, body = await fetch(service.port, "/app.js?v=3")
        assert (status, headers["content-type"], body) == (
            200,
            "text/javascript; charset=utf-8",
            b"console.log('ahead');",
        )
        status, headers, _ = await fetch(service.port, "/assets/hand.png")
        assert (status, headers["content-type"]) == (200, "image/png")
        status, headers, body = await fetch(service.port, "/app.js", method="HEAD")
        assert (status, headers["content-length"], body) == (200, "21", b"")


OUTSIDE_OR_MISSING = [
    "/missing.js",
    "/assets/",  # a folder without index.html
    "/../pyproject.toml",
    "/%2e%2e/pyproject.toml",
    "/assets/..%2f..%2fsecret.txt",
    "/leak.txt",  # a symlink out of dist
    "//etc/passwd",
    "/..\\secret.txt",
    "http://127.0.0.1/index.html",
]


async def test_missing_and_outside_paths_are_404_and_post_405(running_service: Any, site: Path) -> None:
    async with running_service(**_overrides()) as service:
        for path in OUTSIDE_OR_MISSING:
            status, headers, body = await fetch(service.port, path)
            assert (path, status, body) == (path, 404, b"not found\n")
            assert headers["content-type"].startswith("text/plain")
        status, headers, _ = await fetch(service.port, "/", method="POST")
        assert (status, headers["allow"]) == (405, "GET, HEAD")


async def test_a_missing_build_is_503(
    running_service: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(web, "DIST", tmp_path / "not-built")
    async with running_service(**_overrides()) as service:
        status, _, body = await fetch(service.port, "/")
    assert status == 503
    assert b"make web" in body


async def test_the_package_ships_a_page(running_service: Any) -> None:
    async with running_service(**_overrides()) as service:
        status, headers, _ = await fetch(service.port, "/")
    assert (status, headers["content-type"]) == (200, "text/html; charset=utf-8")


async def test_origin_rule_on_the_websocket(running_service: Any, site: Path) -> None:
    allowed = "https://quest.example:8443"
    async with running_service(**_overrides(**{"server.allowed_origins": [allowed]})) as service:
        async with HeadsetClient(service.url) as client:  # a native client sends no Origin
            assert client.received.welcome is not None
        with pytest.raises(InvalidStatus) as refused:
            await connect(service.url, origin=Origin("http://evil.example"))
        assert refused.value.response.status_code == 403
        assert b"server.allowed_origins" in refused.value.response.body
        assert service.counters["refused_origins"] == 1
        for origin in (f"http://127.0.0.1:{service.port}", allowed):
            ws = await connect(service.url, origin=Origin(origin))
            await ws.close()


def test_origin_allowed() -> None:
    assert origin_allowed(None, "127.0.0.1:8765", [])
    assert origin_allowed("https://192.168.1.20:8765", "192.168.1.20:8765", [])
    assert origin_allowed("https://Host.LAN", "host.lan:443", [])  # default ports, case
    assert not origin_allowed("https://192.168.1.20:9999", "192.168.1.20:8765", [])
    assert not origin_allowed("null", "127.0.0.1:8765", [])
    assert origin_allowed("http://a.example:80", "127.0.0.1:8765", ["http://a.example"])
    with pytest.raises(ConfigError, match="scheme://host"):
        load_config(None, {"server.allowed_origins": ["192.168.1.20:8765"]})


def test_tls_auto_makes_once_reuses_and_renews(tmp_path: Path) -> None:
    first = auto_certificate(tmp_path, addresses=["192.168.1.20"])
    assert first.created
    assert stat.S_IMODE(first.key.stat().st_mode) == 0o600
    cert = x509.load_pem_x509_certificate(first.cert.read_bytes())
    san = cert.extensions.get_extension_for_class(x509.SubjectAlternativeName).value
    assert {str(ip) for ip in san.get_values_for_type(x509.IPAddress)} == {"127.0.0.1", "192.168.1.20"}
    assert san.get_values_for_type(x509.DNSName) == ["localhost"]
    assert 364 <= (cert.not_valid_after_utc - cert.not_valid_before_utc).days <= 366
    pem = first.cert.read_bytes()

    again = auto_certificate(tmp_path, addresses=["192.168.1.20"])
    assert not again.created and again.cert.read_bytes() == pem
    moved = auto_certificate(tmp_path, addresses=["192.168.1.20", "10.0.0.5"])  # a new address
    assert moved.created and moved.cert.read_bytes() != pem

    old = datetime.datetime.now(datetime.UTC) - datetime.timedelta(days=340)
    auto_certificate(tmp_path / "old", addresses=[], now=old)  # expires in 25 days
    assert auto_certificate(tmp_path / "old", addresses=[]).created


async def test_tls_auto_serves_https_and_wss(
    running_service: Any, site: Path, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.DEBUG)  # websockets logs every frame at DEBUG, the hello included
    made = auto_certificate(tmp_path / "tls", addresses=[])
    tls = {"server.tls_cert": str(made.cert), "server.tls_key": str(made.key), "server.auth_token": TOKEN}
    async with running_service(**_overrides(**tls)) as service:
        ctx = ssl.create_default_context(cafile=str(made.cert))
        status, _, body = await fetch(service.port, "/", ctx=ctx)
        assert (status, body) == (200, b"<!doctype html><title>AHEAD</title>")
        async with HeadsetClient(service.url, ssl=ctx, auth_token=TOKEN) as client:
            assert client.received.welcome is not None
        localhost = service.url.replace("127.0.0.1", "localhost")  # the DNS name is covered too
        ws = await connect(localhost, ssl=ctx, origin=Origin(f"https://localhost:{service.port}"))
        await ws.close()
    assert "hello" in caplog.text  # the frames were logged...
    assert TOKEN not in caplog.text  # ...without the token


def test_start_up_urls_carry_the_token_in_the_fragment() -> None:
    assert headset_urls("127.0.0.1", 8765, tls=False, token=None) == ["http://127.0.0.1:8765/"]
    urls = headset_urls("0.0.0.0", 8765, tls=True, token=TOKEN, lan=["192.168.1.20", "10.0.0.5"])
    assert urls == [f"https://192.168.1.20:8765/#token={TOKEN}", f"https://10.0.0.5:8765/#token={TOKEN}"]
    text = banner("0.0.0.0", 8765, tls=True, token=TOKEN, lan=["192.168.1.20"])
    assert urls[0] in text and "█" in text  # the URL and its QR code
    assert "--tls auto" in banner("192.168.1.20", 8765, tls=False, token=TOKEN)
    assert banner("127.0.0.1", 8765, tls=False, token=None) == "browser client: http://127.0.0.1:8765/"
