import json

import pyarrow as pa

import schemas

from stages.shard import ShardConfig, build_sample


def test_instructions_follow_their_objects_and_parts():
    rle = {"size": [4, 4], "counts": "04"}
    scene = {
        "id": "s", "index": 0, "description": "d", "surface": "a table", "backend": "template", "model": None, "prompt": None,
        "nearest_id": None, "nearest_score": None,
        "objects": [
            {"name": "knife", "phrase": "steel knife", "attributes": [], "material": "steel", "color": None,
             "parts": ["handle", "blade"]},
            {"name": "fork", "phrase": "fork", "attributes": [], "material": "steel", "color": None, "parts": ["handle"]},
        ],
        "instructions": [
            {"text": "Give me the steel knife.", "level": "object", "object_index": 0, "part": "handle"},
            {"text": "Hold the knife by the blade.", "level": "part", "object_index": 0, "part": "blade"},
            {"text": "Hand me the fork.", "level": "object", "object_index": 1, "part": "handle"},
        ],
    }
    ground = {"backend": "renderer", "model": None, "objects": [
        {"object_index": 0, "mask": rle, "bbox": [0, 0, 1, 1], "area": 1,
         "parts": [{"part_index": 0, "name": "handle", "mask": rle, "bbox": [0, 0, 1, 1], "area": 1}]}]}
    split = {"split": "base", "objects": [
        {"object_index": 0, "category_id": 615, "category": "knife", "category_split": "base"}]}
    grasps = [{"object_index": 0, "part_index": 0, "torque": 1.0}, {"object_index": 1, "part_index": 0, "torque": 2.0}]
    row, dropped = build_sample(scene, {"image": {}, "width": 4, "height": 4, "backend": "p", "model": None}, ground,
                                {"grasps": grasps}, split, seed=1, version="v")
    assert [i["text"] for i in row["instructions"]] == ["Give me the steel knife."]
    assert row["instructions"][0]["part_index"] == 0
    assert [(item, reason) for item, reason, _ in dropped] == [("obj0/part1", "instruction_dropped"),
                                                              ("obj1", "instruction_dropped")]
    assert [g["object_index"] for g in row["grasps"]] == [0]
    assert [o["category"] for o in row["objects"]] == ["knife"]
    # nothing left to ship: no row
    row, _ = build_sample({**scene, "instructions": scene["instructions"][2:]}, {"image": {}, "width": 4, "height": 4,
                          "backend": "p", "model": None}, ground, {"grasps": grasps}, split, seed=1, version="v")
    assert row is None


def test_config_ranges():
    import pytest

    with pytest.raises(ValueError, match="max_rows"):
        ShardConfig(max_rows=0)


def test_the_file_plan_by_hand():
    from stages.shard import layout

    def rows(*items):  # (id, split, bytes)
        return [{"id": i, "split": s, "bytes": b} for i, s, b in items]

    index = [(0, rows(("a", "base", 400), ("b", "new", 100), ("c", "base", 500))),
             (1, rows(("d", "base", 200), ("e", "base", 2000), ("f", "new", 100))),
             (2, rows(("g", "base", 10), ("h", "new", 100), ("i", "new", 100)))]
    files = layout(index, ShardConfig(max_rows=2, max_bytes=1000))
    # base: a+c (900 B, 2 rows: full), then d (e would pass 1000 B), then e alone (over max_bytes itself), then g
    assert files["base"] == [[(0, ["a", "c"])], [(1, ["d"])], [(1, ["e"])], [(2, ["g"])]]
    # new: two rows a file, ids in order across chunks
    assert files["new"] == [[(0, ["b"]), (1, ["f"])], [(2, ["h", "i"])]]
    assert layout([], ShardConfig()) == {"base": [], "new": []}


def test_a_rerun_after_a_kill_rewrites_only_the_unfinished_files(tmp_path):
    """Shard files are whole-file tasks with records: a run killed after some files were written keeps them;
    the rerun writes the rest (and the card and record, last) and ends with the bytes of a full run."""
    import json

    from pipeline.cli import main

    params = tmp_path / "params.yaml"
    params.write_text("seed: 2\nchunk_size: 3\nscenes: {num_scenes: 9}\nrender: {width: 96, height: 96}\n"
                      f"shard: {{out_dir: {tmp_path / 'shards'}, max_rows: 2}}\ngrasp: {{backend: antipodal}}\n")
    for stage in ("scenes", "dedup", "render", "ground", "grasp", "filter", "split", "shard"):
        assert main(["--params", str(params), "run", stage, "--data", str(tmp_path / "data"), "--no-progress"]) == 0
    files = sorted((tmp_path / "shards" / "data").glob("*.parquet"))
    assert len(files) >= 3
    full = {p.name: p.read_bytes() for p in files} | {"README.md": (tmp_path / "shards" / "README.md").read_bytes()}
    # the state a kill leaves after the first file: no card, no outputs record, the other files missing
    (tmp_path / "data" / "shard" / "outputs.json").unlink()
    (tmp_path / "shards" / "README.md").unlink()
    for p in files[1:]:
        p.unlink()
    kept = files[0].stat().st_mtime_ns
    assert main(["--params", str(params), "run", "shard", "--data", str(tmp_path / "data"), "--no-progress"]) == 0
    assert files[0].stat().st_mtime_ns == kept  # finished before the kill: not written again
    again = {p.name: p.read_bytes() for p in sorted((tmp_path / "shards" / "data").glob("*.parquet"))}
    assert again | {"README.md": (tmp_path / "shards" / "README.md").read_bytes()} == full
    record = json.loads((tmp_path / "data" / "shard" / "outputs.json").read_text())
    assert set(record["files"]) == {f"data/{n}" for n in again} | {"README.md"}


def test_the_committed_features_are_what_datasets_derives_from_the_schema():
    """schemas/shard_features.json spares the plan the import of datasets: it must say what datasets says
    (python -m stages.shard --features refreshes it after a schema change)."""
    import datasets

    from stages import shard as shard_mod

    cached = json.loads(shard_mod.FEATURES_FILE.read_text())
    assert cached["schema"] == shard_mod.schema_digest(), "stale: run python -m stages.shard --features"
    expected = datasets.Features.from_arrow_schema(schemas.SHARD)
    expected["image"], expected["depth"] = datasets.Image(), datasets.Image()
    assert cached["features"] == expected.to_dict()
    assert datasets.Features.from_dict(cached["features"])["depth"] == datasets.Image()


def test_features_made_from_another_schema_are_derived_again(tmp_path, monkeypatch):
    from stages import shard as shard_mod

    good = shard_mod.hf_metadata()
    stale = tmp_path / "features.json"
    stale.write_text(json.dumps({"schema": "0" * 16, "features": {"id": {"_type": "Value", "dtype": "int8"}}}))
    monkeypatch.setattr(shard_mod, "FEATURES_FILE", stale)
    assert shard_mod.hf_metadata() == good
    other = pa.schema([("id", pa.int8())])
    assert shard_mod.schema_digest(other) != shard_mod.schema_digest()


def _split_table():
    """A made-up categories.json: knife base, whisk new, cup base with no objects in the run, mug base and
    outside the catalog (an LLM's free-text object)."""
    return {"rule": "the rule", "reference": "LVIS v1 train image counts", "base_fraction": 0.5,
            "cut": {"category_id": 2, "category": "cup", "image_count": 60},
            "catalog_categories": {"base": 2, "new": 1}, "lvis_categories": {"base": 3, "new": 2},
            "image_rule": "an image is base iff all its objects are of base categories",
            "run_frequency": {"note": "", "categories": 3, "disagree": 2, "disagreeing": ["mug", "knife"]},
            "categories": [
                {"category": "mug", "side": "base", "objects": 1, "catalog": False},
                {"category": "knife", "side": "base", "objects": 4, "catalog": True},
                {"category": "cup", "side": "base", "objects": 0, "catalog": True},
                {"category": "whisk", "side": "new", "objects": 2, "catalog": True}]}


def test_split_metadata_and_card_name_the_rule_reference_cut_and_sides(tmp_path):
    from stages.shard import split_metadata, write_card

    meta = split_metadata(_split_table())
    info = json.loads(meta[schemas.SPLIT_KEY])
    assert info == {"rule": "the rule", "reference": "LVIS v1 train image counts", "base_fraction": 0.5,
                    "cut": {"category_id": 2, "category": "cup", "image_count": 60},
                    "catalog_categories": {"base": 2, "new": 1}, "lvis_categories": {"base": 3, "new": 2},
                    "image_rule": "an image is base iff all its objects are of base categories",
                    "sides": {"base": ["mug", "knife", "cup"], "new": ["whisk"]}}
    assert split_metadata(_split_table()) == meta  # the same bytes
    write_card(tmp_path / "README.md", {"base": 3, "new": 1}, ["data/base-00000-of-00001.parquet"], ShardConfig(),
               1, _split_table(), ["template"])
    card = (tmp_path / "README.md").read_text()
    assert "The rule: the rule. The reference: LVIS v1 train image counts" in card
    assert "2 of the catalog's 3 categories are base and 1 new; the cut is `cup` (60 train images)" in card
    assert "`graspgen.split`" in card
    assert "2 of the 3 categories with objects here would be on the other side" in card
    assert "| base (2) | mug: 1, knife: 4 |" in card and "| new (1) | whisk: 2 |" in card  # cup: no objects


def test_every_shard_carries_the_split_rule_of_its_run(tmp_path):
    """A tiny run: every shard file's graspgen.split is the split stage's, the shipped rows' sides are the rule's,
    and the card names the rule, reference and cut of the shipped catalog (120 of 172 base, cut eggbeater)."""
    import pyarrow.parquet as pq

    from dataset.shards import shard_files, split_info
    from domain.catalog import catalog_sides
    from pipeline.cli import main

    params = tmp_path / "params.yaml"
    params.write_text("seed: 4\nchunk_size: 4\nscenes: {num_scenes: 8}\nrender: {width: 96, height: 96}\n"
                      f"shard: {{out_dir: {tmp_path / 'shards'}, max_rows: 3}}\ngrasp: {{backend: antipodal}}\n")
    for stage in ("scenes", "dedup", "render", "ground", "grasp", "filter", "split", "shard"):
        assert main(["--params", str(params), "run", stage, "--data", str(tmp_path / "data"), "--no-progress"]) == 0
    files = shard_files(tmp_path / "shards")
    assert len(files) >= 2
    infos = [split_info(f) for f in files]
    assert all(i == infos[0] for i in infos)
    info = infos[0]
    assert info["reference"] == "LVIS v1 train image counts" and info["base_fraction"] == 0.7
    assert info["cut"] == {"category_id": 418, "category": "eggbeater", "image_count": 39}
    assert info["catalog_categories"] == {"base": 120, "new": 52}
    assert len(info["sides"]["base"]) + len(info["sides"]["new"]) >= 172
    rule = catalog_sides(0.7)
    sides = {c: s for s, names in info["sides"].items() for c in names}
    for f in files:
        for row in pq.read_table(f, columns=["split", "objects"]).to_pylist():
            assert all(o["category_split"] == rule.side(o["category"]) == sides[o["category"]] for o in row["objects"])
            assert row["split"] == ("new" if any(o["category_split"] == "new" for o in row["objects"]) else "base")
    card = (tmp_path / "shards" / "README.md").read_text()
    assert "The reference: LVIS v1 train image counts" in card
    assert "120 of the catalog's 172 categories are base and 52 new; the cut is `eggbeater` (39 train images)" in card
