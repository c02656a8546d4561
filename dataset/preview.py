"""Preview contact sheet: a grid of shard samples drawn for a person to look at.

Each cell is one sample: its image (scaled so the long side is ``tile`` pixels) with every object mask
tinted in the object's colour, every part mask outlined in white, and the positive grasps drawn as in the
paper's Fig. 10: the rectangle's two short sides (the jaws, length h) as thick bars and the opening
between the jaws' midpoints (length w) as a thin line; under it the sample's id and split, then its
instructions, word-wrapped to the cell width and cut with an ellipsis after ``text_lines`` lines.

Which samples: ``n`` ids drawn without replacement, with ``numpy.random.default_rng(seed)``, from the
sorted ids of the chosen split(s), shown in id order; so the choice depends on the seed and the set of ids,
never on file or row order. The PNG is the same bytes for the same shards and arguments.

``python -m pipeline preview --n 16 --out preview.png [--shards DIR] [--split base|new] [--seed S]``; the
report stage writes ``report/preview.png`` with the same function (:func:`write_preview`).
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import pyarrow.parquet as pq

from domain.images import decode_image, encode_png
from domain.masks import decode_mask

SPLITS = ("base", "new")
COLUMNS = ["id", "split", "image", "width", "height", "objects", "grasps", "instructions"]
# Object tints (RGB), by object position in the sample; no red, which the jaws use.
PALETTE = ((31, 119, 220), (40, 170, 70), (250, 150, 20), (150, 90, 200), (20, 190, 200), (190, 190, 30),
           (230, 110, 190), (120, 80, 60), (90, 90, 90), (0, 90, 120))
JAW = (230, 20, 20)  # RGB of the jaw bars and the opening line
OUTLINE = (255, 255, 255)  # part outlines
BACKGROUND = (255, 255, 255)
TEXT = (25, 25, 25)
HEADER = (110, 110, 110)
TINT = 0.45  # opacity of the object tint
ELLIPSIS = "\u2026"


@dataclass(frozen=True)
class Layout:
    """Geometry of a contact sheet in pixels: ``cols`` x ``rows`` cells of ``tile`` x (``tile`` +
    ``caption``) with ``gap`` between cells and ``margin`` around the grid. Cell ``i`` (row-major) has its
    image's top-left corner at :meth:`origin`."""

    n: int
    cols: int
    rows: int
    tile: int
    caption: int
    gap: int
    margin: int
    line_height: int

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) of the sheet."""
        return (2 * self.margin + self.cols * self.tile + (self.cols - 1) * self.gap,
                2 * self.margin + self.rows * (self.tile + self.caption) + (self.rows - 1) * self.gap)

    def origin(self, i: int) -> tuple[int, int]:
        """(x, y) of cell ``i``'s top-left pixel."""
        r, c = divmod(i, self.cols)
        return (self.margin + c * (self.tile + self.gap), self.margin + r * (self.tile + self.caption + self.gap))


def layout(n: int, tile: int = 320, text_lines: int = 4, font_size: int = 12, cols: int | None = None) -> Layout:
    """The grid for ``n`` samples: ``cols`` columns (default ceil(sqrt(n))) and as many rows as needed; a
    caption of one header line and ``text_lines`` instruction lines under each image."""
    if n < 1:
        raise ValueError(f"preview: n must be >= 1, got {n}")
    if tile < 32:
        raise ValueError(f"preview: tile must be >= 32 px, got {tile}")
    cols = min(n, cols or math.ceil(math.sqrt(n)))
    line = round(font_size * 1.3)
    return Layout(n=n, cols=cols, rows=math.ceil(n / cols), tile=tile, caption=6 + (1 + text_lines) * line,
                  gap=12, margin=12, line_height=line)


# --- choosing and reading samples ---------------------------------------------------------------------


def shard_files(shards: Path, split: str | None = None) -> list[Path]:
    """The shard files of ``split`` (both splits when None), sorted; FileNotFoundError when there are none."""
    shards = Path(shards)
    if split is not None and split not in SPLITS:
        raise ValueError(f"preview: split must be one of {', '.join(SPLITS)}, got {split!r}")
    if not shards.is_dir():
        raise FileNotFoundError(f"preview: no shard directory {shards} (run the pipeline first: make repro)")
    from dataset import shards as shard_layout

    files = shard_layout.shard_files(shards, (split,) if split else SPLITS)
    if not files:
        which = f"{split}-*-of-*.parquet" if split else "<split>-*-of-*.parquet"
        which = f"{shard_layout.DATA_DIR}/{which}"
        raise FileNotFoundError(f"preview: no shard files ({which}) in {shards} (run the shard stage first)")
    return files


def choose_ids(ids: Iterable[str], n: int, seed: int) -> list[str]:
    """``min(n, len(ids))`` distinct ids drawn with ``default_rng(seed)`` from the sorted ids, in id order."""
    if n < 1:
        raise ValueError(f"preview: n must be >= 1, got {n}")
    pool = sorted(set(ids))
    if not pool:
        return []
    picked = np.random.default_rng(seed).choice(len(pool), size=min(n, len(pool)), replace=False)
    return sorted(pool[i] for i in picked)


def read_samples(shards: Path, n: int, split: str | None = None, seed: int = 0) -> list[dict]:
    """The chosen rows (:func:`choose_ids`) of the shards, in id order, with the columns a cell needs."""
    files = shard_files(shards, split)
    ids = [i for f in files for i in pq.read_table(f, columns=["id"]).column("id").to_pylist()]
    chosen = choose_ids(ids, n, seed)
    if not chosen:
        return []
    rows = {}
    for f in files:
        table = pq.read_table(f, columns=COLUMNS, filters=[("id", "in", chosen)])
        rows.update((r["id"], r) for r in table.to_pylist())
    return [rows[i] for i in chosen]


# --- drawing -------------------------------------------------------------------------------------------


def jaw_segments(grasp: dict, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The two jaws and the opening of grasp ``(cx, cy, w, h, theta)`` (schemas/README.md, Grasp), in
    (x, y) pixels times ``scale``: two (2, 2) arrays, the jaw at ``p1 = c - (w/2) u`` and the one at
    ``p2 = c + (w/2) u`` (each from ``-h/2 v`` to ``+h/2 v`` about its centre), and the (2, 2) opening
    ``p1 -> p2``, with ``u = (cos theta, sin theta)`` the closing direction and ``v = (-sin theta, cos
    theta)``. These are the short sides of ``domain.grasp_rect.grasp_corners``' rectangle: corners 0-3 and 1-2.
    (The same arithmetic, but with ``math.cos`` / ``math.sin``, which can differ from ``np.cos`` / ``np.sin``
    by an ulp on AVX-512 machines, so ``grasp_corners`` is not guaranteed to give the same bits here.)"""
    t = math.radians(grasp["theta"])
    u = np.array([math.cos(t), math.sin(t)])
    v = np.array([-math.sin(t), math.cos(t)])
    c = np.array([grasp["cx"], grasp["cy"]], dtype=np.float64)
    p1, p2 = c - grasp["w"] / 2 * u, c + grasp["w"] / 2 * u
    hv = grasp["h"] / 2 * v
    return (np.stack([p1 - hv, p1 + hv]) * scale, np.stack([p2 - hv, p2 + hv]) * scale,
            np.stack([p1, p2]) * scale)


def _pt(p: np.ndarray, shift: int) -> tuple[int, int]:
    return int(round(p[0] * (1 << shift))), int(round(p[1] * (1 << shift)))


def draw_sample(row: dict, tile: int = 320, jaw_px: int = 3) -> np.ndarray:
    """One cell's image: (th, tw, 3) uint8 RGB, the row's image scaled by ``s = tile / max(width, height)``
    (so the long side is ``tile``), object masks tinted, part masks outlined, positive grasps drawn with
    ``jaw_px``-thick jaws and a 1-px opening. A grasp point (x, y) of the stored image is at (x s, y s)."""
    image = decode_image(row["image"]["bytes"])
    h0, w0 = image.shape[:2]
    s = tile / max(w0, h0)
    size = (max(1, round(w0 * s)), max(1, round(h0 * s)))
    img = cv2.resize(image, size, interpolation=cv2.INTER_AREA).astype(np.float32)

    def scaled(mask: dict) -> np.ndarray:
        m = decode_mask(mask).astype(np.uint8)
        return cv2.resize(m, size, interpolation=cv2.INTER_NEAREST).astype(bool)

    outlines = []
    for k, obj in enumerate(row["objects"]):
        m = scaled(obj["mask"])
        img[m] = (1 - TINT) * img[m] + TINT * np.array(PALETTE[k % len(PALETTE)], np.float32)
        for part in obj["parts"]:
            contours, _ = cv2.findContours(scaled(part["mask"]).astype(np.uint8), cv2.RETR_EXTERNAL,
                                           cv2.CHAIN_APPROX_NONE)
            outlines += contours
    out = np.ascontiguousarray(np.clip(np.rint(img), 0, 255).astype(np.uint8))
    cv2.drawContours(out, outlines, -1, OUTLINE, 1, lineType=cv2.LINE_8)
    shift = 4  # sub-pixel endpoints for cv2.line
    for g in row["grasps"]:
        if not g["positive"]:
            continue
        jaw1, jaw2, opening = jaw_segments(g, s)
        cv2.line(out, _pt(opening[0], shift), _pt(opening[1], shift), JAW, 1, cv2.LINE_8, shift)
        for jaw in (jaw1, jaw2):
            cv2.line(out, _pt(jaw[0], shift), _pt(jaw[1], shift), JAW, jaw_px, cv2.LINE_8, shift)
    return out


def load_font(size: int):
    """DejaVu Sans (shipped with matplotlib) at ``size`` px, else Pillow's default font."""
    from PIL import ImageFont

    try:
        import matplotlib

        return ImageFont.truetype(str(Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"), size)
    except (ImportError, OSError):
        return ImageFont.load_default(size)


def wrap(texts: Sequence[str], font, width: int, max_lines: int) -> list[str]:
    """Word-wrap ``texts`` (each starting a new line) to ``width`` pixels of ``font``; at most ``max_lines``
    lines, the last ending in " ..." (an ellipsis) when more text follows. A word wider than a line is cut
    and ends in an ellipsis."""
    lines: list[str] = []
    cut = False
    for text in texts:
        line = ""
        for word in text.split():
            trial = f"{line} {word}" if line else word
            if font.getlength(trial) <= width:
                line = trial
                continue
            if line:
                lines.append(line)
            line = word
            while font.getlength(line) > width:  # a single over-long word: cut it
                k = len(line) - 1
                while k > 1 and font.getlength(line[:k] + ELLIPSIS) > width:
                    k -= 1
                lines.append(line[:k] + ELLIPSIS)
                line = ""
        if line:
            lines.append(line)
    if len(lines) > max_lines:
        lines, cut = lines[:max_lines], True
    if cut and lines:  # more text follows: " ..." after the last whole words that leave room for it
        words = lines[-1].split()
        while len(words) > 1 and font.getlength(" ".join(words) + " " + ELLIPSIS) > width:
            words.pop()
        lines[-1] = " ".join(words) + " " + ELLIPSIS
    return lines


def contact_sheet(rows: Sequence[dict], tile: int = 320, text_lines: int = 4, font_size: int = 12,
                  cols: int | None = None) -> np.ndarray:
    """The grid of :func:`draw_sample` cells with captions, (H, W, 3) uint8 RGB (:func:`layout`)."""
    from PIL import Image, ImageDraw

    lay = layout(len(rows), tile, text_lines, font_size, cols)
    sheet = np.full((lay.size[1], lay.size[0], 3), BACKGROUND, np.uint8)
    for i, row in enumerate(rows):
        x, y = lay.origin(i)
        cell = draw_sample(row, tile)
        sheet[y:y + cell.shape[0], x:x + cell.shape[1]] = cell
    canvas = Image.fromarray(sheet)
    pen = ImageDraw.Draw(canvas)
    font = load_font(font_size)
    for i, row in enumerate(rows):
        x, y = lay.origin(i)
        y += tile + 4
        header = f"{row['id']}  {row['split']}  {len(row['objects'])} objects"
        pen.text((x, y), wrap([header], font, tile, 1)[0], fill=HEADER, font=font)
        texts = [ins["text"] for ins in row["instructions"]]
        for j, line in enumerate(wrap(texts, font, tile, text_lines)):
            pen.text((x, y + (j + 1) * lay.line_height), line, fill=TEXT, font=font)
    return np.asarray(canvas)


def write_preview(shards: Path, out: Path, n: int = 16, split: str | None = None, seed: int = 0,
                  tile: int = 320) -> list[str]:
    """Draw :func:`read_samples` of ``shards`` as a contact sheet into the PNG ``out`` (written atomically);
    returns the ids shown. FileNotFoundError without shards, ValueError for ``n < 1`` or an unknown split."""
    if n < 1:
        raise ValueError(f"preview: n must be >= 1, got {n}")
    rows = read_samples(Path(shards), n, split, seed)
    if not rows:
        raise FileNotFoundError(f"preview: the shards in {shards} hold no rows")
    png = encode_png(contact_sheet(rows, tile))
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp-{os.getpid()}")
    tmp.write_bytes(png)
    os.replace(tmp, out)
    return [r["id"] for r in rows]
