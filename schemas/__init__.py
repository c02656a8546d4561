"""Arrow schemas of every intermediate and of the final shard.

How each field decodes (units, coordinate conventions, mask encoding) is documented in
``schemas/README.md``; keep the two in step (``tests/schemas/test_schemas.py`` checks every field is documented).

Conventions, fixed once:
- images: HWC uint8 RGB, stored encoded (PNG in intermediates and shards) as ``struct{bytes, path}``;
- masks: COCO RLE (pycocotools, column-major, ``counts`` as the compressed UTF-8 string), ``size = [h, w]``;
- boxes: XYXY in pixels of the stored image, pixel-edge coordinates (``x1 = last column + 1``);
- grasps: ``(cx, cy, w, h, theta)`` in pixels / degrees: centre (x = column, y = row), opening width ``w``
  along the closing direction, jaw size ``h``, ``theta`` turning +x toward +y (clockwise on screen).
"""

from __future__ import annotations

import pyarrow as pa

# The version of these schemas, written into every shard's Parquet metadata (``VERSION_KEY``) and every
# chunk manifest (``schema_version``). Bump it when a field changes meaning or shape, and say here what
# changed; a reader of version N reads N and N-1 (a conversion goes in the reader) and refuses the rest,
# naming both versions (:func:`check_version`).
#   1: before versions were written (shards flat in ``shards/``).
#   2: versions written; shards under ``shards/data/`` (the Hugging Face hub layout). Rows as in 1.
SCHEMA_VERSION = 2
VERSION_KEY = b"graspgen.schema_version"
# What made the base/new split, in every shard's Parquet metadata: JSON with the rule, its reference (LVIS v1
# train image counts), base_fraction, the cut, the image rule and the sides of the categories listed in
# data/split/categories.json (written by stages/shard.py, read by dataset.shards.split_info).
SPLIT_KEY = b"graspgen.split"


class SchemaVersionError(ValueError):
    """Data written by a schema version this code cannot read."""


def check_version(found: int | None, what: str, current: int = SCHEMA_VERSION) -> int:
    """The version of ``what`` (None: written before versions were: 1) if this code reads it, else a
    :class:`SchemaVersionError` that names both versions."""
    version = 1 if found is None else int(found)
    if version in (current, current - 1):
        return version
    newer = version > current
    raise SchemaVersionError(
        f"{what} was written with schema version {version}; this code reads versions {current - 1} and {current}"
        + (" (update the code to read it)" if newer else " (regenerate it: rerun the stage that wrote it)"))


STR = pa.string()
I32 = pa.int32()
I64 = pa.int64()
F32 = pa.float32()
F64 = pa.float64()

IMAGE = pa.struct([("bytes", pa.binary()), ("path", STR)])
MASK = pa.struct([("size", pa.list_(I32)), ("counts", STR)])
BBOX = pa.list_(F32)

REJECTS = pa.schema(
    [
        ("id", STR),
        ("stage", STR),
        ("item", STR),  # null: the whole sample was rejected; else the object/part within it ("obj2", "obj2/part1")
        ("reason", STR),
        ("detail", STR),
    ]
)

SCENE_OBJECT = pa.struct(
    [
        ("key", STR),
        ("name", STR),
        ("phrase", STR),
        ("attributes", pa.list_(STR)),
        ("material", STR),
        ("color", STR),
        ("parts", pa.list_(STR)),
    ]
)
INSTRUCTION = pa.struct([("text", STR), ("level", STR), ("object_index", I32), ("part", STR)])

_SCENE_FIELDS = [
    ("id", STR),
    ("index", I64),
    ("description", STR),
    ("surface", STR),
    ("objects", pa.list_(SCENE_OBJECT)),
    ("instructions", pa.list_(INSTRUCTION)),
    ("backend", STR),
    ("model", STR),
    ("prompt", STR),  # LLM backends: the prompt fingerprint "<version>@<sha256[:12]>"; null for template
]
SCENES = pa.schema(_SCENE_FIELDS)
DEDUP = pa.schema(_SCENE_FIELDS + [("nearest_id", STR), ("nearest_score", F64)])

POSE = pa.struct(
    [("cx", F64), ("cy", F64), ("angle_deg", F64), ("length_px", F64), ("flip", pa.bool_()), ("depth", I32)]
)
RENDER_PART = pa.struct([("part_index", I32), ("name", STR), ("mask", MASK)])
RENDER_OBJECT = pa.struct(
    [("object_index", I32), ("mask", MASK), ("parts", pa.list_(RENDER_PART)), ("pose", POSE)]
)
RENDER = pa.schema(
    [
        ("id", STR),
        ("image", IMAGE),
        ("depth", IMAGE),  # nullable: uint16-millimetre PNG (schemas/README.md, Depth); null without depth
        ("width", I32),
        ("height", I32),
        ("objects", pa.list_(RENDER_OBJECT)),
        ("backend", STR),
        ("model", STR),
        ("params", STR),  # nullable: compact JSON of per-sample provenance (schemas/README.md, render)
    ]
)

GROUND_PART = pa.struct(
    [("part_index", I32), ("name", STR), ("mask", MASK), ("bbox", BBOX), ("area", I64), ("score", F32)]
)
GROUND_OBJECT = pa.struct(
    [
        ("object_index", I32),
        ("name", STR),
        ("mask", MASK),
        ("bbox", BBOX),
        ("area", I64),
        ("score", F32),
        ("parts", pa.list_(GROUND_PART)),
    ]
)
GROUND = pa.schema([("id", STR), ("objects", pa.list_(GROUND_OBJECT)), ("backend", STR), ("model", STR)])

_GRASP_FIELDS = [
    ("object_index", I32),
    ("part_index", I32),
    ("cx", F64),
    ("cy", F64),
    ("w", F64),
    ("h", F64),
    ("theta", F64),
]
CANDIDATE = pa.struct(_GRASP_FIELDS + [("proposal_score", F32)])
GRASP = pa.schema([("id", STR), ("grasps", pa.list_(CANDIDATE)), ("backend", STR), ("model", STR)])

# negative_reason: null for a positive grasp, else the first check it failed, in order
# "torque" (T~ <= 0), "not_owned", "jaw_collision" (schemas/README.md, filter)
SCORED = pa.struct(_GRASP_FIELDS + [("torque", F64), ("positive", pa.bool_()), ("negative_reason", STR)])
FILTER = pa.schema([("id", STR), ("grasps", pa.list_(SCORED)), ("n_grasps", I32), ("n_positive", I32)])

SPLIT_OBJECT = pa.struct(
    [
        ("object_index", I32),
        ("category_id", I32),
        ("category", STR),
        ("match", STR),  # "catalog" | "embedding" | "unmatched"
        ("match_score", F32),
        ("category_split", STR),  # "base" | "new" | null when unmatched
    ]
)
SPLIT = pa.schema([("id", STR), ("split", STR), ("objects", pa.list_(SPLIT_OBJECT))])

SHARD_PART = pa.struct([("part_index", I32), ("name", STR), ("mask", MASK), ("bbox", BBOX), ("area", I64)])
SHARD_OBJECT = pa.struct(
    [
        ("object_index", I32),
        ("name", STR),
        ("phrase", STR),
        ("attributes", pa.list_(STR)),
        ("material", STR),
        ("color", STR),
        ("category_id", I32),
        ("category", STR),
        ("category_split", STR),
        ("mask", MASK),
        ("bbox", BBOX),
        ("area", I64),
        ("parts", pa.list_(SHARD_PART)),
    ]
)
SHARD_INSTRUCTION = pa.struct(
    [("text", STR), ("level", STR), ("object_index", I32), ("part_index", I32), ("part", STR)]
)
PROVENANCE = pa.struct(
    [
        ("seed", I64),
        ("index", I64),
        ("scenes_backend", STR),
        ("scenes_model", STR),
        ("scenes_prompt", STR),
        ("render_backend", STR),
        ("render_model", STR),
        ("render_params", STR),  # the render record's ``params`` (JSON or null)
        ("ground_backend", STR),
        ("ground_model", STR),
        ("grasp_backend", STR),
        ("grasp_model", STR),
        ("dedup_nearest_id", STR),
        ("dedup_nearest_score", F64),
        ("pipeline_version", STR),
    ]
)
SHARD = pa.schema(
    [
        ("id", STR),
        ("image", IMAGE),
        ("depth", IMAGE),  # nullable, as in RENDER
        ("width", I32),
        ("height", I32),
        ("description", STR),
        ("surface", STR),
        ("split", STR),
        ("objects", pa.list_(SHARD_OBJECT)),
        ("grasps", pa.list_(SCORED)),
        ("instructions", pa.list_(SHARD_INSTRUCTION)),
        ("provenance", PROVENANCE),
    ]
)

BY_STAGE = {
    "scenes": SCENES,
    "dedup": DEDUP,
    "render": RENDER,
    "ground": GROUND,
    "grasp": GRASP,
    "filter": FILTER,
    "split": SPLIT,
}
