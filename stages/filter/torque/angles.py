"""Angle lookup table: the first entry of a cyclic, strictly increasing angle table above a query.

:class:`stages.filter.torque.hull.Hull` keeps its edge directions in an
:class:`AngleTable` to find, per segment direction, the support vertices of the
segment's line with one table lookup (``searchsorted`` only for the few queries
next to a bin edge), in the O(N log E) kernel
(:func:`stages.filter.torque.kernels.hull_block`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["ANGLE_BINS", "LUT_LO", "LUT_SCALE", "AngleTable", "monotone_angles"]

ANGLE_BINS = 4096  # bins of the angle lookup tables


class AngleTable:
    """First index, cyclically, of a strictly increasing angle table > a query.

    ``om``: (E,) strictly increasing angles spanning less than 2 pi, starting
    in [-pi, pi].  For a query ``phi`` in [-2 pi, 2 pi], :meth:`first_after`
    returns the index ``i`` of the smallest ``om[i] + 2 pi k`` that is
    > ``phi`` -- the same as ``searchsorted(ext, phi, "right") % E`` with
    ``ext`` the periodic extension -- from a table of ``ANGLE_BINS`` bins:
    the answer itself for a bin that no table angle comes within 2e-9 of
    (the same for every query in it), ``searchsorted`` for the few queries in
    the other bins (much faster than ``searchsorted`` on all the unsorted
    queries).
    """

    def __init__(self, om: np.ndarray):
        n = self.n = om.size
        ext = np.concatenate([om - 2.0 * _TWO_PI, om - _TWO_PI, om, om + _TWO_PI, _INF1])
        self.ext = ext
        # lut[i] = (entries <= lower edge of bin i - 1e-9) % E = searchsorted(ext, b[i] - 1e-9, "right") % E:
        # entry j is counted from bin pos[j] on (pos sorted), so value v holds on bins [pos[v-1], pos[v])
        pos = np.searchsorted(_LUT_EDGES, ext[:-1], side="left")
        np.minimum(pos, ANGLE_BINS, out=pos)
        runs = np.empty(pos.size + 1, dtype=pos.dtype)
        runs[0] = pos[0]
        np.subtract(pos[1:], pos[:-1], out=runs[1:-1])
        runs[-1] = ANGLE_BINS - pos[-1]
        lut = np.repeat(np.arange(ext.size) % n, runs)
        # bins whose queries an entry v can separate (v in (b[i] - 1e-9, phi] for
        # phi in bin i; the bin index of a query is exact up to ~1e-15): with
        # b[pos - 1] - 1e-9 < v <= b[pos] - 1e-9 this is bin pos - 1, and also
        # bin pos - 2 when v is within ~1e-9 above b[pos - 1] - 1e-9.  Their
        # queries go to searchsorted.  (Indices -1, -2 only mark the last bins,
        # which no query in [-2 pi, 2 pi] reaches.)
        pos -= 1
        lut[pos] = -1
        low = pos[ext[:-1] < _LUT_EDGES.take(pos) + 2e-9]
        lut[low - 1] = -1
        self.lut = lut

    def first_after(self, phi: np.ndarray) -> np.ndarray:
        b = phi - LUT_LO
        b *= LUT_SCALE
        idx = self.lut.take(b.astype(np.intp))
        bad = (idx < 0).ravel().nonzero()[0]  # phi may be 2-D
        if bad.size:
            idx.flat[bad] = np.searchsorted(self.ext, phi.flat[bad], side="right") % self.n
        return idx


_TWO_PI = 2.0 * np.pi
_INF1 = np.array([np.inf])
LUT_LO = -_TWO_PI - 0.25  # range of the angle lookup tables: [-2 pi, 2 pi] and a margin
LUT_SCALE = ANGLE_BINS / ((_TWO_PI + 0.25) - LUT_LO)
_LUT_EDGES = (LUT_LO + np.arange(ANGLE_BINS + 1) / LUT_SCALE) - 1e-9  # lower bin edges - 1e-9


def monotone_angles(ang: np.ndarray) -> np.ndarray | None:
    """Unwrap cyclic angles to start at ang[0]; None unless strictly increasing."""
    om = ang[0] + np.mod(ang - ang[0], 2.0 * np.pi)
    if om.size > 1 and not (om[1:] > om[:-1]).all():
        return None
    return om
