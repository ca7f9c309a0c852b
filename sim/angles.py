"""Angle arithmetic shared by the simulation, the skills and the episode loop."""

from __future__ import annotations

import math


def wrap(angle: float) -> float:
    """An angle in (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))
