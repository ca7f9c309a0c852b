"""The viewer in a real browser: headless Chromium (Debian's, driven by Playwright).

One kinematic episode runs with `youbot-agent run --serve`; the page, opened before the
episode starts (--serve-wait), must receive at least 10 live updates. Then the slider
of the finished trace is moved to a step k and the page's fact list must equal
`youbot-agent replay TRACE --step k --json`. The test saves a screenshot of that page in
its temporary folder; with YOUBOT_AGENT_SCREENSHOT=PATH it writes PATH instead, which is
how `make screenshot` renews docs/viewer.png (README shows it) without a test run leaving
the checkout dirty. .ci/run installs Chromium when it is missing.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from agent.trace import read_trace

REPO = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


def _chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    pytest.fail("no Chromium on PATH: `apt-get install chromium` (.ci/run does this)")


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        chrome = pw.chromium.launch(executable_path=_chromium(), headless=True,
                                    args=["--no-sandbox", "--disable-gpu"])
        yield chrome
        chrome.close()


@pytest.fixture(scope="module")
def live_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("live") / "run"
    port = _free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "agent", "run", "--mode", "kinematic", "--out", str(out),
         "--serve", "--port", str(port), "--serve-wait", "60", "--quiet",
         # ~110 sim s at <= 40x: >= 2.7 s of live feed (<= 10 messages/s) on any machine
         "--pace", "40"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=REPO,
        env={**os.environ, "PYTHONUNBUFFERED": "1"})
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:  # until the viewer listens
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
            break
        except OSError:
            assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
            time.sleep(0.1)
    yield proc, out, f"http://127.0.0.1:{port}/"
    proc.send_signal(signal.SIGINT)
    try:
        proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()


def test_live_page_gets_updates_then_the_slider_replays(browser, live_run, tmp_path):
    _proc, out, url = live_run
    page = browser.new_page(viewport={"width": 1500, "height": 1400})
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.goto(url)
    # The episode starts once this page follows the live feed; wait for its end.
    page.wait_for_selector("body[data-finished='1']", state="attached", timeout=90_000)
    updates = int(page.get_attribute("body", "data-live-updates") or 0)
    assert updates >= 10, f"only {updates} live updates reached the page"
    def status() -> str:
        try:
            return json.loads((out / "summary.json").read_text())["status"]
        except (OSError, ValueError, KeyError):
            return ""

    deadline = time.monotonic() + 30  # the pictures and the final summary follow the last event
    while status() in ("", "RUNNING") and time.monotonic() < deadline:
        time.sleep(0.2)
    assert status() == "COMPLETED", status()
    assert (out / "map.png").exists() and (out / "timeline.png").exists()
    assert "COMPLETED" in page.inner_text("#episode-line")
    assert page.locator("#p-map svg text", has_text="S5").count() >= 1  # station names
    assert page.locator("#p-timeline svg rect").count() >= 10  # skill bars
    assert page.get_attribute("#camera", "src").startswith("/files/frames/")

    trace = out / "trace.jsonl"

    def page_facts() -> dict[str, str]:
        return dict(page.eval_on_selector_all(
            "#facts li", "items => items.map(li => [li.dataset.id, li.childNodes[2].textContent])"))

    def replay_json(step: int) -> dict:
        return json.loads(subprocess.run(
            [sys.executable, "-m", "agent", "replay", str(trace), "--step", str(step), "--json"],
            capture_output=True, text=True, check=True, cwd=REPO).stdout)

    # The live feed sent the fact list once and then deltas: at the end it must be replay's.
    final = replay_json(len(list(read_trace(trace))) - 1)
    page.wait_for_selector(f"body[data-step='{final['step']}']", state="attached")
    page.uncheck("#hide-static")
    assert page_facts() == final["facts"]

    # Move the slider of the finished trace to step k; the fact list must be replay's.
    ticks = [e["seq"] for e in read_trace(trace) if e["kind"] == "tick"]
    k = ticks[len(ticks) // 2] + 3  # mid-episode, a few fact changes after a tick
    page.fill("#slider", str(k))
    page.wait_for_selector(f"body[data-step='{k}']", state="attached", timeout=10_000)
    shown = page_facts()
    expected = replay_json(k)
    assert shown == expected["facts"]
    assert len(shown) > 100 and shown != final["facts"]
    changes = page.eval_on_selector_all("#changes li", "items => items.length")
    assert changes == len(expected["changes"])

    # Play advances the step; pause stops it.
    page.check("#hide-static")
    page.click("#play")
    deadline = time.monotonic() + 10
    while int(page.get_attribute("body", "data-step") or 0) <= k:
        assert time.monotonic() < deadline, "play did not advance the step"
        time.sleep(0.1)
    page.click("#play")

    last = expected["last_step"]
    page.fill("#slider", str(last))
    page.wait_for_selector(f"body[data-step='{last}']", state="attached")
    page.locator("header").scroll_into_view_if_needed()
    screenshot = Path(os.environ.get("YOUBOT_AGENT_SCREENSHOT") or tmp_path / "viewer.png")
    screenshot.parent.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(screenshot), full_page=True)
    assert screenshot.stat().st_size > 20_000
    assert errors == []
    page.close()
