"""The viewer's web server (Starlette on uvicorn): the page, the state per step, a live feed.

Read-only and local by default (127.0.0.1). Routes:
  /                    the page;  /static/NAME  its files (a fixed list, from the package)
  /api/site            what is being served (traces, bench results)
  /api/state?trace=I&step=K (or &time=T)   the state after step K (or at sim time T)
  /api/live?trace=I    server-sent events: the state each time the trace grows (the first
                       message has the whole fact list, later ones `facts_delta`)
  /files/PATH          a file under the served folder (plots, camera frames)
Anything but GET/HEAD is 405, a request with a body 413, a long URL 414. A file path
with `..`, a backslash, a `%` left after decoding (double encoding) or a target outside
the folder (symlinks resolved) is 404, as is any unknown route.
"""

from __future__ import annotations

import asyncio
import json
import mimetypes
import sys
import threading
from importlib import resources
from pathlib import Path
from typing import Any

from agent.view.sources import Site, TraceFile, ViewError
from agent.view.state import facts_delta, render, state_at, step_at_time

MAX_URL = 2048  # bytes of path + query
MAX_MESSAGE = 4 * 1024 * 1024  # bytes of one JSON answer or live message
MAX_FILE = 32 * 1024 * 1024  # bytes of one served file
LIVE_POLL_S = 0.1  # how often the live feed looks for new events (at most 10 messages/s)
HEARTBEAT_S = 10.0
STATIC_FILES = {"index.html": "text/html", "app.js": "text/javascript",
                "style.css": "text/css"}
SECURITY_HEADERS = {"X-Content-Type-Options": "nosniff", "Cache-Control": "no-store",
                    "Content-Security-Policy": "default-src 'self'; img-src 'self' data:",
                    "Referrer-Policy": "no-referrer"}


def _static(name: str) -> bytes:
    return resources.files("agent.view").joinpath("static", name).read_bytes()


def safe_file(root: Path, rel: str) -> Path | None:
    """The file `rel` under `root`, or None when it is not a plain file inside `root`."""
    if not rel or "%" in rel or "\\" in rel or "\x00" in rel or rel.startswith("/"):
        return None
    parts = rel.split("/")
    if any(part in ("", ".", "..") for part in parts):
        return None
    try:
        target = (root / rel).resolve(strict=True)
    except (OSError, RuntimeError):
        return None
    if not target.is_relative_to(root.resolve()) or not target.is_file():
        return None
    return target


def build_app(site: Site, on_live_client: Any = None) -> Any:
    """The Starlette application serving `site`."""
    from starlette.applications import Starlette
    from starlette.requests import Request
    from starlette.responses import PlainTextResponse, Response, StreamingResponse
    from starlette.routing import Route

    def answer(data: Any) -> Response:
        body = json.dumps(data, separators=(",", ":")).encode()
        if len(body) > MAX_MESSAGE:
            return PlainTextResponse("answer too large", status_code=507)
        return Response(body, media_type="application/json", headers=SECURITY_HEADERS)

    def not_found() -> Response:
        return PlainTextResponse("not found", status_code=404, headers=SECURITY_HEADERS)

    def trace_of(request: Request) -> TraceFile | None:
        raw = request.query_params.get("trace", "0")
        if not raw.isdigit() or int(raw) >= len(site.traces):
            return None
        return site.traces[int(raw)]

    async def page(_request: Request) -> Response:
        return Response(_static("index.html"), media_type="text/html",
                        headers=SECURITY_HEADERS)

    async def static(request: Request) -> Response:
        name = request.path_params["name"]
        if name not in STATIC_FILES:
            return not_found()
        return Response(_static(name), media_type=STATIC_FILES[name], headers=SECURITY_HEADERS)

    async def api_site(_request: Request) -> Response:
        for trace in site.traces:
            trace.refresh()
        return answer(site.describe())

    async def api_state(request: Request) -> Response:
        trace = trace_of(request)
        if trace is None:
            return not_found()
        trace.refresh()
        step, time = request.query_params.get("step"), request.query_params.get("time")
        last = len(trace.events) - 1
        try:
            if step is not None:
                k = int(step)
            elif time is not None:
                k = step_at_time(trace.events, float(time))
            else:
                k = last
        except ValueError:
            return PlainTextResponse("step and time must be numbers", status_code=400)
        if k >= last:
            data = render(trace.cursor.replay, trace.cursor.story)
        else:
            facts, story = state_at(trace.events, max(k, -1))
            data = render(facts, story, last)
        return answer({**data, "finished": trace.finished, "trace": site.traces.index(trace)})

    async def api_live(request: Request) -> Response:
        trace = trace_of(request)
        if trace is None:
            return not_found()
        if on_live_client is not None:
            on_live_client()

        async def stream() -> Any:
            sent = -2
            quiet = 0.0
            sent_facts: dict[str, str] | None = None  # after the first message: deltas
            while True:
                trace.refresh()
                last = len(trace.events) - 1
                if last != sent:
                    sent = last
                    facts = trace.cursor.replay.facts
                    data = {**render(trace.cursor.replay, trace.cursor.story,
                                     with_facts=sent_facts is None),
                            "finished": trace.finished, "trace": site.traces.index(trace)}
                    if sent_facts is not None:
                        data["facts_delta"] = facts_delta(sent_facts, facts)
                    sent_facts = dict(facts)
                    body = json.dumps(data, separators=(",", ":"))
                    if len(body) > MAX_MESSAGE:
                        body = json.dumps({"step": last, "too_large": True})
                    yield f"event: state\ndata: {body}\n\n"
                    quiet = 0.0
                    if trace.finished:
                        yield "event: finished\ndata: {}\n\n"
                        return
                elif quiet >= HEARTBEAT_S:
                    yield ": heartbeat\n\n"
                    quiet = 0.0
                if await request.is_disconnected():
                    return
                await asyncio.sleep(LIVE_POLL_S)
                quiet += LIVE_POLL_S

        return StreamingResponse(stream(), media_type="text/event-stream",
                                 headers={**SECURITY_HEADERS, "X-Accel-Buffering": "no"})

    async def files(request: Request) -> Response:
        target = safe_file(site.root, request.path_params["path"])
        if target is None or target.stat().st_size > MAX_FILE:
            return not_found()
        media = mimetypes.guess_type(target.name)[0] or "application/octet-stream"
        return Response(target.read_bytes(), media_type=media, headers=SECURITY_HEADERS)

    app = Starlette(routes=[
        Route("/", page), Route("/static/{name}", static), Route("/api/site", api_site),
        Route("/api/state", api_state), Route("/api/live", api_live),
        Route("/files/{path:path}", files),
    ])
    return Guard(app)


class Guard:
    """ASGI middleware: GET/HEAD only, no request body, bounded URL (see the module docstring)."""

    def __init__(self, app: Any) -> None:
        self.app = app

    async def __call__(self, scope: dict[str, Any], receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        status = 0
        raw = scope.get("raw_path") or scope.get("path", "").encode()
        headers = dict(scope.get("headers") or [])
        if scope.get("method") not in ("GET", "HEAD"):
            status = 405
        elif len(raw) + len(scope.get("query_string", b"")) > MAX_URL:
            status = 414
        elif headers.get(b"content-length", b"0") not in (b"0", b"") or \
                b"transfer-encoding" in headers:
            status = 413
        if status:
            await send({"type": "http.response.start", "status": status,
                        "headers": [(b"content-type", b"text/plain")]})
            await send({"type": "http.response.body", "body": b"refused"})
            return None
        return await self.app(scope, receive, send)


class ViewServer:
    """uvicorn serving one site, in this thread (`run`) or a background one (`start`)."""

    def __init__(self, site: Site, host: str = "127.0.0.1", port: int = 8765,
                 announce: bool = True) -> None:
        import uvicorn

        self.site = site
        self.host = host
        self.port = port
        self.announce = announce
        self.live_clients = 0
        self.config = uvicorn.Config(build_app(site, self._on_live_client), host=host,
                                     port=port, log_level="warning", access_log=False,
                                     limit_concurrency=64, h11_max_incomplete_event_size=16384,
                                     timeout_keep_alive=5)
        self.server = uvicorn.Server(self.config)
        self._thread: threading.Thread | None = None

    def _on_live_client(self) -> None:
        self.live_clients += 1
        if self.announce and self.live_clients == 1:
            print("live viewer connected", flush=True)

    @property
    def url(self) -> str:
        """The page's address."""
        port = self.port
        if self.server.started and self.server.servers:
            port = self.server.servers[0].sockets[0].getsockname()[1]
        return f"http://{self.host}:{port}/"

    def run(self) -> None:
        """Serve until interrupted."""
        self.server.run()

    def start(self, timeout_s: float = 20.0) -> str:
        """Serve in a daemon thread; returns the URL once it listens."""
        self._thread = threading.Thread(target=self.server.run, daemon=True)
        self._thread.start()
        deadline = timeout_s
        while not self.server.started and deadline > 0:
            if not self._thread.is_alive():
                raise ViewError(f"the viewer could not listen on {self.host}:{self.port} "
                                f"(in use? try --port 0 for a free one)")
            threading.Event().wait(0.02)
            deadline -= 0.02
        return self.url

    def wait(self) -> None:
        """Block until the server thread ends (Ctrl-C raises KeyboardInterrupt here)."""
        while self._thread is not None and self._thread.is_alive():
            self._thread.join(timeout=0.5)

    def stop(self) -> None:
        """Stop a server started with `start`."""
        self.server.should_exit = True
        if self._thread is not None:
            self._thread.join(timeout=10)


def warn_public(host: str) -> None:
    """Tell the user when the page is reachable from other machines."""
    if host not in ("127.0.0.1", "localhost", "::1"):
        print(f"warning: serving on {host}: anyone who can reach this machine can read the "
              f"served folder", file=sys.stderr)
