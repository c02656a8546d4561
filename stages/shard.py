"""Stage 8, shard: join every stage's output per sample and write the dataset.

Output: ``shards/data/<split>-SSSSS-of-NNNNN.parquet`` (splits ``base`` and ``new``; schema
``schemas.SHARD``) and the dataset card ``shards/README.md``: a dataset repository as the Hugging Face hub
lays it out, so ``datasets.load_dataset("shards")`` (the card's ``configs``), ``load_dataset("parquet",
data_dir="shards")`` (the file names) and a hub push all give the two splits (``dataset/shards.py``
finds and version-checks them for every reader). Shards carry Hugging Face ``datasets`` feature
metadata, so ``datasets`` decodes ``image`` and ``depth`` as Images (depth: a
16-bit PNG of uint16 millimetres, mode ``I;16``; null where the render backend gave none); pandas/pyarrow
read them as plain Parquet. The image and depth columns are stored uncompressed (they are PNG already).
A shard rolls over at ``shard.max_rows`` rows or ``shard.max_bytes`` bytes of row payload, whichever
comes first.

Only objects with masks and an LVIS category reach a shard; their grasps and instructions come with them
(an instruction whose target part has no mask is dropped and counted).

A sink in two passes, both spread over the executor (:mod:`pipeline.stage`):

1. **Index** (a chunk pass into ``data/shard/``): each sample of a split chunk is built once to learn
   whether it ships, its split and its size (``schemas.SHARD_INDEX``); what does not ship is a reject,
   so the chunk is accounted (in = out + rejected) and resumed like any other.
2. **Files**: :meth:`ShardStage.plan` lays the shipped samples out in files before any is written: per
   split, in id order (chunk by chunk), a file closing at ``max_rows`` rows or before ``max_bytes`` would
   be passed. So ``-of-NNNNN`` is known, and every file's rows, and so its bytes, do not depend on the
   workers or the executor. Each task builds and writes one whole file (atomically) and then its record
   in ``data/shard/files/``; a rerun after a kill skips the files whose record and size match. The
   dataset card and the stage's ``outputs.json`` are written last, after every file is in place.

The plan itself reads the index (three small columns a sample) and is linear in N.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa
import pyarrow.compute as pc

import schemas

from pipeline.chunk import ChunkContext, Reject, WorkerState
from pipeline.config import require
from dataset.shards import DATA_DIR, SHARD_RE, SPLITS
from pipeline.stage import SinkContext, SinkStage
from pipeline.store import ChunkStore, code_version, fingerprint, write_json, write_parquet

SOURCES = ("split", "dedup", "render", "ground", "grasp", "filter")
READ_COLUMNS = {"grasp": ["id", "backend", "model"]}  # the candidates themselves come scored from filter
# the index pass reads no image: their sizes come from Arrow (:func:`media_bytes`)
INDEX_COLUMNS = {**READ_COLUMNS, "render": ["id", "width", "height", "backend", "model", "params"]}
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


def media_bytes(render: pa.Table) -> dict[str, int]:
    """id -> encoded bytes of the sample's image and depth (0 for a null one), from the Arrow columns."""
    total = None
    for c in MEDIA_COLUMNS:
        n = pc.fill_null(pc.binary_length(pc.struct_field(render.column(c), "bytes")), 0)
        total = n if total is None else pc.add(total, n)
    return dict(zip(render.column("id").to_pylist(), total.to_pylist()))


def _row_bytes(row: dict) -> int:
    media = sum(len(row[c]["bytes"]) for c in MEDIA_COLUMNS if row.get(c))
    return media + sum(len(o["mask"]["counts"]) + sum(len(p["mask"]["counts"]) for p in o["parts"])
                       for o in row["objects"]) + 48 * len(row["grasps"]) + 512


FEATURES_FILE = Path(schemas.__file__).parent / "shard_features.json"


def schema_digest(schema: pa.Schema = schemas.SHARD) -> str:
    """What the cached features were made from: the shard schema's fields, types and nullability."""
    return hashlib.sha256(schema.remove_metadata().to_string(show_field_metadata=False).encode()).hexdigest()[:16]


def datasets_features() -> dict:
    """The ``datasets`` features of :data:`schemas.SHARD`, as ``datasets`` itself derives them, with image
    and depth as Image features (``datasets`` decodes the 16-bit depth PNG to a PIL image of mode ``I;16``
    with the millimetre values intact; a null depth stays None). Imports ``datasets`` (half a second)."""
    import datasets

    features = datasets.Features.from_arrow_schema(schemas.SHARD)
    features["image"] = datasets.Image()
    features["depth"] = datasets.Image()
    return features.to_dict()


def write_features_file(path: Path = FEATURES_FILE) -> None:
    """Refresh ``schemas/shard_features.json`` (``python -m stages.shard --features``) after a change
    of :data:`schemas.SHARD`; ``tests/stages/shard/test_shard.py`` checks it against :func:`datasets_features`."""
    write_json({"schema": schema_digest(), "features": datasets_features()}, path)


def hf_metadata() -> dict[bytes, bytes]:
    """Schema metadata that tells ``datasets`` how to decode the columns (:func:`datasets_features`).
    Read from the committed ``schemas/shard_features.json`` when it was made from the current schema,
    so the shard stage's plan does not import ``datasets``; derived again otherwise (the same bytes)."""
    try:
        cached = json.loads(FEATURES_FILE.read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        cached = {}
    features = cached["features"] if cached.get("schema") == schema_digest() else datasets_features()
    return {b"huggingface": json.dumps({"info": {"features": features}}, sort_keys=True).encode(),
            schemas.VERSION_KEY: str(schemas.SCHEMA_VERSION).encode()}


def split_metadata(table: dict) -> dict[bytes, bytes]:
    """The shards' ``graspgen.split`` metadata from the split stage's ``categories.json``: what made the split
    (rule, reference, base_fraction, cut, image rule; the same in every run of this catalog and base_fraction)
    and the side of every category listed there (the catalog's and any other of this run's objects)."""
    keep = ("rule", "reference", "base_fraction", "cut", "catalog_categories", "lvis_categories", "image_rule")
    info = {k: table[k] for k in keep}
    info["sides"] = {s: [c["category"] for c in table["categories"] if c["side"] == s] for s in SPLITS}
    return {schemas.SPLIT_KEY: json.dumps(info, sort_keys=True).encode()}


def read_categories(data_dir: Path) -> dict:
    return json.loads((Path(data_dir) / "split" / "categories.json").read_text())


INDEX = pa.schema([("id", pa.string()), ("split", pa.string()), ("bytes", pa.int64())])  # one shipped sample


def pipeline_version() -> str:
    """The code version every row's provenance names (12 hex digits of the pipeline's code)."""
    return code_version(("pipeline", "schemas", "domain", "dataset", "stages"))[:12]


def layout(index: list[tuple[int, list[dict]]], config: ShardConfig) -> dict[str, list[list[tuple[int, list[str]]]]]:
    """The shard files of each split: a list of files, each a list of (chunk, ids), from the index rows
    (``id``, ``split``, ``bytes``) of each chunk in chunk order. A file takes the split's samples in id
    order and closes before ``max_rows`` rows or ``max_bytes`` of payload would be passed (a single
    sample larger than ``max_bytes`` gets a file of its own). Pure; linear in the number of samples."""
    files: dict[str, list[list[tuple[int, list[str]]]]] = {s: [] for s in SPLITS}
    open_rows = {s: 0 for s in SPLITS}
    open_size = {s: 0 for s in SPLITS}
    for k, rows in index:
        for row in rows:
            s, n = row["split"], row["bytes"]
            if not files[s] or open_rows[s] >= config.max_rows or open_size[s] + n > config.max_bytes:
                files[s].append([])
                open_rows[s] = open_size[s] = 0
            f = files[s][-1]
            if not f or f[-1][0] != k:
                f.append((k, []))
            f[-1][1].append(row["id"])
            open_rows[s] += 1
            open_size[s] += n
    return files


def write_shard(rows: list[dict], path: Path, config: ShardConfig, media: pa.Table | None = None,
                metadata: dict[bytes, bytes] | None = None) -> None:
    """One shard file of ``rows`` (schemas.SHARD with the ``datasets`` feature metadata, ``metadata`` if
    given), atomically; media columns uncompressed,
    ``config.row_group_rows`` rows a row group. ``media``: the rows' image and depth columns as Arrow (the
    rows then hold None there), so the encoded images are never Python objects."""
    schema = schemas.SHARD.with_metadata(metadata or hf_metadata())
    table = pa.Table.from_pylist(rows, schema=schema)
    if media is not None:
        for c in MEDIA_COLUMNS:
            i = schema.get_field_index(c)
            table = table.set_column(i, schema.field(i), media.column(c).combine_chunks())
    write_parquet(table, path, media_columns=MEDIA_COLUMNS, row_group_size=config.row_group_rows)


def file_name(split: str, i: int, n: int) -> str:
    return f"{DATA_DIR}/{split}-{i:05d}-of-{n:05d}.parquet"


@dataclass(frozen=True)
class ShardFileTask:
    """Write one whole shard file: the samples ``parts`` ((chunk, ids) in order) to ``out / name``, then its
    record ``<ledger>/files/<file>.json``; skipped when that record and the file's size match."""

    name: str
    parts: tuple[tuple[int, tuple[str, ...]], ...]
    fingerprint: str
    out: str
    version: str
    metadata: dict  # the shards' schema metadata (hf_metadata(), made once by the plan)

    def run(self, state: WorkerState) -> dict:
        stage = state.stage
        path = Path(self.out) / self.name
        record_path = state.out_dir / "files" / (Path(self.name).stem + ".json")
        try:
            record = json.loads(record_path.read_text())
        except (FileNotFoundError, json.JSONDecodeError):
            record = {}
        if record.get("fingerprint") == self.fingerprint and path.is_file() and path.stat().st_size == record.get("bytes"):
            return {"files": [self.name], "rows": record["rows"], "written": False}
        rows, media = [], []
        for k, ids in self.parts:
            part_rows, part_media = stage.build_rows(state.data_dir, k, ids, self.version)
            rows += part_rows
            media.append(part_media)
        write_shard(rows, path, stage.config, pa.concat_tables(media) if media else None, self.metadata)
        write_json({"fingerprint": self.fingerprint, "bytes": path.stat().st_size, "rows": len(rows)}, record_path)
        return {"files": [self.name], "rows": len(rows), "written": True}


class ShardStage(SinkStage):
    name = "shard"
    globals_read = ("seed",)
    upstream = "split"
    reads = tuple(s for s in SOURCES if s != "split")
    read_columns = INDEX_COLUMNS
    config_cls = ShardConfig
    schema = INDEX
    spread_outputs = True
    # every code folder: each row names the pipeline version, a hash of all of them (pipeline_version)
    code = ("stages", "dataset", "schemas/README.md", "schemas/shard_features.json")

    def out_root(self, data_dir: Path, debug_dir: Path | None) -> Path:
        return debug_dir / "shards" if debug_dir is not None else Path(self.config.out_dir)

    def setup(self) -> None:
        self._version = pipeline_version()

    def _sample(self, split_row: dict, lookup, version: str) -> tuple[dict | None, list[tuple[str, str, str]]]:
        sid = split_row["id"]
        grasp = lookup("grasp", sid)
        filt = {**lookup("filter", sid), "grasp_backend": grasp["backend"], "grasp_model": grasp["model"]}
        return build_sample(lookup("dedup", sid), lookup("render", sid), lookup("ground", sid), filt, split_row,
                            self.run.seed, version)

    def process(self, rows: list[dict], ctx: ChunkContext):
        """The index pass: whether each sample ships, its split and size; what does not ship, a reject.
        Built without the images (the row's size counts their encoded lengths)."""
        media = media_bytes(ChunkStore(ctx.data_dir / "render").read(ctx.chunk, ["id", *MEDIA_COLUMNS]))

        def lookup(stage: str, sid: str) -> dict:
            row = ctx.lookup(stage, sid)
            return {**row, "image": None, "depth": None} if stage == "render" else row

        for split_row in rows:
            sid = split_row["id"]
            row, dropped = self._sample(split_row, lookup, self._version)
            yield from (Reject(sid, r, d, item=item) for item, r, d in dropped)
            if row is None:
                yield Reject(sid, "nothing_to_ship", "no object with a category and an instruction left")
            else:
                yield {"id": sid, "split": row["split"], "bytes": _row_bytes(row) + media[sid]}

    def build_rows(self, data_dir: Path, k: int, ids: tuple[str, ...], version: str) -> tuple[list[dict], pa.Table]:
        """The shard rows of samples ``ids`` (in this order) of chunk ``k``, their image and depth left None,
        and those columns for the same rows as Arrow (:func:`write_shard` puts them in)."""
        want = pa.array(list(ids), pa.string())
        tables = {}
        for s in SOURCES:
            t = ChunkStore(Path(data_dir) / s).read(k, INDEX_COLUMNS.get(s))
            tables[s] = {r["id"]: r for r in t.filter(pc.is_in(t.column("id"), value_set=want)).to_pylist()}
        render = ChunkStore(Path(data_dir) / "render").read(k, ["id", *MEDIA_COLUMNS])
        where = {sid: i for i, sid in enumerate(render.column("id").to_pylist())}
        media = render.select(list(MEDIA_COLUMNS)).take(pa.array([where[sid] for sid in ids], pa.int64()))

        def lookup(s: str, sid: str) -> dict:
            row = tables[s][sid]
            return {**row, "image": None, "depth": None} if s == "render" else row

        return [self._sample(tables["split"][sid], lookup, version)[0] for sid in ids], media

    def _index(self, ledger: Path) -> list[tuple[int, list[dict]]]:
        store = ChunkStore(ledger)
        return [(k, store.read(k).to_pylist()) for k in store.chunks()]

    def plan(self, ctx: SinkContext) -> list[ShardFileTask]:
        files_dir = ctx.out / DATA_DIR
        files_dir.mkdir(parents=True, exist_ok=True)
        for p in files_dir.iterdir():  # temp files of a killed run (write_parquet's own)
            if p.name.startswith(".") and ".tmp-" in p.name:
                p.unlink()
        ledger = ChunkStore(ctx.ledger)
        version, metadata = pipeline_version(), {**hf_metadata(), **split_metadata(read_categories(ctx.data_dir))}
        base = fingerprint({"chunks": [ledger.manifest(k)["fingerprint"] for k in ledger.chunks()],
                            "config": self.identity(), "out": str(ctx.out),
                            "split": metadata[schemas.SPLIT_KEY].decode()})
        index = self._index(ctx.ledger)
        size = {r["id"]: r["bytes"] for _, rows in index for r in rows}
        tasks = []
        for split, files in layout(index, self.config).items():
            for i, parts in enumerate(files):
                name = file_name(split, i, len(files))
                frozen = tuple((k, tuple(ids)) for k, ids in parts)
                task = ShardFileTask(name, frozen, fingerprint([base, name, frozen]), str(ctx.out.resolve()), version,
                                     metadata)
                tasks.append((-sum(size[i] for _, ids in parts for i in ids), name, task))
        return [t for *_, t in sorted(tasks)]  # the largest files first: the workers finish together

    def finish(self, ctx: SinkContext, records: list[dict]) -> dict:
        files = sorted(f for r in records for f in r["files"])
        out = ctx.out
        for folder in (out / DATA_DIR, out):  # shards of an earlier run with other counts, or in the old flat layout
            for p in folder.iterdir():
                if SHARD_RE.match(p.name) and str(p.relative_to(out)) not in files:
                    p.unlink()
        records_dir = ctx.ledger / "files"
        if records_dir.is_dir():
            for p in records_dir.iterdir():
                if f"{DATA_DIR}/{p.stem}.parquet" not in files:
                    p.unlink()
        ledger = ChunkStore(ctx.ledger)
        counts = {s: 0 for s in SPLITS}
        scene_backends: set[str] = set()
        n_in = 0
        dedup = ChunkStore(ctx.data_dir / "dedup")
        for k in ledger.chunks():
            shipped = ledger.read(k, ["id", "split"])
            for s in shipped.column("split").to_pylist():
                counts[s] += 1
            rej = ledger.read_rejects(k)
            seen = set(shipped.column("id").to_pylist())
            seen |= set(pc.filter(rej.column("id"), pc.is_null(rej.column("item"))).to_pylist())
            n_in += len(seen)
            d = dedup.read(k, ["id", "backend"])
            scene_backends |= {b for i, b in zip(d.column("id").to_pylist(), d.column("backend").to_pylist()) if i in seen}
        ordered = [f for s in SPLITS for f in files if Path(f).name.startswith(f"{s}-")]
        write_card(out / "README.md", counts, ordered, self.config, self.run.seed, read_categories(ctx.data_dir),
                   sorted(scene_backends))
        return {"files": files + ["README.md"], "counts": counts, "n_in": n_in, "n_out": sum(counts.values())}


def _shard_field_docs() -> str:
    text = (Path(__file__).resolve().parent.parent / "schemas" / "README.md").read_text()
    m = re.search(r"^## Shard rows.*?(?=^## |\Z)", text, flags=re.S | re.M)
    return m.group(0).strip() if m else ""


def write_card(path: Path, counts: dict[str, int], files: list[str], config: ShardConfig, seed: int,
               split: dict, scene_backends: list[str] = ()) -> None:
    """The dataset card: YAML ``configs`` block, counts, the split's rule and sides (``split``: the split
    stage's ``categories.json``), how each field decodes, provenance, licence."""
    categories = split["categories"]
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
        "Base and new are properties of the LVIS v1 category, fixed before generation and the same for every",
        f"run, seed and scene backend. The rule: {split['rule']}. The reference: {split['reference']} (how many",
        "images of LVIS v1's train annotations hold each category; `prompts/lvis_v1_categories.tsv` in the",
        f"repository). With base_fraction {split['base_fraction']}, {_sides_sentence(split)} Every shard's",
        "Parquet metadata says the same under `graspgen.split` (JSON: rule, reference, base_fraction, cut, sides).",
        "A free-text object (an LLM's) maps to an LVIS category and so to that category's side.",
        "",
        "An image is `base` iff all its objects are of base categories; any new-category object makes it",
        "`new`, so no new-category object appears in a base image and no image is in both splits.",
        "",
    ]
    total = sum(counts.values())
    if "template" in scene_backends:
        lines += [
            "Template scenes keep base images plentiful: a share of the scenes (`scenes.balance.base_scenes`)",
            "holds only objects of base categories, the others exactly one object of a new category among base",
            "ones.",
            "",
        ]
    run = split["run_frequency"]
    lines += [
        "For information: ranked by this dataset's own object counts instead (the paper's rule on this run),",
        f"{run['disagree']} of the {run['categories']} categories with objects here would be on the other side.",
        "",
        f"Shares of images: base {counts.get('base', 0) / max(1, total):.1%}, new {counts.get('new', 0) / max(1, total):.1%}.",
        "",
        "Categories with objects in this dataset:",
        "",
        "| side | categories (LVIS v1 name: objects) |",
        "|---|---|",
    ]
    for side in SPLITS:
        cats = [f"{c['category']}: {c['objects']}" for c in categories if c["side"] == side and c["objects"]]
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
        f"Data: {config.license}. LVIS category names and train image counts: LVIS v1 (CC BY 4.0), via the",
        "mmdet 3.3.0 package and detectron2 (both Apache-2.0); see `prompts/ATTRIBUTION.md` in the repository.",
        "",
    ]
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text("\n".join(lines))
    os.replace(tmp, path)


def _sides_sentence(split: dict) -> str:
    cut, n = split["cut"], split["catalog_categories"]
    where = ("no catalog category is base." if cut is None else
             f"the cut is `{cut['category']}` ({cut['image_count']} train images): every LVIS category before it in "
             "that order is base, every one after it new.")
    return f"{n['base']} of the catalog's {n['base'] + n['new']} categories are base and {n['new']} new; {where}"


STAGE = ShardStage


if __name__ == "__main__":
    import sys

    if sys.argv[1:] != ["--features"]:
        sys.exit("usage: python -m stages.shard --features   (refresh schemas/shard_features.json)")
    write_features_file()
    print(f"wrote {FEATURES_FILE}")
