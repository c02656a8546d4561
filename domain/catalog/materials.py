"""``prompts/materials.yaml``: the materials an object or part may be made of (colour, jitter, texture,
opacity), the colour words a scene may name and the table surfaces; their types and the parser.

A material's ``texture`` is one of :data:`MATERIAL_TEXTURES`; a surface's one of
:data:`SURFACE_TEXTURES`, which adds tiles and checker. How the renderer combines materials, part
colours and colour words is in the docstring of :mod:`domain.catalog.objects`.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

from domain.catalog.fields import RGB, Ctx, as_num, as_rgb, as_str, check_keys, read_yaml

MATERIAL_TEXTURES = (
    "flat", "metal", "grain", "speckle", "fabric", "glass",
    "plastic", "ceramic", "rubber", "paper", "marble",
)
# Surfaces may also be tiled or checkered.
SURFACE_TEXTURES = MATERIAL_TEXTURES + ("tiles", "checker")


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



def parse_materials(path: Path):
    data = read_yaml(path)
    ctx = Ctx(path)
    if not isinstance(data, Mapping):
        raise ctx.error("top level must be a mapping with 'materials', 'colors', 'surfaces'")
    check_keys(ctx, data, {"version", "materials", "colors", "surfaces"},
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
        check_keys(mctx, spec, {"color", "jitter", "texture", "alpha"}, {"texture"}, "material")
        color = None if spec.get("color") is None else as_rgb(mctx, spec["color"], "color")
        jitter = spec.get("jitter", 0)
        if not isinstance(jitter, int) or isinstance(jitter, bool) or jitter < 0:
            raise mctx.error(f"expected an integer >= 0, got {jitter!r}", "jitter")
        tex = spec["texture"]
        if tex not in MATERIAL_TEXTURES:
            raise mctx.error(f"unknown texture {tex!r} (known: {', '.join(MATERIAL_TEXTURES)})",
                             "texture")
        alpha = as_num(mctx, spec.get("alpha", 1.0), "alpha")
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
        colors[word] = as_rgb(ctx, rgb, f"colors.{word}")

    raw_s = data["surfaces"]
    if not isinstance(raw_s, list) or not raw_s:
        raise ctx.error("expected a non-empty list of surfaces", "surfaces")
    surfaces: list[Surface] = []
    seen: set[str] = set()
    for i, spec in enumerate(raw_s):
        sctx = ctx.sub(f"surfaces[{i}]")
        if not isinstance(spec, Mapping):
            raise sctx.error("expected a mapping {phrase, texture, color, jitter}")
        check_keys(sctx, spec, {"phrase", "texture", "color", "jitter"},
                    {"phrase", "texture", "color"}, "surface")
        phrase = as_str(sctx, spec["phrase"], "phrase")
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
        surfaces.append(Surface(phrase=phrase, texture=tex, color=as_rgb(sctx, spec["color"], "color"),
                                jitter=jitter))
    return materials, colors, tuple(surfaces)
