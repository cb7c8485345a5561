"""``ahead view RECORDING.mcap``: the browser client plays a recorded session back, with play/pause/seek.

The recording becomes one JSON timeline (:mod:`ahead.recording.timeline`), served at ``/recording.json``
next to the built page (``ahead/web/dist``, the files ``ahead serve`` serves); the page opened with
``#replay=recording.json`` fetches it and plays it through the same handlers as a live session
(web/src/replay.js). Plain HTTP from a websockets server, as ``ahead serve`` answers it: every request
is answered in ``process_request`` and no WebSocket is ever opened. Loopback only unless ``--bind``
says otherwise.
"""

from __future__ import annotations

import asyncio
import time
import webbrowser
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from dataclasses import dataclass
from http import HTTPStatus
from pathlib import Path
from typing import Final

from websockets.asyncio.server import Server, ServerConnection, serve
from websockets.http11 import Request, Response

from ahead.cli_support import stop_on_signals
from ahead.config import is_loopback
from ahead.errors import AheadError, RecordingError
from ahead.recording.timeline import Timeline, build_timeline
from ahead.server.web import StaticSite, bytes_response, text_response

__all__ = ["DEFAULT_PORT", "TIMELINE_PATH", "ViewServer", "ViewSite", "page_url", "run_view", "view_server"]

DEFAULT_PORT: Final = 8770
TIMELINE_PATH: Final = "/recording.json"
FRAGMENT: Final = f"#replay={TIMELINE_PATH[1:]}"  # puts the page in replay mode
# "/" redirects here: a redirect may carry a fragment (a request never does).
PAGE: Final = f"/index.html{FRAGMENT}"


class ViewSite:
    """The answers of the view server: the timeline at ``/recording.json``, the page's files, no WebSocket."""

    def __init__(self, timeline: bytes, site: StaticSite | None = None) -> None:
        self.timeline = timeline
        self.site = site or StaticSite()

    def respond(self, request: Request) -> Response:
        if "websocket" in request.headers.get("Upgrade", "").lower():
            return text_response(
                HTTPStatus.NOT_FOUND, "ahead view plays a recording: there is no live session to join\n"
            )
        path = request.path.split("?", 1)[0]
        if request.method in ("GET", "HEAD") and path == "/":
            return text_response(HTTPStatus.FOUND, f"see {PAGE}\n", [("Location", PAGE)])
        if request.method in ("GET", "HEAD") and path == TIMELINE_PATH:
            head = request.method == "HEAD"
            return bytes_response(HTTPStatus.OK, self.timeline, "application/json", head=head)
        return self.site.respond(request.method, request.path)


def page_url(host: str, port: int) -> str:
    """The URL that opens the page in replay mode."""
    shown = "127.0.0.1" if host in ("", "0.0.0.0", "::") else f"[{host}]" if ":" in host else host
    return f"http://{shown}:{port}/{FRAGMENT}"


@dataclass(frozen=True)
class ViewServer:
    server: Server
    host: str

    @property
    def port(self) -> int:
        port: int = next(iter(self.server.sockets)).getsockname()[1]
        return port

    @property
    def url(self) -> str:
        return page_url(self.host, self.port)


@asynccontextmanager
async def view_server(
    timeline: bytes, host: str = "127.0.0.1", port: int = DEFAULT_PORT, *, site: StaticSite | None = None
) -> AsyncIterator[ViewServer]:
    """Serve the page and *timeline* (the encoded bytes) on host:port (0: any free port) while open."""
    view = ViewSite(timeline, site)

    def process_request(ws: ServerConnection, request: Request) -> Response:
        return view.respond(request)

    async def unreachable(ws: ServerConnection) -> None:  # process_request answers every request
        await ws.close()

    try:
        server = await serve(unreachable, host, port, process_request=process_request, compression=None)
    except OSError as exc:
        raise AheadError(
            f"cannot listen on {host}:{port} ({exc.strerror or exc}); "
            "pass --port with a free port (0 picks one)"
        ) from exc
    try:
        yield ViewServer(server, host)
    finally:
        server.close()
        await server.wait_closed()


def describe(timeline: Timeline, size: int, seconds: float) -> str:
    """The start-up lines: what the recording holds and how long the timeline took."""
    c = timeline.counts
    lines = [
        f"{timeline.path}: {len(timeline.messages)} messages over {timeline.duration_s:.1f} s "
        f"({c.get('frame', 0)} frames, {c.get('intent', 0)} intents, {c.get('robot', 0)} robot states, "
        f"{c.get('controller', 0)} controller transitions); timeline {size / 1e6:.1f} MB in {seconds:.2f} s"
    ]
    if not timeline.complete:
        lines.append(
            "note: the recording is incomplete (the recorder did not close it, or the copy was cut): "
            "it plays up to the cut"
        )
    return "\n".join(lines)


async def run_view(path: Path, *, host: str, port: int, open_browser: bool) -> int:
    """``ahead view``: build the timeline, serve it until Ctrl-C, open the page unless told not to."""
    started = time.perf_counter()
    timeline = build_timeline(path)
    if not timeline.messages:
        raise RecordingError(f"{path} holds no messages (besides the client's hello): nothing to replay")
    body = timeline.encode()
    print(describe(timeline, len(body), time.perf_counter() - started), flush=True)
    site = StaticSite()
    if not (site.root / "index.html").is_file():
        print(f"warning: the browser client is not built ({site.root} is missing): run `make web`")
    if not is_loopback(host):
        print(f"warning: listening on {host}: anyone who can reach this machine can view the recording")
    async with view_server(body, host, port, site=site) as server:
        print(f"replay viewer: {server.url}  (Ctrl-C to stop)", flush=True)
        if open_browser:
            await asyncio.to_thread(webbrowser.open, server.url)
        await stop_on_signals().wait()
    print("stopped", flush=True)
    return 0
