"""The objects of ``prompts/catalog.yaml``: :class:`CatalogObject` and its :class:`Part` s, and the
parser of the file, which checks each object's LVIS name, materials and colour words against the
other two files (the part shapes are parsed by :mod:`domain.catalog.shapes`).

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

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

from domain.catalog.fields import RGB, Ctx, as_pair, as_rgb, as_str, as_str_list, check_keys, read_yaml
from domain.catalog.materials import Material
from domain.catalog.shapes import Shape, parse_shape

_KEY_RE = re.compile(r"^[a-z][a-z0-9_]*$")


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


_OBJECT_FIELDS = {"key", "name", "plural", "lvis", "length", "attributes", "materials",
                  "colors", "parts"}
_OBJECT_REQUIRED = {"key", "name", "lvis", "length", "attributes", "materials", "parts"}
_PART_FIELDS = {"name", "materials", "shapes", "color"}


def _parse_object(ctx: Ctx, raw: Mapping, materials: Mapping[str, Material],
                  colors: Mapping[str, RGB], lvis_names: frozenset[str]) -> CatalogObject:
    check_keys(ctx, raw, _OBJECT_FIELDS, _OBJECT_REQUIRED, "object")
    key = raw["key"]
    name = as_str(ctx, raw["name"], "name")
    plural = as_str(ctx, raw["plural"], "plural") if raw.get("plural") is not None else name + "s"
    lvis = raw["lvis"]
    if not isinstance(lvis, str) or lvis not in lvis_names:
        raise ctx.error(f"{lvis!r} is not an LVIS v1 category name", "lvis")
    lo, hi = as_pair(ctx, raw["length"], "length")
    if not (0 < lo <= hi):
        raise ctx.error(f"length range must be positive and ordered, got {[lo, hi]}", "length")
    attributes = as_str_list(ctx, raw["attributes"], "attributes", min_len=3)
    mats = as_str_list(ctx, raw["materials"], "materials", min_len=1)
    for m in mats:
        if m not in materials:
            raise ctx.error(f"unknown material {m!r}", "materials")
    craw = raw.get("colors", False)
    if isinstance(craw, bool):
        has_colors, color_words = craw, ()
    elif isinstance(craw, list):
        color_words = as_str_list(ctx, craw, "colors", min_len=1)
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
        check_keys(pctx, rp, _PART_FIELDS, {"name", "shapes"}, "part")
        pname = as_str(pctx, rp["name"], "name")
        pctx = ctx.sub(f"parts[{pname}]")
        if pname in seen:
            raise pctx.error(f"duplicate part name {pname!r}", "name")
        seen.add(pname)
        pmats: tuple[str, ...] = ()
        if rp.get("materials") is not None:
            pmats = as_str_list(pctx, rp["materials"], "materials", min_len=1)
            for m in pmats:
                if m not in materials:
                    raise pctx.error(f"unknown material {m!r}", "materials")
        pcolor = None if rp.get("color") is None else as_rgb(pctx, rp["color"], "color")
        raw_shapes = rp["shapes"]
        if not isinstance(raw_shapes, list) or not raw_shapes:
            raise pctx.error("a part needs a non-empty list of shapes", "shapes")
        shapes = tuple(parse_shape(pctx.sub(f"shapes[{j}]"), s) for j, s in enumerate(raw_shapes))
        parts.append(Part(name=pname, materials=pmats, shapes=shapes, color=pcolor))

    return CatalogObject(key=key, name=name, plural=plural, lvis=lvis, length=(lo, hi),
                         attributes=attributes, materials=mats, colors=has_colors,
                         parts=tuple(parts), color_words=color_words)


def parse_catalog(path: Path, materials: Mapping[str, Material], colors: Mapping[str, RGB],
                   lvis_names: frozenset[str]) -> dict[str, CatalogObject]:
    data = read_yaml(path)
    ctx = Ctx(path)
    if not isinstance(data, Mapping):
        raise ctx.error("top level must be a mapping with 'version' and 'objects'")
    check_keys(ctx, data, {"version", "objects"}, {"objects"}, "catalog file")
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
