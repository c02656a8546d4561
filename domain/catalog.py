"""Typed loader for the offline object catalog (``prompts/catalog.yaml``),
the material / colour / surface table (``prompts/materials.yaml``) and the
LVIS v1 vocabulary (``prompts/lvis_v1_categories.tsv``).

Only PyYAML and the standard library are used.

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

Colour rules (used by the renderer)
-----------------------------------
A part with its own ``materials`` takes one of those; otherwise it uses the
object's material (the material a scene names for the object).  A part may
carry a fixed ``color`` [r, g, b] (a banana peel, an apple stem, a pink
eraser) that replaces its material's colour.  A colour word given by a scene
tints only the parts that use the object's material, and wins over a part
``color``.  A material whose colour is null and a part without a ``color``
get a random hue (one hue per object for the parts using its material).

``colors`` on an object is ``true`` / ``false`` or a list of allowed colour
words (e.g. an apple: [red, green, yellow]); it loads as ``colors: bool``
plus ``color_words: tuple`` (empty = any word of the colour table).
"""
from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any, Mapping

import yaml

__all__ = [
    "PROMPTS_DIR",
    "SHAPE_TYPES",
    "MATERIAL_TEXTURES",
    "SURFACE_TEXTURES",
    "CatalogError",
    "Shape",
    "Part",
    "CatalogObject",
    "Material",
    "Surface",
    "LvisCategory",
    "Catalog",
    "load_catalog",
    "load_lvis",
]

REPO_ROOT = Path(__file__).resolve().parent.parent
PROMPTS_DIR = REPO_ROOT / "prompts"
DEFAULT_CATALOG = PROMPTS_DIR / "catalog.yaml"
DEFAULT_MATERIALS = PROMPTS_DIR / "materials.yaml"
DEFAULT_LVIS = PROMPTS_DIR / "lvis_v1_categories.tsv"

SHAPE_TYPES = ("rect", "ellipse", "polygon", "ring", "line")
MATERIAL_TEXTURES = (
    "flat", "metal", "grain", "speckle", "fabric", "glass",
    "plastic", "ceramic", "rubber", "paper", "marble",
)
# Surfaces may also be tiled or checkered.
SURFACE_TEXTURES = MATERIAL_TEXTURES + ("tiles", "checker")

COORD_LIMIT = 0.6
_KEY_RE = re.compile(r"^[a-z][a-z0-9_]*$")


class CatalogError(ValueError):
    """A catalog / materials / LVIS file is malformed.  The message names the
    file, the object key (where there is one) and the field."""


# --------------------------------------------------------------------------
# dataclasses
# --------------------------------------------------------------------------
RGB = tuple[int, int, int]


@dataclass(frozen=True)
class Shape:
    type: str
    params: Mapping[str, Any]

    @property
    def z(self) -> float:
        return float(self.params.get("z", 0.0))


@dataclass(frozen=True)
class Part:
    name: str
    materials: tuple[str, ...]
    shapes: tuple[Shape, ...]
    color: RGB | None = None  # fixed colour (natural parts); see module doc


@dataclass(frozen=True)
class CatalogObject:
    key: str
    name: str
    plural: str
    lvis: str
    length: tuple[float, float]
    attributes: tuple[str, ...]
    materials: tuple[str, ...]
    colors: bool
    parts: tuple[Part, ...]
    color_words: tuple[str, ...] = ()  # allowed colour words; () = any (if colors)

    @property
    def part_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parts)

    def part(self, name: str) -> Part:
        for p in self.parts:
            if p.name == name:
                return p
        raise KeyError(name)


@dataclass(frozen=True)
class Material:
    name: str
    color: RGB | None
    jitter: int
    texture: str
    alpha: float


@dataclass(frozen=True)
class Surface:
    phrase: str
    texture: str
    color: RGB
    jitter: int


@dataclass(frozen=True)
class LvisCategory:
    id: int
    name: str
    text: str


@dataclass(frozen=True)
class Catalog:
    objects: Mapping[str, CatalogObject]
    materials: Mapping[str, Material]
    colors: Mapping[str, RGB]
    surfaces: tuple[Surface, ...]
    _surface_index: Mapping[str, Surface] = field(default_factory=lambda: MappingProxyType({}),
                                                 repr=False, compare=False)

    def get(self, key: str | None, default: CatalogObject | None = None) -> CatalogObject | None:
        """The object with this key, or ``default`` (None) when there is none."""
        if key is None:
            return default
        return self.objects.get(key, default)

    def __contains__(self, key: object) -> bool:
        return key in self.objects

    def __len__(self) -> int:
        return len(self.objects)

    def keys(self) -> tuple[str, ...]:
        return tuple(self.objects)

    @property
    def surface_phrases(self) -> tuple[str, ...]:
        return tuple(s.phrase for s in self.surfaces)

    def get_surface(self, phrase: str) -> Surface | None:
        if self._surface_index:
            return self._surface_index.get(phrase)
        for s in self.surfaces:
            if s.phrase == phrase:
                return s
        return None


# --------------------------------------------------------------------------
# small validation helpers
# --------------------------------------------------------------------------
class _Ctx:
    """Builds error messages: ``FILE: object 'KEY': field 'FIELD': problem``."""

    def __init__(self, file: Path, key: str | None = None, prefix: str = ""):
        self.file = file
        self.key = key
        self.prefix = prefix

    def sub(self, name: str) -> "_Ctx":
        return _Ctx(self.file, self.key, f"{self.prefix}.{name}" if self.prefix else name)

    def with_key(self, key: str | None) -> "_Ctx":
        return _Ctx(self.file, key, "")

    def error(self, problem: str, fld: str | None = None) -> CatalogError:
        where = [str(self.file)]
        if self.key is not None:
            where.append(f"object '{self.key}'")
        f = ".".join(x for x in (self.prefix, fld) if x)
        if f:
            where.append(f"field '{f}'")
        return CatalogError(": ".join(where) + ": " + problem)


def _is_num(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _num(ctx: _Ctx, v: Any, fld: str, *, positive: bool = False, nonneg: bool = False) -> float:
    if not _is_num(v):
        raise ctx.error(f"expected a number, got {v!r}", fld)
    if positive and v <= 0:
        raise ctx.error(f"must be > 0, got {v!r}", fld)
    if nonneg and v < 0:
        raise ctx.error(f"must be >= 0, got {v!r}", fld)
    return float(v)


def _pair(ctx: _Ctx, v: Any, fld: str, *, positive: bool = False) -> tuple[float, float]:
    if not isinstance(v, (list, tuple)) or len(v) != 2 or not all(_is_num(x) for x in v):
        raise ctx.error(f"expected [number, number], got {v!r}", fld)
    if positive and not all(x > 0 for x in v):
        raise ctx.error(f"values must be > 0, got {v!r}", fld)
    return (float(v[0]), float(v[1]))


def _rgb(ctx: _Ctx, v: Any, fld: str) -> RGB:
    if (not isinstance(v, (list, tuple)) or len(v) != 3
            or not all(isinstance(x, int) and not isinstance(x, bool) and 0 <= x <= 255 for x in v)):
        raise ctx.error(f"expected [r, g, b] with integers 0..255, got {v!r}", fld)
    return (int(v[0]), int(v[1]), int(v[2]))


def _str(ctx: _Ctx, v: Any, fld: str) -> str:
    if not isinstance(v, str) or not v.strip():
        raise ctx.error(f"expected a non-empty string, got {v!r}", fld)
    return v.strip()


def _str_list(ctx: _Ctx, v: Any, fld: str, *, min_len: int = 0) -> tuple[str, ...]:
    if not isinstance(v, list) or not all(isinstance(x, str) and x.strip() for x in v):
        raise ctx.error(f"expected a list of strings, got {v!r}", fld)
    if len(v) < min_len:
        raise ctx.error(f"needs at least {min_len} entries, got {len(v)}", fld)
    out = tuple(x.strip() for x in v)
    if len(set(out)) != len(out):
        raise ctx.error(f"duplicate entries in {list(out)!r}", fld)
    return out


def _check_keys(ctx: _Ctx, d: Mapping, allowed: set[str], required: set[str], what: str) -> None:
    for k in d:
        if k not in allowed:
            raise ctx.error(f"unknown field in {what} (allowed: {sorted(allowed)})", str(k))
    for k in required:
        if k not in d:
            raise ctx.error(f"missing required field in {what}", k)


def _read_yaml(path: Path) -> Any:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise CatalogError(f"{path}: cannot read: {e}") from e
    try:
        return yaml.load(text, Loader=_YAML_LOADER)
    except yaml.YAMLError as e:
        raise CatalogError(f"{path}: invalid YAML: {e}") from e


# libyaml's safe loader when PyYAML has it (10x faster on the 4,000-line catalog); the same documents
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


# --------------------------------------------------------------------------
# shapes
# --------------------------------------------------------------------------
_SHAPE_FIELDS: dict[str, tuple[set[str], set[str]]] = {
    # type: (allowed, required)  -- 'type' and 'z' are always allowed
    "rect": ({"center", "size", "radius", "angle"}, {"center", "size"}),
    "ellipse": ({"center", "radii", "angle"}, {"center", "radii"}),
    "polygon": ({"points"}, {"points"}),
    "ring": ({"center", "radii", "thickness", "arc", "angle"}, {"center", "radii", "thickness"}),
    "line": ({"points", "width"}, {"points", "width"}),
}


def _points(ctx: _Ctx, v: Any, fld: str, min_n: int) -> tuple[tuple[float, float], ...]:
    if not isinstance(v, list) or len(v) < min_n:
        raise ctx.error(f"expected a list of >= {min_n} [x, y] points, got {v!r}", fld)
    return tuple(_pair(ctx, p, fld) for p in v)


def _check_extent(ctx: _Ctx, lo_x: float, hi_x: float, lo_y: float, hi_y: float, fld: str) -> None:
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


def _parse_shape(ctx: _Ctx, raw: Any) -> Shape:
    if not isinstance(raw, Mapping):
        raise ctx.error(f"a shape must be a mapping, got {raw!r}")
    stype = raw.get("type")
    if stype not in _SHAPE_FIELDS:
        raise ctx.error(f"unknown shape type {stype!r} (known: {', '.join(SHAPE_TYPES)})", "type")
    allowed, required = _SHAPE_FIELDS[stype]
    _check_keys(ctx, raw, allowed | {"type", "z"}, required, f"{stype} shape")
    p: dict[str, Any] = {"z": _num(ctx, raw.get("z", 0), "z")}
    if stype == "rect":
        p["center"] = _pair(ctx, raw["center"], "center")
        p["size"] = _pair(ctx, raw["size"], "size", positive=True)
        p["radius"] = _num(ctx, raw.get("radius", 0), "radius", nonneg=True)
        p["angle"] = _num(ctx, raw.get("angle", 0), "angle")
        if p["radius"] > min(p["size"]) / 2 + 1e-9:
            raise ctx.error("corner radius exceeds half the smaller side", "radius")
        _check_extent(ctx, *_rot_extent(*p["center"], p["size"][0] / 2, p["size"][1] / 2,
                                        p["angle"], False), "center")
    elif stype == "ellipse":
        p["center"] = _pair(ctx, raw["center"], "center")
        p["radii"] = _pair(ctx, raw["radii"], "radii", positive=True)
        p["angle"] = _num(ctx, raw.get("angle", 0), "angle")
        _check_extent(ctx, *_rot_extent(*p["center"], *p["radii"], p["angle"], True), "center")
    elif stype == "polygon":
        pts = _points(ctx, raw["points"], "points", 3)
        p["points"] = pts
        xs, ys = [q[0] for q in pts], [q[1] for q in pts]
        _check_extent(ctx, min(xs), max(xs), min(ys), max(ys), "points")
    elif stype == "ring":
        p["center"] = _pair(ctx, raw["center"], "center")
        p["radii"] = _pair(ctx, raw["radii"], "radii", positive=True)
        p["thickness"] = _num(ctx, raw["thickness"], "thickness", positive=True)
        p["arc"] = _pair(ctx, raw.get("arc", [0, 360]), "arc")
        p["angle"] = _num(ctx, raw.get("angle", 0), "angle")
        if not p["arc"][0] < p["arc"][1] <= p["arc"][0] + 360 + 1e-9:
            raise ctx.error(f"arc must satisfy start < end <= start + 360, got {list(p['arc'])}", "arc")
        if p["thickness"] / 2 >= min(p["radii"]):
            raise ctx.error("thickness/2 must be smaller than both radii", "thickness")
        _check_extent(ctx, *_ring_extent(p), "center")
    elif stype == "line":
        pts = _points(ctx, raw["points"], "points", 2)
        p["points"] = pts
        p["width"] = _num(ctx, raw["width"], "width", positive=True)
        h = p["width"] / 2
        xs, ys = [q[0] for q in pts], [q[1] for q in pts]
        _check_extent(ctx, min(xs) - h, max(xs) + h, min(ys) - h, max(ys) + h, "points")
    return Shape(type=stype, params=MappingProxyType(p))


# --------------------------------------------------------------------------
# materials.yaml
# --------------------------------------------------------------------------
def _parse_materials(path: Path):
    data = _read_yaml(path)
    ctx = _Ctx(path)
    if not isinstance(data, Mapping):
        raise ctx.error("top level must be a mapping with 'materials', 'colors', 'surfaces'")
    _check_keys(ctx, data, {"version", "materials", "colors", "surfaces"},
                {"materials", "colors", "surfaces"}, "materials file")

    raw_m = data["materials"]
    if not isinstance(raw_m, Mapping) or not raw_m:
        raise ctx.error("expected a non-empty mapping name -> material", "materials")
    materials: dict[str, Material] = {}
    for name, spec in raw_m.items():
        mctx = ctx.sub(f"materials.{name}")
        if not isinstance(name, str) or not name.strip():
            raise ctx.error(f"material names must be strings, got {name!r}", "materials")
        if not isinstance(spec, Mapping):
            raise mctx.error("expected a mapping {color, jitter, texture, alpha}")
        _check_keys(mctx, spec, {"color", "jitter", "texture", "alpha"}, {"texture"}, "material")
        color = None if spec.get("color") is None else _rgb(mctx, spec["color"], "color")
        jitter = spec.get("jitter", 0)
        if not isinstance(jitter, int) or isinstance(jitter, bool) or jitter < 0:
            raise mctx.error(f"expected an integer >= 0, got {jitter!r}", "jitter")
        tex = spec["texture"]
        if tex not in MATERIAL_TEXTURES:
            raise mctx.error(f"unknown texture {tex!r} (known: {', '.join(MATERIAL_TEXTURES)})",
                             "texture")
        alpha = _num(mctx, spec.get("alpha", 1.0), "alpha")
        if not 0.0 < alpha <= 1.0:
            raise mctx.error(f"alpha must be in (0, 1], got {alpha}", "alpha")
        materials[name] = Material(name=name, color=color, jitter=jitter, texture=tex, alpha=alpha)

    raw_c = data["colors"]
    if not isinstance(raw_c, Mapping) or not raw_c:
        raise ctx.error("expected a non-empty mapping colour word -> [r, g, b]", "colors")
    colors: dict[str, RGB] = {}
    for word, rgb in raw_c.items():
        if not isinstance(word, str) or not word.strip():
            raise ctx.error(f"colour words must be strings, got {word!r}", "colors")
        colors[word] = _rgb(ctx, rgb, f"colors.{word}")

    raw_s = data["surfaces"]
    if not isinstance(raw_s, list) or not raw_s:
        raise ctx.error("expected a non-empty list of surfaces", "surfaces")
    surfaces: list[Surface] = []
    seen: set[str] = set()
    for i, spec in enumerate(raw_s):
        sctx = ctx.sub(f"surfaces[{i}]")
        if not isinstance(spec, Mapping):
            raise sctx.error("expected a mapping {phrase, texture, color, jitter}")
        _check_keys(sctx, spec, {"phrase", "texture", "color", "jitter"},
                    {"phrase", "texture", "color"}, "surface")
        phrase = _str(sctx, spec["phrase"], "phrase")
        if phrase in seen:
            raise sctx.error(f"duplicate surface phrase {phrase!r}", "phrase")
        seen.add(phrase)
        tex = spec["texture"]
        if tex not in SURFACE_TEXTURES:
            raise sctx.error(f"unknown texture {tex!r} (known: {', '.join(SURFACE_TEXTURES)})",
                             "texture")
        jitter = spec.get("jitter", 0)
        if not isinstance(jitter, int) or isinstance(jitter, bool) or jitter < 0:
            raise sctx.error(f"expected an integer >= 0, got {jitter!r}", "jitter")
        surfaces.append(Surface(phrase=phrase, texture=tex, color=_rgb(sctx, spec["color"], "color"),
                                jitter=jitter))
    return materials, colors, tuple(surfaces)


# --------------------------------------------------------------------------
# catalog.yaml
# --------------------------------------------------------------------------
_OBJECT_FIELDS = {"key", "name", "plural", "lvis", "length", "attributes", "materials",
                  "colors", "parts"}
_OBJECT_REQUIRED = {"key", "name", "lvis", "length", "attributes", "materials", "parts"}
_PART_FIELDS = {"name", "materials", "shapes", "color"}


def _parse_object(ctx: _Ctx, raw: Mapping, materials: Mapping[str, Material],
                  colors: Mapping[str, RGB], lvis_names: frozenset[str]) -> CatalogObject:
    _check_keys(ctx, raw, _OBJECT_FIELDS, _OBJECT_REQUIRED, "object")
    key = raw["key"]
    name = _str(ctx, raw["name"], "name")
    plural = _str(ctx, raw["plural"], "plural") if raw.get("plural") is not None else name + "s"
    lvis = raw["lvis"]
    if not isinstance(lvis, str) or lvis not in lvis_names:
        raise ctx.error(f"{lvis!r} is not an LVIS v1 category name", "lvis")
    lo, hi = _pair(ctx, raw["length"], "length")
    if not (0 < lo <= hi):
        raise ctx.error(f"length range must be positive and ordered, got {[lo, hi]}", "length")
    attributes = _str_list(ctx, raw["attributes"], "attributes", min_len=3)
    mats = _str_list(ctx, raw["materials"], "materials", min_len=1)
    for m in mats:
        if m not in materials:
            raise ctx.error(f"unknown material {m!r}", "materials")
    craw = raw.get("colors", False)
    if isinstance(craw, bool):
        has_colors, color_words = craw, ()
    elif isinstance(craw, list):
        color_words = _str_list(ctx, craw, "colors", min_len=1)
        for w in color_words:
            if w not in colors:
                raise ctx.error(f"unknown colour word {w!r}", "colors")
        has_colors = True
    else:
        raise ctx.error(f"expected true, false or a list of colour words, got {craw!r}", "colors")

    raw_parts = raw["parts"]
    if not isinstance(raw_parts, list) or not raw_parts:
        raise ctx.error("an object needs a non-empty list of parts", "parts")
    parts: list[Part] = []
    seen: set[str] = set()
    for i, rp in enumerate(raw_parts):
        pctx = ctx.sub(f"parts[{i}]")
        if not isinstance(rp, Mapping):
            raise pctx.error(f"a part must be a mapping, got {rp!r}")
        _check_keys(pctx, rp, _PART_FIELDS, {"name", "shapes"}, "part")
        pname = _str(pctx, rp["name"], "name")
        pctx = ctx.sub(f"parts[{pname}]")
        if pname in seen:
            raise pctx.error(f"duplicate part name {pname!r}", "name")
        seen.add(pname)
        pmats: tuple[str, ...] = ()
        if rp.get("materials") is not None:
            pmats = _str_list(pctx, rp["materials"], "materials", min_len=1)
            for m in pmats:
                if m not in materials:
                    raise pctx.error(f"unknown material {m!r}", "materials")
        pcolor = None if rp.get("color") is None else _rgb(pctx, rp["color"], "color")
        raw_shapes = rp["shapes"]
        if not isinstance(raw_shapes, list) or not raw_shapes:
            raise pctx.error("a part needs a non-empty list of shapes", "shapes")
        shapes = tuple(_parse_shape(pctx.sub(f"shapes[{j}]"), s) for j, s in enumerate(raw_shapes))
        parts.append(Part(name=pname, materials=pmats, shapes=shapes, color=pcolor))

    return CatalogObject(key=key, name=name, plural=plural, lvis=lvis, length=(lo, hi),
                         attributes=attributes, materials=mats, colors=has_colors,
                         parts=tuple(parts), color_words=color_words)


def _parse_catalog(path: Path, materials: Mapping[str, Material], colors: Mapping[str, RGB],
                   lvis_names: frozenset[str]) -> dict[str, CatalogObject]:
    data = _read_yaml(path)
    ctx = _Ctx(path)
    if not isinstance(data, Mapping):
        raise ctx.error("top level must be a mapping with 'version' and 'objects'")
    _check_keys(ctx, data, {"version", "objects"}, {"objects"}, "catalog file")
    if data.get("version", 1) != 1:
        raise ctx.error(f"unsupported version {data.get('version')!r}", "version")
    raw_objs = data["objects"]
    if not isinstance(raw_objs, list) or not raw_objs:
        raise ctx.error("expected a non-empty list of objects", "objects")
    objects: dict[str, CatalogObject] = {}
    for i, raw in enumerate(raw_objs):
        if not isinstance(raw, Mapping):
            raise ctx.error(f"objects[{i}] must be a mapping", f"objects[{i}]")
        key = raw.get("key")
        if not isinstance(key, str) or not _KEY_RE.match(key):
            raise ctx.with_key(str(key) if key is not None else f"#{i}").error(
                f"key must be a snake_case identifier, got {key!r}", "key")
        octx = ctx.with_key(key)
        if key in objects:
            raise octx.error("duplicate object key", "key")
        objects[key] = _parse_object(octx, raw, materials, colors, lvis_names)
    return objects


# --------------------------------------------------------------------------
# LVIS table
# --------------------------------------------------------------------------
def _file_sig(path: Path) -> tuple[str, int]:
    p = Path(path).expanduser().resolve()
    try:
        return str(p), p.stat().st_mtime_ns
    except OSError:
        return str(p), -1


@functools.lru_cache(maxsize=8)
def _load_lvis_cached(path: str, _mtime: int) -> tuple[LvisCategory, ...]:
    p = Path(path)
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except OSError as e:
        raise CatalogError(f"{p}: cannot read: {e}") from e
    if not lines or lines[0].split("\t") != ["id", "name", "text"]:
        raise CatalogError(f"{p}: line 1: expected header 'id\\tname\\ttext'")
    cats: list[LvisCategory] = []
    seen_ids: set[int] = set()
    seen_names: set[str] = set()
    for n, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cols = line.split("\t")
        if len(cols) != 3 or not cols[0].isdigit() or not cols[1] or not cols[2]:
            raise CatalogError(f"{p}: line {n}: expected 'id<TAB>name<TAB>text', got {line!r}")
        cid, name, text = int(cols[0]), cols[1], cols[2]
        if cid in seen_ids or name in seen_names:
            raise CatalogError(f"{p}: line {n}: duplicate id or name ({cid}, {name!r})")
        seen_ids.add(cid)
        seen_names.add(name)
        cats.append(LvisCategory(id=cid, name=name, text=text))
    return tuple(cats)


def load_lvis(path: str | Path | None = None) -> tuple[LvisCategory, ...]:
    """The LVIS v1 vocabulary table (default ``prompts/lvis_v1_categories.tsv``)."""
    return _load_lvis_cached(*_file_sig(Path(path) if path is not None else DEFAULT_LVIS))


# --------------------------------------------------------------------------
# public loader
# --------------------------------------------------------------------------
@functools.lru_cache(maxsize=16)
def _load_catalog_cached(cpath: str, _cm: int, mpath: str, _mm: int, lpath: str, _lm: int) -> Catalog:
    materials, colors, surfaces = _parse_materials(Path(mpath))
    lvis_names = frozenset(c.name for c in _load_lvis_cached(lpath, _lm))
    objects = _parse_catalog(Path(cpath), materials, colors, lvis_names)
    return Catalog(
        objects=MappingProxyType(objects),
        materials=MappingProxyType(materials),
        colors=MappingProxyType(colors),
        surfaces=surfaces,
        _surface_index=MappingProxyType({s.phrase: s for s in surfaces}),
    )


def load_catalog(catalog_path: str | Path | None = None,
                 materials_path: str | Path | None = None,
                 lvis_path: str | Path | None = None) -> Catalog:
    """Load and validate the catalog.  Defaults: ``prompts/catalog.yaml``,
    ``prompts/materials.yaml`` and ``prompts/lvis_v1_categories.tsv`` of this
    repository.  Results are cached on the resolved paths (and their mtimes),
    so repeated calls are cheap and return the same immutable object.

    Raises :class:`CatalogError` on any problem."""
    c = _file_sig(Path(catalog_path) if catalog_path is not None else DEFAULT_CATALOG)
    m = _file_sig(Path(materials_path) if materials_path is not None else DEFAULT_MATERIALS)
    lv = _file_sig(Path(lvis_path) if lvis_path is not None else DEFAULT_LVIS)
    return _load_catalog_cached(*c, *m, *lv)
