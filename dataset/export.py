"""Export shards to the on-disk layouts that training repositories read.

Formats (``python -m pipeline export FORMAT --out DIR``):

``grasp-anything``
    ``image/<id>.jpg`` (416 x 416 RGB JPEG), ``scene_description/<id>.pkl`` (pickled
    ``(description, [object names])``), ``mask/<id>_<i>.npy`` (uint8 0/1 object mask),
    ``grasp_label_positive/<id>_<i>.pt`` and ``grasp_label_negative/<id>_<i>.pt`` (float32 tensors
    [N, 6], rows ``(T~, cx, cy, w, h, theta_deg)``, positives sorted by T~ descending), and
    ``split/grasp-anything/seen.obj`` / ``unseen.obj`` (pickled lists of ``"<id>_<i>"``: base images'
    objects are seen, new images' unseen). ``i`` is the object's position in the exported image
    (0-9: the reference loader strips ``_<one digit>.pt`` to find the image). Objects without a
    positive grasp get no positive file and are in neither list. Rows with depth also get
    ``depth/<id>.png``: the 416 x 416 depth image, encoded as in the shards (16-bit single-channel PNG of
    uint16 millimetres, 0 = no depth; ``schemas/README.md``, Depth).
``grasp-anything-pp``
    the above per (object, part) instead of per object: ``part_mask/<id>_<i>_<j>.npy``,
    ``grasp_instructions/<id>_<i>_<j>.pkl`` (pickled str: the part-level instruction for that part,
    else the object-level one), ``grasp_label_positive|negative/<id>_<i>_<j>.pt``, and
    ``split/grasp-anything-pp/seen.obj`` / ``unseen.obj`` of ``"<id>_<i>_<j>"``; plus ``image/``,
    ``scene_description/``, ``mask/`` and ``depth/`` as above.
``jacquard``
    ``<id>/<i>_<id>_RGB.png``, ``<i>_<id>_mask.png`` (0/255) and ``<i>_<id>_grasps.txt`` (positive
    grasps, one ``x;y;theta_deg;w;h`` line each), for objects with a positive grasp; rows with depth
    also get ``<i>_<id>_perfect_depth.tiff`` (float32 **metres**, as Jacquard ships it; 0 = no depth).
    There is no ``stereo_depth``.

Grasp angles are written as stored: the reference loaders negate theta when they build rectangles
(their y axis points up), which gives back this project's convention (``schemas/README.md``). Images
that are not 416 x 416 are resized to it and grasps, masks and depth scaled with them (depth by nearest
neighbour, so edges do not mix object and surface), since the reference loader assumes 416. Rows whose
``depth`` is null get no depth files.
"""

from __future__ import annotations

import pickle
from collections import Counter
from collections.abc import Iterable
from pathlib import Path

import cv2
import numpy as np

from domain.images import decode_image, encode_jpeg, encode_png
from domain.masks import decode_mask
from dataset.shards import shard_rows
from domain.images import decode_depth_png, encode_depth_png

FORMATS = ("grasp-anything", "grasp-anything-pp", "jacquard")
EXPORT_SIZE = 416
PICKLE_PROTOCOL = 4


def grasp_rows(grasps: list[dict], scale: float) -> np.ndarray:
    """(N, 6) float32 rows (T~, cx, cy, w, h, theta_deg), sorted by T~ descending."""
    if not grasps:
        return np.zeros((0, 6), np.float32)
    a = np.array([[g["torque"], g["cx"] * scale, g["cy"] * scale, g["w"] * scale, g["h"] * scale, g["theta"]]
                  for g in grasps], dtype=np.float64)
    a = a[np.argsort(-a[:, 0], kind="stable")]
    return a.astype(np.float32)


def _resize_mask(mask: np.ndarray, size: int) -> np.ndarray:
    if mask.shape == (size, size):
        return mask
    return cv2.resize(mask.astype(np.uint8), (size, size), interpolation=cv2.INTER_NEAREST).astype(bool)


def _save_tensor(rows: np.ndarray, path: Path) -> None:
    import torch

    torch.save(torch.from_numpy(np.ascontiguousarray(rows)), path)


def _depth_mm(row: dict) -> np.ndarray | None:
    """The row's depth at the export size: (416, 416) float32 millimetres (0 = no depth), or None."""
    if not row.get("depth"):
        return None
    depth = decode_depth_png(row["depth"]["bytes"])
    if depth.shape != (EXPORT_SIZE, EXPORT_SIZE):
        depth = cv2.resize(depth, (EXPORT_SIZE, EXPORT_SIZE), interpolation=cv2.INTER_NEAREST)
    return depth


def _dump(obj, path: Path) -> None:
    path.write_bytes(pickle.dumps(obj, protocol=PICKLE_PROTOCOL))


def _instruction_for(row: dict, object_index: int, part_index: int) -> str | None:
    texts = {ins["level"]: ins["text"] for ins in reversed(row["instructions"])
             if ins["object_index"] == object_index and ins["part_index"] == part_index}
    return texts.get("part") or texts.get("object")


def export(shards: Path, out: Path, fmt: str, splits: Iterable[str] = ("base", "new"), jpeg_quality: int = 95) -> Counter:
    """Write the shards' samples in layout ``fmt`` under ``out``; returns counts of what was written."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown export format '{fmt}' (formats: {', '.join(FORMATS)})")
    out = Path(out)
    counts: Counter = Counter()
    lists: dict[str, list[str]] = {"seen": [], "unseen": []}
    ga = fmt.startswith("grasp-anything")
    dirs = {"grasp-anything": ("image", "scene_description", "mask", "grasp_label_positive", "grasp_label_negative"),
            "grasp-anything-pp": ("image", "scene_description", "mask", "part_mask", "grasp_instructions",
                                  "grasp_label_positive", "grasp_label_negative"),
            "jacquard": ()}[fmt]
    for d in dirs:
        (out / d).mkdir(parents=True, exist_ok=True)
    for row in shard_rows(shards, splits):
        sid = row["id"]
        if len(row["objects"]) > 10:
            raise ValueError(f"{sid}: {len(row['objects'])} objects; the export layouts index objects with one digit")
        image = decode_image(row["image"]["bytes"])
        h, w = image.shape[:2]
        if (h, w) != (EXPORT_SIZE, EXPORT_SIZE):
            if h != w:
                raise ValueError(f"{sid}: image is {w}x{h}; only square images can be exported at 416x416")
            image = cv2.resize(image, (EXPORT_SIZE, EXPORT_SIZE), interpolation=cv2.INTER_AREA)
        scale = EXPORT_SIZE / w
        depth = _depth_mm(row)
        side = "seen" if row["split"] == "base" else "unseen"
        counts["images"] += 1
        if ga:
            (out / "image" / f"{sid}.jpg").write_bytes(encode_jpeg(image, jpeg_quality))
            _dump((row["description"], [o["name"] for o in row["objects"]]), out / "scene_description" / f"{sid}.pkl")
            if depth is not None:
                (out / "depth").mkdir(exist_ok=True)
                (out / "depth" / f"{sid}.png").write_bytes(encode_depth_png(depth))
                counts["depth_files"] += 1
        else:
            (out / sid).mkdir(parents=True, exist_ok=True)
        for i, obj in enumerate(row["objects"]):
            oi = obj["object_index"]
            mask = _resize_mask(decode_mask(obj["mask"]), EXPORT_SIZE)
            grasps = [g for g in row["grasps"] if g["object_index"] == oi]
            pos = grasp_rows([g for g in grasps if g["positive"]], scale)
            neg = grasp_rows([g for g in grasps if not g["positive"]], scale)
            counts["objects"] += 1
            if fmt == "grasp-anything":
                np.save(out / "mask" / f"{sid}_{i}.npy", mask.astype(np.uint8))
                _save_tensor(neg, out / "grasp_label_negative" / f"{sid}_{i}.pt")
                if len(pos):
                    _save_tensor(pos, out / "grasp_label_positive" / f"{sid}_{i}.pt")
                    lists[side].append(f"{sid}_{i}")
                    counts["positive_files"] += 1
            elif fmt == "grasp-anything-pp":
                np.save(out / "mask" / f"{sid}_{i}.npy", mask.astype(np.uint8))
                for part in obj["parts"]:
                    j = part["part_index"]
                    stem = f"{sid}_{i}_{j}"
                    text = _instruction_for(row, oi, j)
                    pg = [g for g in grasps if g["part_index"] == j]
                    ppos = grasp_rows([g for g in pg if g["positive"]], scale)
                    if text is None or not len(ppos):
                        counts["parts_skipped"] += 1
                        continue
                    np.save(out / "part_mask" / f"{stem}.npy", _resize_mask(decode_mask(part["mask"]), EXPORT_SIZE).astype(np.uint8))
                    _dump(text, out / "grasp_instructions" / f"{stem}.pkl")
                    _save_tensor(ppos, out / "grasp_label_positive" / f"{stem}.pt")
                    _save_tensor(grasp_rows([g for g in pg if not g["positive"]], scale),
                                 out / "grasp_label_negative" / f"{stem}.pt")
                    lists[side].append(stem)
                    counts["positive_files"] += 1
            elif len(pos):
                base = out / sid / f"{i}_{sid}"
                Path(f"{base}_RGB.png").write_bytes(encode_png(image))
                cv2.imwrite(f"{base}_mask.png", mask.astype(np.uint8) * 255)
                lines = [f"{x:.3f};{y:.3f};{th:.3f};{gw:.3f};{gh:.3f}" for _, x, y, gw, gh, th in pos.tolist()]
                Path(f"{base}_grasps.txt").write_text("".join(line + "\n" for line in lines))
                counts["positive_files"] += 1
                if depth is not None:
                    cv2.imwrite(f"{base}_perfect_depth.tiff", depth / np.float32(1000.0))
                    counts["depth_files"] += 1
    if ga:
        split_dir = out / "split" / fmt
        split_dir.mkdir(parents=True, exist_ok=True)
        for side, items in lists.items():
            _dump(sorted(items), split_dir / f"{side}.obj")
            counts[side] = len(items)
    return counts
