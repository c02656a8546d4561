"""Contact sheet of procedurally rendered scenes, for a person to look at.

    python -m stages.render.sheet OUT.png [--n 16] [--seed 0] [--size 320]
    python -m stages.render.sheet OUT.png --all          # every catalog object once

Each tile pairs the rendered image with a second panel showing the mask
outlines (one colour per object, thin lines between parts) and the keys.
"""
from __future__ import annotations

import argparse
import math
import sys
from typing import Sequence

import cv2
import numpy as np

from domain.catalog import Catalog, load_catalog
from stages.render.procedural import Rendered, render_scene

_PALETTE = [(230, 25, 75), (60, 180, 75), (255, 225, 25), (0, 130, 200), (245, 130, 48),
            (145, 30, 180), (70, 240, 240), (240, 50, 230), (210, 245, 60), (250, 190, 212)]


def sample_scene_objects(catalog: Catalog, rng: np.random.Generator, n: int,
                         keys: Sequence[str] | None = None) -> list[dict]:
    """Random object specs (the mapping render_scene takes) from the catalog."""
    pool = list(keys) if keys is not None else list(catalog.objects)
    picks = rng.choice(len(pool), size=min(n, len(pool)), replace=False) if keys is None \
        else np.arange(len(pool))
    out = []
    for i in picks:
        o = catalog.objects[pool[int(i)]]
        mat = o.materials[int(rng.integers(len(o.materials)))]
        color = None
        if o.colors and rng.random() < 0.6:
            words = o.color_words or tuple(catalog.colors)
            color = words[int(rng.integers(len(words)))]
        out.append({"key": o.key, "name": o.name, "material": mat, "color": color,
                    "parts": list(o.part_names)})
    return out


def outline_panel(r: Rendered) -> np.ndarray:
    """Darkened image with object outlines (coloured) and part borders (white)."""
    img = (r.image.astype(np.float32) * 0.45).astype(np.uint8)
    for i, om in enumerate(r.object_masks):
        if not om.any():
            continue
        col = _PALETTE[i % len(_PALETTE)]
        tint = img[om].astype(np.float32) * 0.6 + np.array(col, np.float32) * 0.4
        img[om] = tint.astype(np.uint8)
        for pm in r.part_masks[i]:
            cs, _ = cv2.findContours(pm.astype(np.uint8), cv2.RETR_LIST, cv2.CHAIN_APPROX_NONE)
            cv2.drawContours(img, cs, -1, (255, 255, 255), 1)
        cs, _ = cv2.findContours(om.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        cv2.drawContours(img, cs, -1, col, 1)
    return img


def _label(img: np.ndarray, lines: Sequence[str]) -> None:
    y = 14
    for t in lines:
        cv2.putText(img, t, (4, y), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(img, t, (4, y), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (255, 255, 255), 1, cv2.LINE_AA)
        y += 14


def render_sheet(catalog: Catalog, n: int = 16, seed: int = 0, size: int = 320,
                 all_objects: bool = False, cols: int | None = None) -> np.ndarray:
    rng = np.random.default_rng(seed)
    surfaces = catalog.surface_phrases
    tiles = []
    if all_objects:
        keys = list(catalog.objects)
        groups = [keys[i:i + 2] for i in range(0, len(keys), 2)]
    else:
        groups = [None] * n
    for g in groups:
        objs = sample_scene_objects(catalog, rng, int(rng.integers(3, 6)), keys=g)
        surf = surfaces[int(rng.integers(len(surfaces)))]
        r = render_scene(objs, surf, catalog, width=size, height=size, rng=rng)
        left = r.image.copy()
        right = outline_panel(r)
        drawn = [o["key"] for i, o in enumerate(objs) if r.poses[i] is not None]
        _label(right, drawn + [f"({o['key']}: {c})" for i, c, _ in r.unrendered
                               for o in [objs[i]]])
        _label(left, [surf])
        tile = np.concatenate([left, np.full((size, 2, 3), 255, np.uint8), right], axis=1)
        tiles.append(tile)
    if cols is None:
        cols = 2 if len(tiles) <= 8 else 4
    rows = math.ceil(len(tiles) / cols)
    th, tw = tiles[0].shape[:2]
    sheet = np.full((rows * (th + 4), cols * (tw + 4), 3), 255, np.uint8)
    for k, t in enumerate(tiles):
        r_, c_ = divmod(k, cols)
        sheet[r_ * (th + 4):r_ * (th + 4) + th, c_ * (tw + 4):c_ * (tw + 4) + tw] = t
    return sheet


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Contact sheet of procedural renders.")
    ap.add_argument("out", help="output PNG path")
    ap.add_argument("--n", type=int, default=16, help="number of scenes")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--size", type=int, default=320, help="scene size in px")
    ap.add_argument("--cols", type=int, default=None)
    ap.add_argument("--all", action="store_true", help="render every catalog object (two per scene)")
    args = ap.parse_args(argv)
    sheet = render_sheet(load_catalog(), n=args.n, seed=args.seed, size=args.size,
                         all_objects=args.all, cols=args.cols)
    ok = cv2.imwrite(args.out, cv2.cvtColor(sheet, cv2.COLOR_RGB2BGR))
    if not ok:
        print(f"could not write {args.out}", file=sys.stderr)
        return 1
    print(f"wrote {args.out} ({sheet.shape[1]}x{sheet.shape[0]})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
