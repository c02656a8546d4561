"""The numbers that the files of :mod:`stages.filter.torque` share.

Two belong to the definition of T~ (:mod:`stages.filter.torque.reference`, rules 3 and 6):
:data:`CONTACT_TOL` and :data:`R_EPS`.

The others are the bands of the ambiguity filter of the vectorised path: rows
for which a rounding error could change a discrete outcome are recomputed with
the reference routine (which rows: :mod:`stages.filter.torque.kernels`).  The
numpy path's own errors are ~1e-12 px on 416 x 416 images, far inside these
bands.

:data:`DENSE_CHUNK` bounds the memory of every (rows x E) array, in the hull's
contact queries and in the dense kernel alike.
"""

from __future__ import annotations

__all__ = [
    "CONTACT_TOL",
    "R_EPS",
    "LEN_TOL",
    "SIN_TOL",
    "THRESH_TOL",
    "NEAR_TOL",
    "VERTEX_TOL",
    "INNER_OFFSET",
    "DENSE_CHUNK",
]

#: A point is a contact iff it lies within this distance [px] of a hull edge.
CONTACT_TOL = 1e-3
#: Added to the centroid-to-segment distance [px] so that R > 0.
R_EPS = 1e-5

# Ambiguity bands of the vectorised path (which rows they flag: kernels.py).
LEN_TOL = 1e-6  # [px] intersection shorter than this, or line this close to supporting the hull
SIN_TOL = 1e-5  # |sin| of a crossing angle below this: ill-conditioned crossing parameter
THRESH_TOL = 1e-7  # [px] a contact distance this close to CONTACT_TOL
NEAR_TOL = CONTACT_TOL + 1e-6  # [px] line-distance prefilter for exact edge distances
VERTEX_TOL = 1e-7  # [px] a clipped intersection end this close to a hull vertex (GEOS noding there)
INNER_OFFSET = 2e-3  # [px] inner parallel polygon: points inside it are > 1e-3 from every edge

DENSE_CHUNK = 1024  # rows per block where an (rows x E) array is formed
