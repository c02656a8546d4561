"""Stage 8, shard: join every stage's output per sample and write the dataset.

Output: ``shards/data/<split>-SSSSS-of-NNNNN.parquet`` (splits ``base`` and ``new``; schema
``schemas.SHARD``) and the dataset card ``shards/README.md``: a dataset repository as the Hugging Face hub
lays it out, so ``datasets.load_dataset("shards")`` (the card's ``configs``), ``load_dataset("parquet",
data_dir="shards")`` (the file names) and a hub push all give the two splits (``pipeline/shards.py``
finds and version-checks them for every reader). Shards carry Hugging Face ``datasets`` feature
metadata, so ``datasets`` decodes ``image`` and ``depth`` as Images (depth: a
16-bit PNG of uint16 millimetres, mode ``I;16``; null where the render backend gave none); pandas/pyarrow
read them as plain Parquet. The image and depth columns are stored uncompressed (they are PNG already).
A shard rolls over at ``shard.max_rows`` rows or ``shard.max_bytes`` bytes of row payload, whichever
comes first.

Only objects with masks and an LVIS category reach a shard; their grasps and instructions come with them
(an instruction whose target part has no mask is dropped and counted).
"""

from __future__ import annotations

import collections
import json
import os
import re
import time
from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa

import schemas
from pipeline.config import require
from pipeline.runner import (AccountingError, MissingInputError, Reject, RunSummary, Selection, Stage, debug_root,
                             progress_bar)
from pipeline.shards import DATA_DIR, SHARD_RE, SPLITS
from pipeline.store import ChunkStore, code_version, fingerprint, write_parquet

SOURCES = ("split", "dedup", "render", "ground", "grasp", "filter")
READ_COLUMNS = {"grasp": ["id", "backend", "model"]}  # the candidates themselves come scored from filter
MEDIA_COLUMNS = ("image", "depth")  # already-encoded PNGs: stored uncompressed


@dataclass(frozen=True)
class ShardConfig:
    out_dir: str = "shards"
    max_rows: int = 10_000
    max_bytes: int = 300_000_000
    row_group_rows: int = 64
    license: str = "cc-by-4.0"

    def __post_init__(self) -> None:
        require(self.max_rows >= 1, "max_rows", f"must be >= 1, got {self.max_rows}")
        require(self.max_bytes >= 1_000, "max_bytes", f"must be >= 1000, got {self.max_bytes}")
        require(self.row_group_rows >= 1, "row_group_rows", f"must be >= 1, got {self.row_group_rows}")


def build_sample(scene: dict, render: dict, ground: dict, filt: dict, split: dict, seed: int,
                 version: str) -> tuple[dict | None, list[tuple[str, str, str]]]:
    """One shard row from the stages' records of a sample, and the (item, reason, detail) left out. Pure."""
    dropped = []
    cats = {o["object_index"]: o for o in split["objects"] if o["category"] is not None}
    objects = []
    kept_parts: dict[int, set[int]] = {}
    for g in ground["objects"]:
        i = g["object_index"]
        if i not in cats:
            continue  # unmatched: already in the split stage's ledger
        s = scene["objects"][i]
        c = cats[i]
        parts = [{k: p[k] for k in ("part_index", "name", "mask", "bbox", "area")} for p in g["parts"]]
        kept_parts[i] = {p["part_index"] for p in parts}
        objects.append({
            "object_index": i, "name": s["name"], "phrase": s["phrase"], "attributes": s["attributes"],
            "material": s["material"], "color": s["color"], "category_id": c["category_id"],
            "category": c["category"], "category_split": c["category_split"], "mask": g["mask"],
            "bbox": g["bbox"], "area": g["area"], "parts": parts,
        })
    instructions = []
    for ins in scene["instructions"]:
        i = ins["object_index"]
        if i not in kept_parts:
            dropped.append((f"obj{i}", "instruction_dropped", f"{ins['text']!r}: object not in the sample"))
            continue
        j = scene["objects"][i]["parts"].index(ins["part"])
        if j not in kept_parts[i]:
            dropped.append((f"obj{i}/part{j}", "instruction_dropped", f"{ins['text']!r}: part has no mask"))
            continue
        instructions.append({**ins, "part_index": j})
    if not objects or not instructions:
        return None, dropped
    grasps = [g for g in filt["grasps"] if g["object_index"] in kept_parts]
    row = {
        "id": scene["id"],
        "image": render["image"],
        "depth": render.get("depth"),
        "width": render["width"],
        "height": render["height"],
        "description": scene["description"],
        "surface": scene["surface"],
        "split": split["split"],
        "objects": objects,
        "grasps": grasps,
        "instructions": instructions,
        "provenance": {
            "seed": seed, "index": scene["index"],
            "scenes_backend": scene["backend"], "scenes_model": scene["model"],
            "scenes_prompt": scene["prompt"],
            "render_backend": render["backend"], "render_model": render["model"],
            "render_params": render.get("params"),
            "ground_backend": ground["backend"], "ground_model": ground["model"],
            "grasp_backend": filt.get("grasp_backend"), "grasp_model": filt.get("grasp_model"),
            "dedup_nearest_id": scene["nearest_id"], "dedup_nearest_score": scene["nearest_score"],
            "pipeline_version": version,
        },
    }
    return row, dropped


def _row_bytes(row: dict) -> int:
    media = sum(len(row[c]["bytes"]) for c in MEDIA_COLUMNS if row.get(c))
    return media + sum(len(o["mask"]["counts"]) + sum(len(p["mask"]["counts"]) for p in o["parts"])
                       for o in row["objects"]) + 48 * len(row["grasps"]) + 512


def hf_metadata() -> dict[bytes, bytes]:
    """Schema metadata that tells ``datasets`` how to decode the columns: image and depth as Image features
    (``datasets`` decodes the 16-bit depth PNG to a PIL image of mode ``I;16`` with the millimetre values
    intact; a null depth stays None)."""
    import datasets

    features = datasets.Features.from_arrow_schema(schemas.SHARD)
    features["image"] = datasets.Image()
    features["depth"] = datasets.Image()
    return {b"huggingface": json.dumps({"info": {"features": features.to_dict()}}, sort_keys=True).encode(),
            schemas.VERSION_KEY: str(schemas.SCHEMA_VERSION).encode()}


class ShardWriter:
    """Rolls rows of one split into temp shard files; :meth:`close` returns their paths in order."""

    def __init__(self, out: Path, split: str, config: ShardConfig, metadata: dict):
        self.out, self.split, self.config = out, split, config
        self.schema = schemas.SHARD.with_metadata(metadata)
        self.rows: list[dict] = []
        self.size = 0
        self.paths: list[Path] = []
        self.count = 0

    def add(self, row: dict) -> None:
        nbytes = _row_bytes(row)
        if self.rows and (len(self.rows) >= self.config.max_rows or self.size + nbytes > self.config.max_bytes):
            self.flush()
        self.rows.append(row)
        self.size += nbytes
        self.count += 1

    def flush(self) -> None:
        if not self.rows:
            return
        path = self.out / f".tmp-{self.split}-{len(self.paths):05d}.parquet"
        write_parquet(pa.Table.from_pylist(self.rows, schema=self.schema), path, media_columns=MEDIA_COLUMNS,
                      row_group_size=self.config.row_group_rows)
        self.paths.append(path)
        self.rows, self.size = [], 0

    def close(self) -> list[Path]:
        self.flush()
        return self.paths


class ShardStage(Stage):
    name = "shard"
    globals_read = ("seed",)
    upstream = "split"
    config_cls = ShardConfig
    schema = schemas.SHARD
    code = ("stages/__init__.py", "stages/shard.py", "schemas/README.md")
    sink = True

    def run_sink(self, data_dir: Path, out_dir: Path | None, selection: Selection, progress: bool = True) -> RunSummary:
        t0 = time.perf_counter()
        data_dir = Path(data_dir)
        debug = debug_root(data_dir)
        out = Path(out_dir or (Path(self.config.out_dir) if not selection.active else debug / "shards"))
        ledger = ChunkStore(debug / "shard" if selection.active else data_dir / "shard")
        summary = RunSummary(self.name, out)
        stores = {s: ChunkStore(data_dir / s) for s in SOURCES}
        chunks = stores["split"].chunks()
        if not chunks:
            raise MissingInputError(f"shard: no input in {stores['split'].root} — run the 'split' stage first")
        fps = {s: [stores[s].manifest(k)["fingerprint"] for k in chunks] for s in SOURCES}
        fp = fingerprint({**self.identity(), "inputs": fps, "selection": selection.as_dict()})
        m = ledger.manifest(0)
        if m and m.get("fingerprint") == fp and _intact(out, m) and (out / "README.md").exists():
            summary.n_in, summary.n_out, summary.n_rejected = m["n_in"], m["n_out"], m["n_rejected"]
            summary.reasons.update(m["reasons"])
            summary.item_reasons.update(m["item_reasons"])
            summary.chunks = summary.chunks_skipped = 1
            summary.seconds = time.perf_counter() - t0
            return summary

        files_dir = out / DATA_DIR
        files_dir.mkdir(parents=True, exist_ok=True)
        for p in files_dir.iterdir():  # temp files of a killed run: the writer's and write_parquet's own
            if p.name.startswith(".") and ".tmp-" in p.name:
                p.unlink()
        meta = hf_metadata()
        writers = {s: ShardWriter(files_dir, s, self.config, meta) for s in SPLITS}
        rejects: list[Reject] = []
        n_in = 0
        remaining = selection.limit
        scene_backends: set[str] = set()
        version = code_version(("pipeline", "schemas", "stages"))[:12]
        total = sum(stores["split"].manifest(k)["n_out"] for k in chunks)
        bar = progress_bar(total, self.name, enabled=progress)
        for k in chunks:
            tables = {s: {r["id"]: r for r in stores[s].read(k, READ_COLUMNS.get(s)).to_pylist()}
                      for s in SOURCES if s != "split"}
            for split_row in stores["split"].read(k).to_pylist():
                sid = split_row["id"]
                if selection.ids is not None and sid not in selection.ids:
                    continue
                if remaining is not None:
                    if remaining <= 0:
                        break
                    remaining -= 1
                n_in += 1
                scene_backends.add(tables["dedup"][sid]["backend"])
                filt = {**tables["filter"][sid], "grasp_backend": tables["grasp"][sid]["backend"],
                        "grasp_model": tables["grasp"][sid]["model"]}
                row, dropped = build_sample(tables["dedup"][sid], tables["render"][sid], tables["ground"][sid], filt,
                                            split_row, self.run.seed, version)
                rejects += [Reject(sid, r, d, item=item) for item, r, d in dropped]
                if row is None:
                    rejects.append(Reject(sid, "nothing_to_ship", "no object with a category and an instruction left"))
                else:
                    writers[row["split"]].add(row)
                bar.update(1)
        bar.close()
        counts, files = {}, []
        for s, w in writers.items():
            tmp = w.close()
            counts[s] = w.count
            for i, p in enumerate(tmp):
                final = files_dir / f"{s}-{i:05d}-of-{len(tmp):05d}.parquet"
                os.replace(p, final)
                files.append(f"{DATA_DIR}/{final.name}")
        for folder in (files_dir, out):  # shards of an earlier run with other counts, or in the old flat layout
            for p in folder.iterdir():
                if SHARD_RE.match(p.name) and str(p.relative_to(out)) not in files:
                    p.unlink()
        sample_rejects = [r for r in rejects if r.item is None]
        n_out = sum(counts.values())
        if n_in != n_out + len(sample_rejects):
            raise AccountingError(f"shard: {n_in} in != {n_out} out + {len(sample_rejects)} rejected")
        categories = json.loads((data_dir / "split" / "categories.json").read_text())["categories"]
        write_card(out / "README.md", counts, files, self.config, self.run.seed, categories, sorted(scene_backends))
        manifest = {
            "stage": self.name, "chunk": 0, "fingerprint": fp, "n_in": n_in, "n_out": n_out,
            "n_rejected": len(sample_rejects), "files": files, "counts": counts,
            "sizes": {f: (out / f).stat().st_size for f in files},
            "reasons": dict(collections.Counter(r.reason for r in sample_rejects)),
            "item_reasons": dict(collections.Counter(r.reason for r in rejects if r.item is not None)),
        }
        rej_table = pa.Table.from_pylist(
            [{"id": r.id, "stage": self.name, "item": r.item, "reason": r.reason, "detail": r.detail} for r in rejects],
            schema=schemas.REJECTS,
        )
        ledger.write(0, schemas.SHARD.empty_table().select(["id"]), rej_table, manifest)
        summary.n_in, summary.n_out, summary.n_rejected = n_in, n_out, len(sample_rejects)
        summary.reasons.update(manifest["reasons"])
        summary.item_reasons.update(manifest["item_reasons"])
        summary.chunks = 1
        summary.computed_in = n_in
        summary.seconds = time.perf_counter() - t0
        return summary


def _intact(out: Path, manifest: dict) -> bool:
    """Every shard file of a finished run is there with the size it was written with (a truncated or
    replaced shard makes the run rewrite them)."""
    sizes = manifest.get("sizes")
    if not isinstance(sizes, dict) or set(sizes) != set(manifest.get("files", [])):
        return False
    return all((out / f).is_file() and (out / f).stat().st_size == n for f, n in sizes.items())


def _shard_field_docs() -> str:
    text = (Path(__file__).resolve().parent.parent / "schemas" / "README.md").read_text()
    m = re.search(r"^## Shard rows.*?(?=^## |\Z)", text, flags=re.S | re.M)
    return m.group(0).strip() if m else ""


def write_card(path: Path, counts: dict[str, int], files: list[str], config: ShardConfig, seed: int,
               categories: list[dict], scene_backends: list[str] = ()) -> None:
    """The dataset card: YAML ``configs`` block, counts, how each field decodes, provenance, licence."""
    data_files = "\n".join(f"  - split: {s}\n    path: \"{DATA_DIR}/{s}-*.parquet\"" for s in SPLITS if counts.get(s))
    lines = [
        "---",
        f"license: {config.license}",
        "task_categories:\n- robotics\n- object-detection",
        "tags:\n- grasp-detection\n- language-driven-grasping\n- synthetic",
        "configs:\n- config_name: default\n  data_files:\n" + data_files,
        "---",
        "",
        "# Synthetic language-driven grasp dataset",
        "",
        "Generated by this repository's pipeline (`dvc repro`): scene descriptions and grasp instructions,",
        "rendered images, object and part masks, grasp rectangles scored with the torque surrogate",
        "T~ = (cos a1 + cos a2) / R, LVIS categories and a base/new split, following the Grasp-Anything++",
        "recipe.",
        "",
        "## Splits",
        "",
        "| split | images | files |",
        "|---|---:|---|",
    ]
    for s in SPLITS:
        fs = [f for f in files if Path(f).name.startswith(f"{s}-")]
        lines.append(f"| {s} | {counts.get(s, 0)} | {', '.join(fs) or '-'} |")
    lines += [
        "",
        "Base categories are the 70% most frequent LVIS categories among this dataset's objects, new the",
        "rest. An image is `base` iff all its objects are of base categories; any new-category object makes",
        "it `new`, so no new-category object appears in a base image and no image is in both splits.",
        "",
    ]
    total = sum(counts.values())
    if "template" in scene_backends:
        lines += [
            "Template scenes are drawn from a category partition fixed before generation (`scenes.balance`,",
            "independent of the run seed): a share of the scenes holds only objects of base-side categories,",
            "the others exactly one object of a new-side category among base ones. Base categories are then",
            "several times as frequent as new ones, so the frequency rule above recovers the partition and",
            "base images stay plentiful; free-text scenes follow the frequency rule alone.",
            "",
        ]
    lines += [
        f"Shares of images: base {counts.get('base', 0) / max(1, total):.1%}, new {counts.get('new', 0) / max(1, total):.1%}.",
        "",
        "| side | categories (LVIS v1 name: objects) |",
        "|---|---|",
    ]
    for side in SPLITS:
        cats = [f"{c['category']}: {c['objects']}" for c in categories if c["side"] == side]
        lines.append(f"| {side} ({len(cats)}) | {', '.join(cats) or '-'} |")
    lines += [
        "",
        "## Loading",
        "",
        "```python",
        "import datasets",
        "ds = datasets.load_dataset(\"shards\")                       # splits base / new (this card's configs)",
        "ds = datasets.load_dataset(\"parquet\", data_dir=\"shards\")   # the same splits, from the file names",
        "import pandas as pd",
        "df = pd.read_parquet(\"shards/data\", filters=[(\"split\", \"=\", \"base\")])  # one table",
        "```",
        "",
        "## Depth",
        "",
        "`depth` is a 16-bit single-channel PNG registered with `image`: (H, W) uint16 **millimetres** along",
        "the optical axis of a pinhole camera looking straight down at the support surface (with the default",
        "`render.depth` params: 700 mm away at the image centre, tilted by up to 3 degrees, 1.2 mm per pixel on",
        "the surface at 416 px, 0.5 mm noise), rounded to 1 mm;",
        "0 means no depth, and the column is null for rows whose render backend gave no depth. `datasets`",
        "decodes it as an Image of mode `I;16`: `np.array(row[\"depth\"])` is uint16 mm; with cv2:",
        "`cv2.imdecode(np.frombuffer(b, np.uint8), cv2.IMREAD_UNCHANGED)`. Objects are synthetic solids",
        "(round parts domed, flat parts slabs, handles raised, stacked in draw order), not measured shapes.",
        "",
        _shard_field_docs(),
        "",
        "## Provenance",
        "",
        f"Run seed {seed}. Each row's `provenance` names the backend and model of every stage and the",
        "pipeline code version; `render_params` (JSON, null for procedural rows) adds a text-to-image",
        "model's revision, scheduler, steps, guidance and the sample's seed, and a depth model's mapping;",
        "the same params and code give the same bytes.",
        "",
        "## Licence",
        "",
        f"Data: {config.license}. LVIS category names: LVIS v1 (CC BY 4.0), via the mmdet 3.3.0 package",
        "(Apache-2.0); see `prompts/ATTRIBUTION.md` in the repository.",
        "",
    ]
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text("\n".join(lines))
    os.replace(tmp, path)


STAGE = ShardStage
