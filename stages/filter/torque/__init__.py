"""Torque-surrogate grasp filter  T~ = (cos a1 + cos a2) / R.

This package reproduces the anchor dataset's grasp filter exactly (to 1e-6;
in practice bit for bit) with a numpy implementation vectorised over grasps,
and keeps the straightforward per-grasp shapely loop as the reference.

Public API: :func:`torque_surrogate` (vectorised), :func:`torque_surrogate_reference`
(shapely loop), :data:`CONTACT_TOL` and :data:`R_EPS` (the definition's
tolerances), and, re-exported from :mod:`domain.grasp_rect`,
:func:`closing_segments` (the one grasp -> segment conversion both use) and
:func:`grasp_corners` (grasp rectangle corners).

Which file holds what
---------------------
* ``reference.py``: the definition of T~ (conventions, rules 1-7, what they
  imply at hull vertices) and the per-grasp shapely loop that implements it
  literally, :func:`torque_surrogate_reference` (the oracle of the tests), with
  ``reference_q``, the same rules for many segments (the fallback of the
  vectorised path);
* ``surrogate.py``: :func:`torque_surrogate`, the entry point: input checks,
  hull, kernels or contour variant;
* ``candidates.py``: mask validation, the candidate points of a mask (pruned
  row extremes) and their shapely hull polygon;
* ``hull.py``: ``Hull``, the per-mask arrays and lazily built tables of the
  kernels and the contact queries of intersection ends; ``hull_of_mask``;
* ``angles.py``: ``AngleTable``, the lookup of support vertices by direction;
* ``geos.py``: GEOS's point-to-segment distance replicated operation for
  operation, and ``R`` from it;
* ``kernels.py``: the numpy kernels (dense O(N x E), O(N log E)) and
  ``torque_hull``, which picks one, runs it in blocks and sends the rows it
  flags ambiguous to the reference rules;
* ``contour.py``: the optional ``boundary="contour"`` variant;
* ``constants.py``: the definition's tolerances and the ambiguity bands of the
  vectorised path.

The grasp-rectangle geometry (closing segments, corners) is
:mod:`domain.grasp_rect`, shared with the cleaning checks and the grasp stage.
"""

from __future__ import annotations

from domain.grasp_rect import closing_segments, grasp_corners
from stages.filter.torque.constants import CONTACT_TOL, R_EPS
from stages.filter.torque.reference import torque_surrogate_reference
from stages.filter.torque.surrogate import torque_surrogate

__all__ = [
    "CONTACT_TOL",
    "R_EPS",
    "closing_segments",
    "grasp_corners",
    "torque_surrogate",
    "torque_surrogate_reference",
]
