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
