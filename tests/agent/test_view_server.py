"""The viewer's server over real HTTP (uvicorn on 127.0.0.1): routes, state, and its limits.

Traversal attempts are sent byte for byte (http.client does not normalise paths) and
must never return a file outside the served folder; a secret file next to the folder
and a symlink pointing out of it are the bait.
"""

from __future__ import annotations

import http.client
import json
import os
from pathlib import Path

import pytest

from agent.replay import replay
from agent.trace import TraceWriter, read_trace
from agent.view.server import MAX_URL, ViewServer, safe_file
from agent.view.sources import open_site

SECRET = "top-secret-line"


def _trace(root: Path) -> Path:
    with TraceWriter(root / "trace.jsonl") as trace:
        trace.emit("episode-start", task="BTT<...>", strategy="s", faults="none", seed=0,
                   mode="kinematic")
        trace.emit("assert", fact="f-1", text="(wm-fact (predicate on) (args r20-1 s1))")
        trace.emit("tick", step=1)
        trace.emit("assert", fact="f-2", text="(wm-fact (predicate at) (args youbot s1))")
        trace.emit("retract", fact="f-1", text="(wm-fact (predicate on) (args r20-1 s1))")
        trace.emit("episode-end", status="COMPLETED", goals_achieved=1, goals_total=1)
    return root / "trace.jsonl"


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    base = tmp_path_factory.mktemp("view")
    (base / "secret.txt").write_text(SECRET)
    root = base / "run"
    root.mkdir()
    _trace(root)
    (root / "frames").mkdir()
    (root / "frames" / "frame-000001.png").write_bytes(b"\x89PNG fake")
    os.symlink(base / "secret.txt", root / "frames" / "link.png")
    server = ViewServer(open_site(root), port=0, announce=False)
    server.start()
    yield server, root
    server.stop()


def _get(server: ViewServer, path: str, method: str = "GET", body: bytes | None = None,
         headers: dict[str, str] | None = None) -> tuple[int, bytes]:
    host, port = server.server.servers[0].sockets[0].getsockname()[:2]
    conn = http.client.HTTPConnection(host, port, timeout=10)
    conn.putrequest(method, path, skip_host=False, skip_accept_encoding=True)
    for key, value in (headers or {}).items():
        conn.putheader(key, value)
    if body is not None:
        conn.putheader("Content-Length", str(len(body)))
    conn.endheaders(body)
    response = conn.getresponse()
    data = response.read()
    conn.close()
    return response.status, data


def test_binds_localhost_by_default_and_serves_the_page(served):
    server, _ = served
    assert server.server.servers[0].sockets[0].getsockname()[0] == "127.0.0.1"
    status, body = _get(server, "/")
    assert status == 200 and b"youbot-agent view" in body
    for name in ("app.js", "style.css"):
        assert _get(server, f"/static/{name}")[0] == 200


def test_serves_files_inside_the_folder(served):
    server, _ = served
    assert _get(server, "/files/frames/frame-000001.png") == (200, b"\x89PNG fake")


@pytest.mark.parametrize("path", [
    "/../../etc/passwd",
    "/files/../../etc/passwd",
    "/files/../secret.txt",
    "/files/frames/../../secret.txt",
    "/files/%2e%2e/secret.txt",
    "/files/%2e%2e%2fsecret.txt",
    "/files/%2E%2E%2F%2E%2E%2Fetc%2Fpasswd",
    "/files/..%2fsecret.txt",
    "/files/%252e%252e%252fsecret.txt",
    "/files/%25252e%25252e%25252fsecret.txt",
    "/files/%c0%ae%c0%ae/secret.txt",
    "/files/..%5csecret.txt",
    "/files/..\\secret.txt",
    "/files//etc/passwd",
    "/files/%2fetc%2fpasswd",
    "/files/./../secret.txt",
    "/files/frames/link.png",
    "/files/frames/%00/../../secret.txt",
    "/static/../server.py",
    "/static/..%2fserver.py",
    "/static/%2e%2e%2f%2e%2e%2fcli.py",
    "/etc/passwd",
])
def test_traversal_is_404_and_never_leaks(served, path):
    server, _ = served
    status, body = _get(server, path)
    assert status == 404, (path, status)
    assert SECRET.encode() not in body and b"root:" not in body


def test_safe_file_rejects_what_leaves_the_root(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "ok.txt").write_text("x")
    assert safe_file(tmp_path / "a", "ok.txt") == (tmp_path / "a" / "ok.txt").resolve()
    for rel in ("../a/ok.txt", "", "/etc/passwd", "%2e%2e/x", "a\\b", "./ok.txt", "missing"):
        assert safe_file(tmp_path / "a", rel) is None, rel


def test_read_only_and_bounded(served):
    server, _ = served
    assert _get(server, "/api/site", method="POST", body=b"")[0] == 405
    assert _get(server, "/files/frames/frame-000001.png", method="PUT", body=b"x")[0] == 405
    assert _get(server, "/api/site", body=b"{}")[0] == 413
    assert _get(server, "/api/state?trace=0&x=" + "a" * MAX_URL)[0] == 414
    assert _get(server, "/api/state?trace=7")[0] == 404
    assert _get(server, "/api/state?trace=../0")[0] == 404
    assert _get(server, "/api/state?trace=0&step=abc")[0] == 400


def test_state_at_a_step_is_replay(served):
    server, root = served
    events = list(read_trace(root / "trace.jsonl"))
    for step in range(len(events)):
        status, body = _get(server, f"/api/state?trace=0&step={step}")
        assert status == 200
        state = json.loads(body)
        assert dict(state["facts"]) == replay(events, step).facts
        assert state["step"] == step and state["last_step"] == len(events) - 1
    state = json.loads(_get(server, "/api/state?trace=0")[1])
    assert state["finished"] and state["end"]["status"] == "COMPLETED"


def test_live_feed_sends_state_then_finished(served):
    server, _ = served
    status, body = _get(server, "/api/live?trace=0")
    assert status == 200
    text = body.decode()
    assert text.count("event: state") == 1 and "event: finished" in text
    data = json.loads(text.split("data: ", 1)[1].split("\n", 1)[0])
    assert [f[0] for f in data["facts"]] == ["f-2"]


def test_a_rewritten_trace_is_read_from_the_start(tmp_path):
    _trace(tmp_path)
    site = open_site(tmp_path)
    assert len(site.traces[0].events) == 6
    with TraceWriter(tmp_path / "trace.jsonl") as trace:  # same inode, new content
        trace.emit("episode-start", task="again", strategy="s", faults="none", seed=1,
                   mode="kinematic")
        for k in range(20):
            trace.emit("assert", fact=f"f-{k}", text=f"(x {k})")
    site.traces[0].refresh()
    assert len(site.traces[0].events) == 21
    assert site.traces[0].cursor.replay.facts["f-19"] == "(x 19)"
