"""Object type from measured features (footprint, height, colour, flat top) against the catalogue.

Each catalogue type predicts the features: its resting size (x long, y across,
z up), its colour as the arm camera renders its lit faces (`COLOUR_GAIN` times
the catalogue's RGB: the renderer's ambient plus diffuse light), and how much
of it is a flat top (`FLAT_SHARE` by shape: a box or a nut lying flat shows a
flat top face, a lying rod a round one, an open container only its rims). The
distance of a measurement to a type is the sum of squared feature differences,
each in units of the feature's spread (`SIGMA_*`). A cut-off
footprint (the mask touches the image border or another object in front)
measures lower bounds of length, width and height only, so there they count
only when the measurement exceeds the prediction, and a cut-off view must be
nearer (`ACCEPT_CUT`) and more decisive (`MARGIN_CUT`). The nearest type is
reported when it is near enough (`ACCEPT`) and nearer than the second by at
least `MARGIN`, and the mask has at least `MIN_PIXELS` pixels; otherwise the
answer is `UNKNOWN`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from domains.catalogue import UNKNOWN
from sim.footprint import Footprint

__all__ = ["UNKNOWN", "Verdict", "classify", "distance", "distances", "top_kind"]
COLOUR_GAIN = 0.90  # rendered lit-face RGB / catalogue RGB (tiny renderer's default light)
SIGMA_LENGTH = 0.006  # m
SIGMA_LENGTH_REL = 0.04  # plus this fraction of the predicted length
SIGMA_WIDTH = 0.004
SIGMA_HEIGHT = 0.004
SIGMA_COLOUR = 0.05  # per channel, 0..1
SIGMA_FLAT = 0.1
FLAT_SHARE = {"flat": 0.62, "round": 0.34, "open": 0.10}  # share of points on the top face
ACCEPT = 25.0  # largest distance (squared sigmas) that still names a type
MARGIN = 4.0  # the nearest type must beat the second by this much
ACCEPT_CUT = 12.0  # the same for a cut-off mask
MARGIN_CUT = 9.0
MIN_PIXELS = 25  # smaller masks are too few pixels to name a type


@dataclass(frozen=True)
class Verdict:
    """The reported type (or UNKNOWN), its distance, and the margin over the runner-up."""

    type: str
    distance: float
    margin: float
    ranking: tuple[tuple[str, float], ...]  # (type, distance), nearest first


def _one_sided(measured: float, predicted: float, cut: bool) -> float:
    return max(measured - predicted, 0.0) if cut else measured - predicted


def top_kind(otype) -> str:
    """"flat", "round" (a lying cylinder) or "open" (a container seen from above)."""
    if otype.container and not otype.cavity_plate:
        return "open"
    return "round" if otype.shape == "cylinder" and otype.axis == "x" else "flat"


@lru_cache(maxsize=4096)
def _rendered(rgb: tuple[float, float, float]) -> np.ndarray:
    """The lit-face colour the camera renders of catalogue colour `rgb`."""
    return COLOUR_GAIN * np.asarray(rgb)


def _prediction(otype) -> tuple:
    """What `distance` takes from a catalogue type: its size, the length's sigma, its
    rendered colour and its flat-top share (kept per type object: catalogue types are
    frozen)."""
    hit = _PREDICTIONS.get(id(otype))
    if hit is None or hit[0] is not otype:
        sx, sy, sz = otype.size
        hit = (otype, sx, sy, sz, SIGMA_LENGTH + SIGMA_LENGTH_REL * sx,
               _rendered(tuple(otype.rgba[:3])), FLAT_SHARE[top_kind(otype)])
        _PREDICTIONS[id(otype)] = hit
    return hit


_PREDICTIONS: dict[int, tuple] = {}


def distance(fp: Footprint, otype, cut: bool = False, colour: np.ndarray | None = None) -> float:
    """Squared-sigma distance of a footprint to one catalogue type (`colour`: the
    footprint's colour as an array, when the caller has it)."""
    _, sx, sy, sz, sigma_length, rendered, flat_share = _prediction(otype)
    dl = _one_sided(fp.length, sx, cut) / sigma_length
    dw = _one_sided(fp.width, sy, cut) / SIGMA_WIDTH
    dh = _one_sided(fp.height, sz, cut) / SIGMA_HEIGHT
    colour = np.asarray(fp.colour) if colour is None else colour
    dc = (colour - rendered) / SIGMA_COLOUR
    df = (fp.flat - flat_share) / SIGMA_FLAT
    return float(dl * dl + dw * dw + dh * dh + df * df + float(dc @ dc))


def _table(types) -> tuple:
    """Every type's predictions as arrays (names, sizes, length sigmas, rendered colours,
    flat-top shares), kept for the last list of types (perception passes one list)."""
    global _LAST_TABLE
    if len(_LAST_TABLE[0]) == len(types) and all(
            a is b for a, b in zip(_LAST_TABLE[0], types, strict=True)):
        return _LAST_TABLE[1]
    rows = [_prediction(t) for t in types]
    table = ([t.name for t in types],
             *(np.array([r[i] for r in rows]) for i in (1, 2, 3, 4)),
             np.array([r[5] for r in rows]).reshape(len(rows), 3),
             np.array([r[6] for r in rows]))
    _LAST_TABLE = (tuple(types), table)
    return table


_LAST_TABLE: tuple = ((), None)


def distances(fp: Footprint, types, cut: bool = False) -> list[float]:
    """`distance` to each of `types`, all at once (the same operations per type, as arrays:
    the colour term's dot product is numpy's, like `distance`'s)."""
    _, sx, sy, sz, sigma_length, rendered, flat_share = _table(types)
    if cut:
        dl = np.maximum(fp.length - sx, 0.0) / sigma_length
        dw = np.maximum(fp.width - sy, 0.0) / SIGMA_WIDTH
        dh = np.maximum(fp.height - sz, 0.0) / SIGMA_HEIGHT
    else:
        dl = (fp.length - sx) / sigma_length
        dw = (fp.width - sy) / SIGMA_WIDTH
        dh = (fp.height - sz) / SIGMA_HEIGHT
    dc = (np.asarray(fp.colour) - rendered) / SIGMA_COLOUR
    df = (fp.flat - flat_share) / SIGMA_FLAT
    return (dl * dl + dw * dw + dh * dh + df * df + np.vecdot(dc, dc)).tolist()


def classify(fp: Footprint, types, cut: bool = False) -> Verdict:
    """The catalogue type (`types`: ObjectType values) the footprint measures, or UNKNOWN."""
    names = _table(types)[0]
    ranking = sorted(zip(names, distances(fp, types, cut), strict=True),
                     key=lambda r: (r[1], r[0]))
    best, d0 = ranking[0]
    d1 = ranking[1][1] if len(ranking) > 1 else float("inf")
    margin = d1 - d0
    accept, need = (ACCEPT_CUT, MARGIN_CUT) if cut else (ACCEPT, MARGIN)
    ok = d0 <= accept and margin >= need and fp.points >= MIN_PIXELS
    name = best if ok else UNKNOWN
    return Verdict(name, d0, margin, tuple(ranking))
