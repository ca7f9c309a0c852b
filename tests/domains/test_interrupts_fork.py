"""A signal that lands inside a fork hook is held, not lost and not printed.

Python calls `os.register_at_fork` hooks (logging's lock, ...) around every fork; an
exception raised in one is dropped ("Exception ignored in ...", with a traceback on
stderr) and can leave logging's lock held. Each case runs a small script in a fresh
interpreter (so pytest's own handlers stay untouched): a hook registered before
`interrupts.install()` raises SIGTERM at itself while `subprocess` forks, before the
fork or after it; the signal must come out as `Interrupted(SIGTERM)` at the next
safe point, with nothing on stderr.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

SCRIPT = """
import logging, os, signal, subprocess
fired = []
def hook():
    if not fired:
        fired.append(1)
        signal.raise_signal(signal.SIGTERM)
os.register_at_fork({where}=hook)  # before install(): inside the window install() guards
from domains import interrupts
interrupts.install()
try:
    # preexec_fn: only then does subprocess run the fork hooks (as planning/fd.py does)
    subprocess.run(["true"], check=True, preexec_fn=lambda: None)
    logging.getLogger("x").warning("logging still works after the fork")
    interrupts.raise_pending()
    print("signal lost")
except interrupts.Interrupted as exc:
    print("interrupted", exc.signum, "child ran:", bool(fired))
"""


@pytest.mark.parametrize("where", ["before", "after_in_parent"])
def test_sigterm_inside_a_fork_hook_is_raised_at_the_next_safe_point(where: str) -> None:
    done = subprocess.run([sys.executable, "-c", SCRIPT.format(where=where)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "interrupted 15 child ran: True", (done.stdout, done.stderr)
    assert done.stderr.strip() == "logging still works after the fork", done.stderr
