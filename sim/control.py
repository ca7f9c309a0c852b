"""The status every controller reports once per step: IDLE, RUNNING, DONE or FAILED + reason."""

from __future__ import annotations

from dataclasses import dataclass

IDLE = "IDLE"
RUNNING = "RUNNING"
DONE = "DONE"
FAILED = "FAILED"


@dataclass(frozen=True)
class Control:
    """A controller's state, a short failure reason code, and progress in 0..1."""

    state: str = IDLE
    reason: str = ""
    progress: float = 0.0

    @property
    def running(self) -> bool:
        """Whether the command is still being executed."""
        return self.state == RUNNING

    @property
    def done(self) -> bool:
        """Whether the command finished successfully."""
        return self.state == DONE

    @property
    def failed(self) -> bool:
        """Whether the command failed (see `reason`)."""
        return self.state == FAILED
