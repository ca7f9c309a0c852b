"""`youbot-agent run --serve`: the viewer in a process of its own, following the run's trace.

The episode only writes its trace (as always); a child process (`python -m agent view
OUT`) reads it as it grows and feeds the page, so serving costs the episode no Python
time (no shared interpreter lock) and a crashed page cannot stop the run. The child
reports on its stdout when it listens and when the first live page connects; `wait_for_page`
lets the episode start only once somebody is watching. The child ends when its stdin (a
pipe from this process) closes, so it never outlives the run, even a killed one.
"""

from __future__ import annotations

import subprocess
import sys
import threading
from pathlib import Path

from agent.view.sources import TRACE_FILE, ViewError

READY_S = 30.0


class LiveViewer:
    """The child viewer process for one run folder."""

    def __init__(self, out: Path, port: int, host: str = "127.0.0.1") -> None:
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        (self.out / TRACE_FILE).unlink(missing_ok=True)  # the episode rewrites it anyway
        self.url = ""
        self._ready = threading.Event()
        self._connected = threading.Event()
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "agent", "view", str(self.out), "--port", str(port),
             "--host", host, "--until-stdin-closes"], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, stderr=None, text=True, bufsize=1)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        if not self._ready.wait(READY_S) or not self.url:
            self.close()
            raise ViewError(f"the viewer did not start on {host}:{port} (port in use?)")

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            line = line.rstrip("\n")
            if line.startswith("serving ") and " at " in line:
                self.url = line.split(" at ", 1)[1].split(" ", 1)[0]
                self._ready.set()
            elif line == "live viewer connected":
                self._connected.set()
            print(f"[view] {line}", file=sys.stderr, flush=True)
        self._ready.set()  # the child ended: do not wait for it

    def wait_for_page(self, timeout_s: float) -> bool:
        """Block until a page follows the live feed (or `timeout_s`); whether one does."""
        return self._connected.wait(timeout_s)

    def wait(self) -> None:
        """Block until the child ends (Ctrl-C raises KeyboardInterrupt here)."""
        while self.proc.poll() is None:
            try:
                self.proc.wait(timeout=0.5)
            except subprocess.TimeoutExpired:
                continue

    def close(self) -> None:
        """Stop the child process."""
        if self.proc.stdin is not None and not self.proc.stdin.closed:
            self.proc.stdin.close()
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
