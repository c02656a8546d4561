"""Base/new is a property of the category (domain/catalog/sides.py): two runs of the offline default with
different seeds put every category both contain on the same side, the rule's, whatever each run's own
object counts say; data/split/categories.json names the rule, the reference and the cut."""

from __future__ import annotations

import json
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from domain.catalog import catalog_sides
from pipeline.cli import main

pytestmark = pytest.mark.slow
STAGES = ("scenes", "dedup", "render", "ground", "grasp", "filter", "split")


def _run(root: Path, seed: int) -> Path:
    """The default params but for the seed, 40 scenes and chunks of 8, scenes..split."""
    root.mkdir(parents=True, exist_ok=True)
    params = root / "params.yaml"
    params.write_text(f"seed: {seed}\nchunk_size: 8\nscenes:\n  num_scenes: 40\n")
    for stage in STAGES:
        assert main(["--params", str(params), "run", stage, "--data", str(root / "data"), "--no-progress"]) == 0, stage
    return root / "data" / "split"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    return [_run(tmp_path_factory.mktemp(f"seed{seed}"), seed) for seed in (3, 1234)]


def _table(split_dir: Path) -> dict:
    return json.loads((split_dir / "categories.json").read_text())


def _object_sides(split_dir: Path) -> list[tuple[str, str]]:
    return [(o["category"], o["category_split"]) for p in sorted(split_dir.glob("chunk-*[0-9].parquet"))
            for row in pq.read_table(p, columns=["objects"]).column("objects").to_pylist() for o in row
            if o["category"] is not None]


def test_two_seeds_put_every_shared_category_on_the_same_side(runs):
    a, b = (_table(d) for d in runs)
    seen_a = {c["category"]: c["side"] for c in a["categories"] if c["objects"]}
    seen_b = {c["category"]: c["side"] for c in b["categories"] if c["objects"]}
    shared = seen_a.keys() & seen_b.keys()
    assert len(shared) >= 30  # about 140 objects a run over 172 categories
    assert {c: seen_a[c] for c in shared} == {c: seen_b[c] for c in shared}
    # and every side, of every listed category and of every object row, is the rule's
    rule = catalog_sides(0.7)
    for table, split_dir in zip((a, b), runs):
        assert all(c["side"] == rule.side(c["category"]) for c in table["categories"])
        rows = _object_sides(split_dir)
        assert rows and all(side == rule.side(cat) for cat, side in rows)
    # the new side of the run with seed 3 holds flashlight-like tools only, never a knife or an apple
    assert seen_a.get("knife", "base") == "base" and seen_a.get("flashlight", "new") == "new"
    # the paper's rule on each run's own counts would have moved categories: the runs' rankings disagree
    run_a = {c["category"]: c["run_side"] for c in a["categories"] if c["objects"]}
    run_b = {c["category"]: c["run_side"] for c in b["categories"] if c["objects"]}
    assert any(run_a[c] != run_b[c] for c in shared)
    assert a["run_frequency"]["disagree"] == sum(run_a[c] != seen_a[c] for c in seen_a) > 0


def test_categories_json_names_the_rule_the_reference_and_the_cut(runs):
    t = _table(runs[0])
    assert t["reference"] == "LVIS v1 train image counts" and t["base_fraction"] == 0.7
    assert t["rule"].startswith("order every LVIS v1 category by LVIS v1 train image count")
    assert t["cut"] == {"category_id": 418, "category": "eggbeater", "image_count": 39}
    assert t["catalog_categories"] == {"base": 120, "new": 52}
    assert t["image_rule"].startswith("an image is base iff all its objects are of base categories")
    cats = {c["category"]: c for c in t["categories"]}
    catalog = [c for c in t["categories"] if c["catalog"]]
    assert len(catalog) == 172 and sum(c["side"] == "new" for c in catalog) == 52  # unseen ones listed too
    assert cats["flashlight"]["image_count"] == 37 and cats["flashlight"]["side"] == "new"
    assert sum(c["objects"] for c in t["categories"]) == len(_object_sides(runs[0]))
    ranks = [c["lvis_rank"] for c in t["categories"]]
    assert ranks == sorted(ranks)
