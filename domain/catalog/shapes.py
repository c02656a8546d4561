"""The 2-D part geometry of ``prompts/catalog.yaml``: the :class:`Shape` type and its parser.

Geometry conventions (see the header of ``prompts/catalog.yaml``)
-----------------------------------------------------------------
Shapes live in the *object frame*: x to the right along the object's long
axis, y DOWN (image convention), units are fractions of the object's length;
shapes fit in x, y in [-0.5, 0.5] (validation allows [-0.6, 0.6]).
Angles (``angle``, ring ``arc``) are in degrees, measured from +x towards +y
(clockwise on screen, as in OpenCV).

Shape parameters after loading (defaults filled in, coordinates as tuples):

* ``rect``    : center (x, y), size (w, h), radius (corner radius, 0), angle (0)
* ``ellipse`` : center (x, y), radii (rx, ry), angle (0)
* ``polygon`` : points ((x, y), ...) with >= 3 points
* ``ring``    : center, radii (rx, ry) of the band's centre line, thickness
                (band width; the band spans radius +- thickness/2),
                arc (start_deg, end_deg) default (0, 360), angle (0)
* ``line``    : points (>= 2, a polyline), width
* every shape: z (draw order within the object, default 0; ties keep list
               order, later on top)
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Mapping

from domain.catalog.fields import Ctx, as_num, as_pair, check_keys

SHAPE_TYPES = ("rect", "ellipse", "polygon", "ring", "line")

COORD_LIMIT = 0.6


@dataclass(frozen=True)
class Shape:
    type: str
    params: Mapping[str, Any]

    @property
    def z(self) -> float:
        return float(self.params.get("z", 0.0))


_SHAPE_FIELDS: dict[str, tuple[set[str], set[str]]] = {
    # type: (allowed, required)  -- 'type' and 'z' are always allowed
    "rect": ({"center", "size", "radius", "angle"}, {"center", "size"}),
    "ellipse": ({"center", "radii", "angle"}, {"center", "radii"}),
    "polygon": ({"points"}, {"points"}),
    "ring": ({"center", "radii", "thickness", "arc", "angle"}, {"center", "radii", "thickness"}),
    "line": ({"points", "width"}, {"points", "width"}),
}


def _points(ctx: Ctx, v: Any, fld: str, min_n: int) -> tuple[tuple[float, float], ...]:
    if not isinstance(v, list) or len(v) < min_n:
        raise ctx.error(f"expected a list of >= {min_n} [x, y] points, got {v!r}", fld)
    return tuple(as_pair(ctx, p, fld) for p in v)


def _check_extent(ctx: Ctx, lo_x: float, hi_x: float, lo_y: float, hi_y: float, fld: str) -> None:
    lim = COORD_LIMIT + 1e-9
    if lo_x < -lim or hi_x > lim or lo_y < -lim or hi_y > lim:
        raise ctx.error(
            f"shape extends outside [-{COORD_LIMIT}, {COORD_LIMIT}] "
            f"(x {lo_x:.3f}..{hi_x:.3f}, y {lo_y:.3f}..{hi_y:.3f})", fld)


def _rot_extent(cx: float, cy: float, hx: float, hy: float, angle: float, ellipse: bool):
    a = math.radians(angle)
    c, s = abs(math.cos(a)), abs(math.sin(a))
    if ellipse:
        ex = math.sqrt((hx * c) ** 2 + (hy * s) ** 2)
        ey = math.sqrt((hx * s) ** 2 + (hy * c) ** 2)
    else:
        ex = hx * c + hy * s
        ey = hx * s + hy * c
    return cx - ex, cx + ex, cy - ey, cy + ey


def _ring_extent(p: Mapping[str, Any]) -> tuple[float, float, float, float]:
    """Extent of a ring's band over its arc only (sampled every ~2 degrees)."""
    (cx, cy), (rx, ry), h = p["center"], p["radii"], p["thickness"] / 2
    a0, a1 = p["arc"]
    n = max(2, int(math.ceil((a1 - a0) / 2.0)) + 1)
    a = math.radians(p["angle"])
    c, s = math.cos(a), math.sin(a)
    xs, ys = [], []
    for i in range(n):
        t = math.radians(a0 + (a1 - a0) * i / (n - 1))
        for r_x, r_y in ((rx + h, ry + h), (rx - h, ry - h)):
            x, y = r_x * math.cos(t), r_y * math.sin(t)
            xs.append(cx + c * x - s * y)
            ys.append(cy + s * x + c * y)
    return min(xs), max(xs), min(ys), max(ys)


def parse_shape(ctx: Ctx, raw: Any) -> Shape:
    if not isinstance(raw, Mapping):
        raise ctx.error(f"a shape must be a mapping, got {raw!r}")
    stype = raw.get("type")
    if stype not in _SHAPE_FIELDS:
        raise ctx.error(f"unknown shape type {stype!r} (known: {', '.join(SHAPE_TYPES)})", "type")
    allowed, required = _SHAPE_FIELDS[stype]
    check_keys(ctx, raw, allowed | {"type", "z"}, required, f"{stype} shape")
    p: dict[str, Any] = {"z": as_num(ctx, raw.get("z", 0), "z")}
    if stype == "rect":
        p["center"] = as_pair(ctx, raw["center"], "center")
        p["size"] = as_pair(ctx, raw["size"], "size", positive=True)
        p["radius"] = as_num(ctx, raw.get("radius", 0), "radius", nonneg=True)
        p["angle"] = as_num(ctx, raw.get("angle", 0), "angle")
        if p["radius"] > min(p["size"]) / 2 + 1e-9:
            raise ctx.error("corner radius exceeds half the smaller side", "radius")
        _check_extent(ctx, *_rot_extent(*p["center"], p["size"][0] / 2, p["size"][1] / 2,
                                        p["angle"], False), "center")
    elif stype == "ellipse":
        p["center"] = as_pair(ctx, raw["center"], "center")
        p["radii"] = as_pair(ctx, raw["radii"], "radii", positive=True)
        p["angle"] = as_num(ctx, raw.get("angle", 0), "angle")
        _check_extent(ctx, *_rot_extent(*p["center"], *p["radii"], p["angle"], True), "center")
    elif stype == "polygon":
        pts = _points(ctx, raw["points"], "points", 3)
        p["points"] = pts
        xs, ys = [q[0] for q in pts], [q[1] for q in pts]
        _check_extent(ctx, min(xs), max(xs), min(ys), max(ys), "points")
    elif stype == "ring":
        p["center"] = as_pair(ctx, raw["center"], "center")
        p["radii"] = as_pair(ctx, raw["radii"], "radii", positive=True)
        p["thickness"] = as_num(ctx, raw["thickness"], "thickness", positive=True)
        p["arc"] = as_pair(ctx, raw.get("arc", [0, 360]), "arc")
        p["angle"] = as_num(ctx, raw.get("angle", 0), "angle")
        if not p["arc"][0] < p["arc"][1] <= p["arc"][0] + 360 + 1e-9:
            raise ctx.error(f"arc must satisfy start < end <= start + 360, got {list(p['arc'])}", "arc")
        if p["thickness"] / 2 >= min(p["radii"]):
            raise ctx.error("thickness/2 must be smaller than both radii", "thickness")
        _check_extent(ctx, *_ring_extent(p), "center")
    elif stype == "line":
        pts = _points(ctx, raw["points"], "points", 2)
        p["points"] = pts
        p["width"] = as_num(ctx, raw["width"], "width", positive=True)
        h = p["width"] / 2
        xs, ys = [q[0] for q in pts], [q[1] for q in pts]
        _check_extent(ctx, min(xs) - h, max(xs) + h, min(ys) - h, max(ys) + h, "points")
    return Shape(type=stype, params=MappingProxyType(p))
