"""Plain HTTP on the WebSocket port: the browser client's files, the Origin rule, the start-up URLs.

No sockets here. ``StaticSite.respond`` maps a request line to a ``websockets`` ``Response`` (it reads the
file it serves); ``origin_allowed`` decides whether a browser page may open the WebSocket; ``headset_urls``
and ``banner`` say what to open on the headset. ``ahead.server.ingest`` is the glue that calls them from
``process_request``.

Every response closes its connection (websockets ends a connection after any non-101 answer), so a
browser opens one connection per file: the client is a handful of files, that is fine.
"""

from __future__ import annotations

import email.utils
import ipaddress
import socket
from collections.abc import Iterable, Sequence
from http import HTTPStatus
from pathlib import Path
from urllib.parse import unquote, urlsplit

from websockets.datastructures import Headers
from websockets.http11 import Response

from ahead.config import is_loopback

# The browser client, built by `make web` into the package (pyproject ships it as package data).
DIST = Path(__file__).resolve().parent.parent / "web" / "dist"

CONTENT_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".mjs": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".json": "application/json",
    ".map": "application/json",
    ".png": "image/png",
    ".svg": "image/svg+xml",
    ".ico": "image/x-icon",
    ".wasm": "application/wasm",
    ".txt": "text/plain; charset=utf-8",
}


def text_response(status: HTTPStatus, text: str, extra: Iterable[tuple[str, str]] = ()) -> Response:
    return bytes_response(status, text.encode(), "text/plain; charset=utf-8", extra)


def bytes_response(
    status: HTTPStatus,
    body: bytes,
    content_type: str,
    extra: Iterable[tuple[str, str]] = (),
    *,
    head: bool = False,
) -> Response:
    """A complete answer that closes its connection; *head*: the headers only (a HEAD request)."""
    headers = Headers(
        [
            ("Date", email.utils.formatdate(usegmt=True)),
            ("Connection", "close"),
            ("Content-Type", content_type),
            ("Content-Length", str(len(body))),
            ("Cache-Control", "no-cache"),
            ("X-Content-Type-Options", "nosniff"),
            *extra,
        ]
    )
    return Response(status.value, status.phrase, headers, b"" if head else body)


class StaticSite:
    """The files under *root*, read-only, GET and HEAD only; nothing outside *root* is ever served."""

    def __init__(self, root: Path | None = None) -> None:
        self.root = root if root is not None else DIST

    def respond(self, method: str, target: str) -> Response:
        head = method == "HEAD"
        if method not in ("GET", "HEAD"):
            allow = [("Allow", "GET, HEAD")]
            return text_response(HTTPStatus.METHOD_NOT_ALLOWED, f"{method}: use GET\n", allow)
        if not self.root.is_dir():
            return text_response(
                HTTPStatus.SERVICE_UNAVAILABLE,
                f"The browser client is not built ({self.root} is missing).\n"
                "Build it with `make web` (or install a release of ahead-teleop, which ships it), "
                "then reload this page.\n",
            )
        file = self.resolve(target)
        if file is None:
            return text_response(HTTPStatus.NOT_FOUND, "not found\n")
        try:
            body = file.read_bytes()
        except OSError:
            return text_response(HTTPStatus.NOT_FOUND, "not found\n")
        content_type = CONTENT_TYPES.get(file.suffix.lower(), "application/octet-stream")
        return bytes_response(HTTPStatus.OK, body, content_type, head=head)

    def resolve(self, target: str) -> Path | None:
        """The file a request target names, or None: missing, a directory without index.html, or any
        path that is not plainly inside the root (``..``, a backslash, NUL, a symlink that leads out)."""
        path = unquote(target.split("?", 1)[0].split("#", 1)[0])
        if not path.startswith("/") or "\\" in path or "\0" in path:
            return None
        parts = [p for p in path.split("/") if p]
        if any(p in (".", "..") or ":" in p for p in parts):
            return None
        root = self.root.resolve()
        file = root.joinpath(*parts)
        if path.endswith("/") or file == root:
            file = file / "index.html"
        file = file.resolve()
        if not file.is_relative_to(root) or not file.is_file():
            return None
        return file


# ---------------------------------------------------------------------------------------- origins


def _origin_key(origin: str) -> tuple[str, str, int] | None:
    """(scheme, host, port) with the scheme's default port filled in; None for an unusable origin."""
    try:
        parts = urlsplit(origin.strip().lower())
        port = parts.port
    except ValueError:
        return None
    if parts.scheme not in ("http", "https") or not parts.hostname:
        return None
    return parts.scheme, parts.hostname, port or (443 if parts.scheme == "https" else 80)


def origin_allowed(origin: str | None, host: str | None, allowed: Sequence[str]) -> bool:
    """May a WebSocket upgrade with this ``Origin`` header proceed?

    Native clients send no Origin: allowed. A browser page may when its origin's host:port is the
    request's ``Host`` (the page we served) or when its origin is in *allowed* (``server.allowed_origins``).
    """
    if origin is None:
        return True
    key = _origin_key(origin)
    if key is None:  # "null" (a file:// page, a sandboxed frame) or garbage
        return origin.strip() in allowed
    if host:
        own = _origin_key(f"{key[0]}://{host}")
        if own is not None and own[1:] == key[1:]:
            return True
    return any(_origin_key(a) == key for a in allowed)


def forbidden_origin(origin: str) -> Response:
    return text_response(
        HTTPStatus.FORBIDDEN,
        f"A page from {origin} may not open this WebSocket. Open the page this service serves, or "
        f"add the origin to server.allowed_origins (e.g. --set 'server.allowed_origins=[\"{origin}\"]').\n",
    )


# ------------------------------------------------------------------------------- start-up URLs


def lan_addresses() -> list[str]:
    """This machine's IPv4 addresses a headset on the LAN can reach, found without sending anything:
    the host name's addresses, plus the source address the kernel would route a private address from."""
    found: set[str] = set()
    try:
        for info in socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET):
            found.add(str(info[4][0]))
    except OSError:
        pass
    for probe in ("10.254.254.254", "192.168.254.254", "172.31.254.254"):
        try:
            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
                s.connect((probe, 9))  # UDP connect: picks a route, sends nothing
                found.add(str(s.getsockname()[0]))
        except OSError:
            pass
    usable = []
    for a in found:
        try:
            ip = ipaddress.IPv4Address(a)
        except ValueError:
            continue
        if not (ip.is_loopback or ip.is_link_local or ip.is_unspecified or ip.is_multicast):
            usable.append(ip)
    return [str(ip) for ip in sorted(usable)]


def headset_urls(
    bind: str, port: int, *, tls: bool, token: str | None, lan: Sequence[str] | None = None
) -> list[str]:
    """The page URLs to open: the LAN addresses for a wildcard bind, else the bind address.

    The token rides in the fragment (``#token=``): a browser never sends a fragment, so it reaches
    neither the request line nor any log.
    """
    scheme = "https" if tls else "http"
    fragment = f"#token={token}" if token else ""
    if is_loopback(bind):
        hosts = ["127.0.0.1" if bind != "::1" else "[::1]"]
    elif bind in ("0.0.0.0", "::", ""):
        hosts = list(lan_addresses() if lan is None else lan) or ["127.0.0.1"]
    else:
        hosts = [f"[{bind}]" if ":" in bind else bind]
    return [f"{scheme}://{h}:{port}/{fragment}" for h in hosts]


def banner(bind: str, port: int, *, tls: bool, token: str | None, lan: Sequence[str] | None = None) -> str:
    """What ``ahead serve`` prints at start-up: the URL(s) to open and, off loopback, a QR code of each.

    It goes to the terminal only (print), never to a logger: it carries the token.
    """
    urls = headset_urls(bind, port, tls=tls, token=token, lan=lan)
    if is_loopback(bind):
        return f"browser client: {urls[0]}"
    lines = ["open on the headset:"]
    for url in urls:
        lines.append(f"  {url}")
    if not tls:
        lines.append("  (WebXR needs https on a LAN address: add --tls auto)")
    import io

    import segno

    for url in urls:
        out = io.StringIO()
        segno.make(url).terminal(out=out, compact=True)
        lines.append(out.getvalue().rstrip("\n"))
    return "\n".join(lines)
