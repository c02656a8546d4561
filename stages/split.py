"""Stage 7, split: LVIS categories for every object, and the base/new split (paper Sec. 5.1).

Mapping: a template object maps through its catalog entry's LVIS name; a free-text name (an LLM backend's)
maps to the LVIS category whose name embedding (MiniLM, cosine) is nearest, if the cosine reaches
``split.match_threshold``; otherwise the object is rejected (item reject ``lvis_unmatched``) and left out
of the shards.

Split: count objects per category over the whole dataset; rank categories by count (ties by name); the
first ``round(base_fraction * n)`` are **base**, the rest **new**.

Leakage rule: an image belongs to exactly one split. It is ``base`` iff every one of its (matched)
objects is of a base category; an image with any new-category object is ``new``. So no new-category
object ever appears in a base training sample, and no image is on both sides (the released anchor
split put 1,712 images on both).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import schemas
from domain.catalog import load_catalog, load_lvis
from pipeline.config import require
from pipeline.chunk import ChunkContext, Reject, WorkerState
from pipeline.stage import WholeContext, WholeInputStage
from pipeline.store import ChunkStore, write_json

COUNT_CHUNKS = 16  # input chunks per counting task


@dataclass(frozen=True)
class SplitConfig:
    base_fraction: float = 0.7
    match_threshold: float = 0.6  # min cosine between a free-text name and an LVIS name
    model: str | None = None  # local encoder path for free-text names; null = packaged MiniLM

    def __post_init__(self) -> None:
        require(0.0 < self.base_fraction < 1.0, "base_fraction", f"must be in (0, 1), got {self.base_fraction}")
        require(-1.0 <= self.match_threshold <= 1.0, "match_threshold", "must be in [-1, 1]")


def assign_sides(counts: Mapping[str, int], base_fraction: float) -> dict[str, str]:
    """Category -> "base" | "new": the ``round(base_fraction * n)`` most frequent categories are base
    (ranked by count descending, ties by name ascending; .5 rounds up)."""
    ranked = sorted(counts, key=lambda c: (-counts[c], c))
    n_base = math.floor(base_fraction * len(ranked) + 0.5)
    return {c: ("base" if r < n_base else "new") for r, c in enumerate(ranked)}


def sample_split(sides: Iterable[str]) -> str:
    """The leakage rule: "new" if any object is of a new category, else "base"."""
    return "new" if any(s == "new" for s in sides) else "base"


class LvisMatcher:
    """Object -> (category_id, category, how, score) or None when unmatched."""

    def __init__(self, threshold: float, model: str | None = None):
        self.catalog = load_catalog()
        self.lvis = load_lvis()
        self.by_name = {c.name: c for c in self.lvis}
        self.threshold = threshold
        self.model = model
        self._encoder = None
        self._lvis_emb = None
        self._cache: dict[str, tuple | None] = {}

    def _embed_match(self, name: str):
        if self._encoder is None:
            from domain.text_embed import shared_encoder

            self._encoder = shared_encoder(self.model)
            self._lvis_emb = self._encoder.encode([c.text for c in self.lvis])
        sims = self._lvis_emb @ self._encoder.encode([name])[0]
        best = int(np.argmax(sims))
        score = float(sims[best])
        if score < self.threshold:
            return None, score, self.lvis[best]
        c = self.lvis[best]
        return (c.id, c.name, "embedding", score), score, c

    def match(self, obj: Mapping) -> tuple | None:
        key = obj.get("key")
        if key and key in self.catalog.objects:
            c = self.by_name[self.catalog.objects[key].lvis]
            return (c.id, c.name, "catalog", 1.0)
        name = obj["name"]
        if name not in self._cache:
            self._cache[name] = self._embed_match(name)
        return self._cache[name][0]

    def explain(self, obj: Mapping) -> str:
        _, score, best = self._cache[obj["name"]]
        return f"'{obj['name']}': nearest LVIS name '{best.name}' at cosine {score:.3f} < {self.threshold}"


@dataclass(frozen=True)
class CountTask:
    """The objects per LVIS category among the samples of some input chunks (the split's first step)."""

    chunks: tuple[int, ...]

    def run(self, state: WorkerState) -> dict:
        stage = state.stage
        stage.ensure_setup()
        counts: Counter = Counter()
        stores = {s: ChunkStore(state.data_dir / s) for s in (stage.upstream, "dedup", "ground")}
        for k in self.chunks:
            scenes = stores["dedup"].read(k, ["id", "objects"])
            ground = stores["ground"].read(k, ["id", "objects"])
            scene_by_id = dict(zip(scenes.column("id").to_pylist(), scenes.column("objects").to_pylist()))
            ground_by_id = dict(zip(ground.column("id").to_pylist(), ground.column("objects").to_pylist()))
            for sid in stores[stage.upstream].read(k, ["id"]).column("id").to_pylist():
                for _, obj in stage._objects({"objects": scene_by_id[sid]}, {"objects": ground_by_id[sid]}):
                    m = stage.matcher.match(obj)
                    if m is not None:
                        counts[m[1]] += 1
        return {"counts": dict(counts)}


class SplitStage(WholeInputStage):
    """Whole-input: the sides come from the category counts over every chunk. ``prepare`` counts them as
    tasks of ``COUNT_CHUNKS`` chunks (each reads the ids and objects of its samples: linear in N), keeping
    a count per category (memory O(categories)); the chunks are then computed on the executor too."""

    name = "split"
    upstream = "filter"
    reads = ("dedup", "ground")
    scope = "all"
    spread_chunks = True
    config_cls = SplitConfig
    schema = schemas.SPLIT
    code = ("stages/__init__.py", "stages/split.py", "prompts/catalog.yaml", "prompts/materials.yaml",
            "prompts/lvis_v1_categories.tsv")

    def setup(self) -> None:
        self.matcher = LvisMatcher(self.config.match_threshold, self.config.model)

    def _objects(self, scene: dict, ground: dict) -> list[tuple[int, dict]]:
        return [(o["object_index"], scene["objects"][o["object_index"]]) for o in ground["objects"]]

    def prepare(self, ctx: WholeContext) -> None:
        counts: Counter = Counter()
        tasks = [CountTask(tuple(ctx.chunks[i:i + COUNT_CHUNKS])) for i in range(0, len(ctx.chunks), COUNT_CHUNKS)]
        for result in ctx.map(tasks):
            counts.update(result["counts"])
        self.counts = counts
        self.sides = assign_sides(counts, self.config.base_fraction)

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        for row in rows:
            scene, ground = ctx.lookup("dedup", row["id"]), ctx.lookup("ground", row["id"])
            objects = []
            for i, obj in self._objects(scene, ground):
                m = self.matcher.match(obj)
                if m is None:
                    yield Reject(row["id"], "lvis_unmatched", self.matcher.explain(obj), item=f"obj{i}")
                    objects.append({"object_index": i, "category_id": None, "category": None, "match": "unmatched",
                                    "match_score": None, "category_split": None})
                    continue
                cid, cname, how, score = m
                objects.append({"object_index": i, "category_id": cid, "category": cname, "match": how,
                                "match_score": score, "category_split": self.sides[cname]})
            matched = [o["category_split"] for o in objects if o["category_split"] is not None]
            if not matched:
                yield Reject(row["id"], "lvis_unmatched", "no object of the scene maps to an LVIS category")
                continue
            yield {"id": row["id"], "split": sample_split(matched), "objects": objects}

    def finalize(self, out_dir: Path) -> None:
        ranked = sorted(self.counts, key=lambda c: (-self.counts[c], c))
        by_name = {c.name: c for c in load_lvis()}
        write_json(
            {
                "base_fraction": self.config.base_fraction,
                "rule": "an image is base iff all its objects are of base categories; any new-category object makes it new",
                "categories": [
                    {"rank": r, "category_id": by_name[c].id, "category": c, "objects": self.counts[c], "side": self.sides[c]}
                    for r, c in enumerate(ranked)
                ],
            },
            out_dir / "categories.json",
        )


STAGE = SplitStage
