"""Stage 7, split: LVIS categories for every object, and the base/new split (paper Sec. 5.1).

Mapping: a template object maps through its catalog entry's LVIS name; a free-text name (an LLM backend's)
maps to the LVIS category whose name embedding (MiniLM, cosine) is nearest, if the cosine reaches
``split.match_threshold``; otherwise the object is rejected (item reject ``lvis_unmatched``) and left out
of the shards.

Split: a category's side is fixed before generation by the rule of :mod:`domain.catalog.sides`: the
paper's 70/30 by frequency, with LVIS v1's own train image counts as the frequencies (not this run's), cut
at the catalog's ``round_half_up(base_fraction * n)``-th category. So every run, seed and backend puts a
category on the same side, and a free-text name goes to the side of the LVIS category it maps to. The
stage still counts this run's objects per category and, for information only, reports how a ranking by
those counts would have split (``run_rank``, ``run_side`` in ``categories.json``, and how many disagree).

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
from domain.catalog import DEFAULT_BASE_FRACTION, Sides, catalog_sides, load_catalog, load_lvis
from pipeline.config import require
from pipeline.chunk import ChunkContext, Reject, WorkerState
from pipeline.stage import WholeContext, WholeInputStage
from pipeline.store import ChunkStore, write_json

COUNT_CHUNKS = 16  # input chunks per counting task
IMAGE_RULE = "an image is base iff all its objects are of base categories; any new-category object makes it new"


@dataclass(frozen=True)
class SplitConfig:
    base_fraction: float = DEFAULT_BASE_FRACTION  # of the catalog's categories (domain/catalog/sides.py)
    match_threshold: float = 0.6  # min cosine between a free-text name and an LVIS name
    model: str | None = None  # local encoder path for free-text names; null = packaged MiniLM

    def __post_init__(self) -> None:
        require(0.0 < self.base_fraction < 1.0, "base_fraction", f"must be in (0, 1), got {self.base_fraction}")
        require(-1.0 <= self.match_threshold <= 1.0, "match_threshold", "must be in [-1, 1]")


def run_frequency_sides(counts: Mapping[str, int], base_fraction: float) -> dict[str, tuple[int, str]]:
    """For information only, not the split: category -> (rank, "base" | "new") by this run's own object
    counts, the ``round_half_up(base_fraction * n)`` most frequent of the ``n`` counted categories base
    (ranked by count descending, ties by name ascending)."""
    ranked = sorted(counts, key=lambda c: (-counts[c], c))
    n_base = math.floor(base_fraction * len(ranked) + 0.5)
    return {c: (r, "base" if r < n_base else "new") for r, c in enumerate(ranked)}


def category_table(sides: Sides, counts: Mapping[str, int]) -> dict:
    """``categories.json``: what made the split (:meth:`Sides.describe`), the image rule, how this run's
    own frequencies would have split, and one entry for every catalog category and every other category
    with objects in this run, in the rule's order."""
    run = run_frequency_sides(counts, sides.base_fraction)
    catalog = {c.name for c in sides.catalog}
    listed = sorted(catalog | {c for c, n in counts.items() if n > 0}, key=lambda c: sides.ranks[c])
    entries = []
    for name in listed:
        c = sides.order[sides.ranks[name]]
        run_rank, run_side = run.get(name, (None, None))
        entries.append({"category_id": c.id, "category": name, "image_count": c.image_count,
                        "lvis_rank": sides.ranks[name], "catalog": name in catalog, "side": sides.side(name),
                        "objects": counts.get(name, 0), "run_rank": run_rank, "run_side": run_side})
    disagree = [e["category"] for e in entries if e["run_side"] is not None and e["run_side"] != e["side"]]
    return {
        **sides.describe(),
        "image_rule": IMAGE_RULE,
        "run_frequency": {
            "note": "for information only: the sides a ranking by this run's own object counts would give "
                    "(the paper's rule on this run), not the split",
            "categories": len(run),
            "disagree": len(disagree),
            "disagreeing": disagree,
        },
        "categories": entries,
    }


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
    """Whole-input for its report: the sides are the rule's (:func:`catalog_sides`), and ``categories.json``
    also holds this run's object counts per category over every chunk. ``prepare`` counts them as tasks of
    ``COUNT_CHUNKS`` chunks (each reads the ids and objects of its samples: linear in N), keeping a count
    per category (memory O(categories)); the chunks are then computed on the executor too."""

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
        self.sides = catalog_sides(self.config.base_fraction)  # the rule's, not the counts': fixed before any run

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
                                "match_score": score, "category_split": self.sides.side(cname)})
            matched = [o["category_split"] for o in objects if o["category_split"] is not None]
            if not matched:
                yield Reject(row["id"], "lvis_unmatched", "no object of the scene maps to an LVIS category")
                continue
            yield {"id": row["id"], "split": sample_split(matched), "objects": objects}

    def finalize(self, out_dir: Path) -> None:
        write_json(category_table(self.sides, self.counts), out_dir / "categories.json")


STAGE = SplitStage
