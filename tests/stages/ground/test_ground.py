import numpy as np

from domain.masks import decode_mask
from stages.ground import GroundConfig, Segment, ground_objects


def test_small_objects_and_parts_are_dropped_with_reasons():
    h = w = 40
    obj0 = np.zeros((h, w), bool)
    obj0[0:10, 0:10] = True  # 100 px
    handle, head = obj0.copy(), np.zeros((h, w), bool)
    handle[8:10, 0:10] = False  # 80 px
    head[8:10, 0:10] = True  # 20 px < 24
    obj1 = np.zeros((h, w), bool)
    obj1[20:25, 20:26] = True  # 30 px < 64
    scene = {"objects": [{"name": "hammer", "parts": ["handle", "head"]}, {"name": "key", "parts": ["bow"]}]}
    segs = [Segment(0, obj0, 1.0, [handle, head], [1.0, 1.0]), Segment(1, obj1, 1.0, [obj1], [1.0])]
    records, dropped = ground_objects(scene, segs, GroundConfig())
    assert [r["object_index"] for r in records] == [0]
    r = records[0]
    assert r["area"] == 100 and r["bbox"] == [0.0, 0.0, 10.0, 10.0]
    assert [(p["part_index"], p["name"], p["area"]) for p in r["parts"]] == [(0, "handle", 80)]
    assert (decode_mask(r["parts"][0]["mask"]) == handle).all()
    assert [(i, reason) for i, reason, _ in dropped] == [("obj0/part1", "part_too_small"), ("obj1", "object_too_small")]
    assert "20 px < 24" in dropped[0][2]


def test_part_masks_are_clipped_to_their_object():
    obj = np.zeros((20, 20), bool)
    obj[0:10, 0:10] = True
    part = np.zeros((20, 20), bool)
    part[5:15, 5:15] = True  # sticks out of the object
    records, _ = ground_objects({"objects": [{"name": "x", "parts": ["p"]}]}, [Segment(0, obj, 0.9, [part], [0.8])],
                                GroundConfig(min_object_area=1, min_part_area=1))
    assert records[0]["parts"][0]["area"] == 25
    assert records[0]["score"] == np.float32(0.9)
