"""What the grasp evaluation states about its own limits: intervals, the ceiling, the labeller, the net's
training categories and the new-category figure, per-category figures only where there are objects.

Hand-made rows (a few bars on a 96 x 96 image), no pipeline run: fast."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domain.images import encode_png
from domain.masks import bbox_xyxy, encode_mask
from stages.filter import FilterConfig
from stages.grasp.antipodal import AntipodalParams


# --- intervals -----------------------------------------------------------------------------------

def test_wilson_interval_matches_hand_computed_values():
    from stages.grasp.intervals import wilson_interval

    # 8 of 10: p = 0.8, z^2/n = 0.3841459; centre = (0.8 + 0.1920730) / 1.3841459 = 0.7167401,
    # half = 1.959964 / 1.3841459 * sqrt(0.016 + 0.0096036) = 1.4160094 * 0.1600113 = 0.2265775
    # (the published Wilson interval of 8/10: 0.4902 to 0.9433)
    lo, hi = wilson_interval(8, 10)
    assert lo == pytest.approx(0.4901626, abs=2e-6) and hi == pytest.approx(0.9433176, abs=2e-6)
    # 0 of 10: centre = half = 0.1920730 / 1.3841459 = 0.1387664 -> [0, 0.2775328]; 10 of 10 mirrors it
    assert wilson_interval(0, 10) == pytest.approx((0.0, 0.2775328), abs=2e-6)
    assert wilson_interval(10, 10) == pytest.approx((0.7224672, 1.0), abs=2e-6)
    # the figure: 195 of 251 (0.777) spans [0.7214, 0.8240]; 0.85 is outside it
    lo, hi = wilson_interval(195, 251)
    assert lo == pytest.approx(0.72143, abs=5e-5) and hi == pytest.approx(0.82400, abs=5e-5)
    assert wilson_interval(0, 0) is None
    with pytest.raises(ValueError):
        wilson_interval(11, 10)


def test_harmonic_interval_propagates_both_sides_by_hand():
    from stages.grasp.intervals import harmonic_interval

    # a = 80/100, b = 60/100: H = 0.96 / 1.4 = 0.685714; slopes 2 b^2/(a+b)^2 = 0.367347, 2 a^2/(a+b)^2 = 0.653061.
    # Wilson (z^2/n = 0.0384146): a: centre 0.8192073 / 1.0384146 = 0.788902, half 1.887457 * sqrt(0.0016 +
    # 0.0000960) = 0.077731 -> [0.711171, 0.866633]; b: centre 0.596301, half 1.887457 * sqrt(0.0024 + 0.0000960)
    # = 0.094298 -> [0.502003, 0.690599].
    # lower = H - hypot(0.367347 * 0.088829, 0.653061 * 0.097997) = 0.685714 - 0.071837 = 0.613877
    # upper = H + hypot(0.367347 * 0.066633, 0.653061 * 0.090599) = 0.685714 + 0.064030 = 0.749744
    lo, hi = harmonic_interval(80, 100, 60, 100)
    assert lo == pytest.approx(0.613877, abs=5e-6) and hi == pytest.approx(0.749744, abs=5e-6)
    # both perfect: H = 1, slopes 1/2 each, Wilson lower 0.7224672 -> 1 - 0.5 * 0.2775328 * sqrt(2) = 0.803756
    lo, hi = harmonic_interval(10, 10, 10, 10)
    assert lo == pytest.approx(0.803756, abs=2e-6) and hi == 1.0
    # both zero: no slope; [0, H(0.2775328, 0.2775328)] = [0, 0.2775328]
    assert harmonic_interval(0, 10, 0, 10) == pytest.approx((0.0, 0.2775328), abs=2e-6)
    # 0 of 5 and 3 of 4: H = 0, the slope in a is 2, so H + 2 * 0.434482 = 0.869 would overshoot what H can
    # reach inside the intervals: Wilson 0/5 upper = 2 * 0.384146 / 1.768292 = 0.434482, 3/4 upper =
    # 0.627529 + 0.326888 = 0.954417, H(0.434482, 0.954417) = 0.829354 / 1.388899 = 0.597131
    assert harmonic_interval(0, 5, 3, 4) == pytest.approx((0.0, 0.597131), abs=2e-6)
    assert harmonic_interval(3, 4, 0, 0) is None


# --- hand-made rows --------------------------------------------------------------------------------

def _obj(index, name, category, side, mask):
    return {"object_index": index, "name": name, "category": category, "category_split": side,
            "mask": encode_mask(mask), "bbox": bbox_xyxy(mask), "parts": [{"part_index": 0, "mask": encode_mask(mask)}]}


def _bar(rows, cols, size=96):
    m = np.zeros((size, size), bool)
    m[rows[0]:rows[1], cols[0]:cols[1]] = True
    return m


def _row(sid, objects, size=96):
    return {"id": sid, "split": "base", "image": {"bytes": encode_png(np.full((size, size, 3), 128, np.uint8))},
            "depth": None, "objects": objects}


def _bars(n):
    """n rows, each one long thin bar (base side) and one short thick block (new side), placed by the row's
    number so that no two rows are alike."""
    out = []
    for k in range(n):
        y = 10 + 5 * k
        out.append(_row(f"r{k}", [_obj(0, "knife", "knife", "base", _bar((y, y + 6), (8, 88))),
                                  _obj(1, "mug", "mug", "new", _bar((70, 84), (20 + 3 * k, 44 + 3 * k)))]))
    return out


def test_a_ceiling_drawn_like_the_teacher_scores_one_and_an_independent_one_less():
    from stages.grasp.eval_methods import CEILING_STREAM, LabelDraw
    from stages.grasp.evaluation import evaluate
    from stages.grasp.teacher import TEACHER_STREAM

    rows = _bars(6)
    methods = {"same": LabelDraw(TEACHER_STREAM), "ceiling": LabelDraw(CEILING_STREAM)}
    res = evaluate(rows, methods, 5, AntipodalParams(), FilterConfig(), (16, 6), min_category_objects=1)
    for d, r in res["by_teacher"].items():
        counts, same, ceiling = r["objects"], r["methods"]["same"], r["methods"]["ceiling"]
        assert counts["base"] == counts["new"] == 6, (d, counts)  # every object has teacher grasps
        # seeded like the teacher, the draw IS the teacher: its best grasp is one of the teacher's grasps
        assert same["base"] == same["new"] == same["H"] == 1.0 and same["no_grasp"] == 0
        assert ceiling["H_ci"][0] <= ceiling["H"] <= ceiling["H_ci"][1]
    # Independent: on a bar 6 px thick (w = 6 * 1.2 + 2 = 9.2, h = 4.6) two grasps across it d px apart
    # along it have IoU (h - d) / (h + d), > 0.25 only for d < 0.6 h = 2.76 px. At 6 candidates a part
    # the 80-px bars' candidates lie about 10 px apart (one in each sixth of the middle 76%), so the
    # second draw's best grasp (the one nearest the centre) mostly falls between two of the first's.
    # At 16 a part they are 3.75 px apart and it mostly lands on one.
    by = {d: r["methods"]["ceiling"]["base"] for d, r in res["by_teacher"].items()}
    assert by["6"] < 0.5 < by["16"], by


def test_best_label_takes_the_highest_torque_and_the_first_on_a_tie():
    from stages.grasp.eval_methods import best_label
    from stages.grasp.teacher import TargetObject, TargetPart

    m = np.zeros((4, 4), bool)
    g = np.arange(20, dtype=float).reshape(4, 5)
    obj = TargetObject(0, "x", "x", "base", m, (0, 0, 4, 4), [
        TargetPart(0, m, g[:2], np.array([0.1, 0.3])),
        TargetPart(1, m, np.zeros((0, 5)), np.zeros(0)),
        TargetPart(2, m, g[2:], np.array([0.3, 0.2]))])
    assert np.array_equal(best_label(obj), g[1])  # 0.3 on part 0 comes before 0.3 on part 2
    obj.parts[0].torque = np.array([0.1, 0.25])
    assert np.array_equal(best_label(obj), g[2])
    assert best_label(TargetObject(0, "x", "x", "base", m, (0, 0, 4, 4), [TargetPart(0, m, np.zeros((0, 5)))])) is None


def test_the_labeller_skips_the_centre_grasps_a_neighbour_blocks_and_takes_the_nearest_clean_one():
    """A horizontal bar (rows 44-51, columns 18-77) with a block just above its middle (rows 36-41,
    columns 40-56). No angle jitter: every candidate closes along y at x = cx, w = 8 * 1.2 + 2 = 11.6,
    h = 5.8, so the upper jaw covers rows 37.7-41.7 and columns cx +- 2.9. It lands on the block when
    cx + 2.9 > 39.5 and cx - 2.9 < 56.5 (more than the 5% slack: cx in about (36.9, 59.1)); T~ = 2 / R
    with R = |cx - 47.5| (the bar's centroid column), so the labeller's grasp is the candidate nearest
    column 47.5 outside that range."""
    from pipeline.ids import rng_for
    from stages.grasp.antipodal import propose
    from stages.grasp.eval_methods import GRASP_STREAM, LabelDraw, draw_labels

    bar, block = _bar((44, 52), (18, 78)), _bar((36, 42), (40, 57))
    row = _row("blocked", [_obj(0, "knife", "knife", "base", bar), _obj(1, "box", "box", "base", block)])
    params = AntipodalParams(angle_jitter=0.0)
    labels = draw_labels(LabelDraw(GRASP_STREAM, params), row, 9, AntipodalParams(), FilterConfig())
    candidates, _ = propose(bar, params, rng_for(9, "blocked", GRASP_STREAM, 0, 0))
    cx = candidates[:, 0]
    assert len(cx) == 6 and np.all(np.abs(cx - 36.9) > 0.5) and np.all(np.abs(cx - 59.1) > 0.5)  # none borderline
    clean = cx[(cx < 36.9) | (cx > 59.1)]
    assert 0 < len(clean) < 6  # the block takes some, not all
    expected = clean[np.argmin(np.abs(clean - 47.5))]
    g = labels[0]
    assert g[0] == pytest.approx(expected) and g[1] == pytest.approx(47.5)
    assert g[2] == pytest.approx(11.6) and g[3] == pytest.approx(5.8) and abs(g[4]) == pytest.approx(90.0)
    # without the block the centre grasp wins
    alone = draw_labels(LabelDraw(GRASP_STREAM, params), _row("blocked", [row["objects"][0]]), 9, AntipodalParams(),
                        FilterConfig())
    assert alone[0][0] == pytest.approx(cx[np.argmin(np.abs(cx - 47.5))])


# --- training categories and the new figure ---------------------------------------------------------

def _tallies():
    from stages.grasp.evaluation import Tallies, Tally

    t = Tallies.empty([16], ["net", "min_area_rect"])
    for name in ("net", "min_area_rect"):
        m = t.methods[16][name]
        m["categories"] = {("knife", "base"): Tally(3, 4), ("mug", "new"): Tally(1, 2), ("cup", "new"): Tally(2, 3)}
        m["base"], m["new"], m["scene"] = Tally(3, 4), Tally(3, 5), Tally(2, 3)
    return t


def test_new_leaves_out_the_categories_the_net_trained_on_and_says_so():
    from stages.grasp.evaluation import leak_warnings, summarize

    res = summarize(_tallies(), {"net": frozenset({"knife", "mug"})}, min_category_objects=1)
    net, base_line = res["methods"]["net"], res["methods"]["min_area_rect"]
    assert net["new"] == pytest.approx(2 / 3) and net["new_objects"] == 3  # cup only
    assert net["H"] == pytest.approx(2 * 0.75 * (2 / 3) / (0.75 + 2 / 3))
    assert net["train_categories"]["leaked_categories"] == ["mug"] and net["train_categories"]["leaked_objects"] == 2
    assert net["train_categories"]["new_with_leaked"] == pytest.approx(0.6)
    assert base_line["new"] == pytest.approx(0.6) and "train_categories" not in base_line  # baselines trained on nothing
    assert res["leaked_categories"] == {"net": {"categories": ["mug"], "objects": 2}}
    (line,) = leak_warnings(res)
    assert line.startswith("WARNING: net trained on 1 of the new side's categories here (2 objects: mug)")

    clean = summarize(_tallies(), {"net": frozenset({"knife"})}, min_category_objects=1)
    assert clean["leaked_categories"] == {} and leak_warnings(clean) == []
    assert clean["methods"]["net"]["new"] == pytest.approx(0.6)

    unknown = summarize(_tallies(), {"net": None}, min_category_objects=1)
    assert unknown["unchecked_nets"] == ["net"] and unknown["methods"]["net"]["new"] == pytest.approx(0.6)
    assert "cannot be checked" in leak_warnings(unknown)[0]


def test_per_category_figures_only_from_the_minimum_and_the_rest_counted():
    from stages.grasp.evaluation import summarize

    res = summarize(_tallies(), {}, min_category_objects=3)
    m = res["methods"]["net"]
    assert set(m["by_category"]) == {"knife", "cup"}
    assert m["by_category"]["cup"]["ci"] == pytest.approx([0.2077, 0.9385], abs=1e-4)  # Wilson 2 of 3
    assert m["categories_left_out"] == {"base": {"categories": 0, "objects": 0}, "new": {"categories": 1, "objects": 2}}
    assert m["base_ci"] == pytest.approx([0.3006, 0.9544], abs=1e-4)  # Wilson 3 of 4


def test_the_evaluation_decodes_a_net_with_the_grasp_stages_jaw_rule(tmp_path):
    import torch

    from graspnet.netspec import NetSpec
    from graspnet.train import save_weights
    from stages.grasp import GraspConfig, NetParams
    from stages.grasp.eval_methods import load_methods
    from stages.grasp.teacher import scene_targets

    spec = NetSpec(channel_size=4, input_size=32, width_scale=16.0)
    torch.manual_seed(0)
    path = tmp_path / "tiny.safetensors"
    save_weights(spec.build(), spec, path)
    scene = scene_targets(_bars(1)[0], 1, AntipodalParams(), FilterConfig())
    for ratio, lo, hi in ((0.5, 4.0, 40.0), (0.1, 1.0, 2.0)):
        config = GraspConfig(net=NetParams(jaw_ratio=ratio, min_jaw=lo, max_jaw=hi))
        methods = load_methods([path], config, 1, baselines=False, filter_config=FilterConfig())
        assert list(methods) == ["tiny", "tiny+filter"]
        for g, _ in methods["tiny"](scene):
            assert g[3] == pytest.approx(min(max(ratio * g[2], lo), hi))
    assert lo <= g[3] <= hi <= 2.0  # the second rule, not the default one


class _Proposals:
    """A predictor stand-in: for each target, the grasps (cx, cy, w, quality) given for the object whose
    mask (by its area) the target is, each closing along y (theta 90, h = w / 2)."""

    def __init__(self, by_area):
        self.by_area, self.asked = by_area, []

    def predict(self, image, depth, targets, k):
        self.asked.append(k)
        out = []
        for t in targets:
            proposals = self.by_area[int(t.mask.sum())]
            rects = np.array([[cx, cy, w, w / 2, 90.0] for cx, cy, w, _ in proposals], np.float64).reshape(-1, 5)
            out.append((rects, np.array([q for *_, q in proposals], np.float64)))
        return out


def test_the_net_as_the_pipeline_labels_offers_its_best_torque_clean_grasp_not_its_most_confident():
    """The bar and block of the labeller test above: T~ = 2 / |cx - 47.5| for a grasp closing along y at
    column cx (w 11.6), and the jaws land on the block for cx in about (36.9, 59.1). The net's most
    confident grasp (cx 47.5) is blocked; of the clean ones the filter offers the one nearest column 47.5
    (cx 33, T~ 2 / 14.5), not the net's next most confident (cx 30). The block's one grasp (across its 6
    rows at row 38.5, w 9.2) puts its lower jaw on the bar (rows 43.1-47.1), so the block gets none."""
    from stages.grasp.eval_methods import net_labeller_method
    from stages.grasp.teacher import scene_targets

    bar, block = _bar((44, 52), (18, 78)), _bar((36, 42), (40, 57))
    row = _row("blocked", [_obj(0, "knife", "knife", "base", bar), _obj(1, "box", "box", "new", block)])
    scene = scene_targets(row, 9, AntipodalParams(), FilterConfig())
    across = [(cx, 47.5, 11.6, q) for cx, q in ((47.5, 0.9), (30.0, 0.8), (70.0, 0.7), (33.0, 0.5))]
    net = _Proposals({int(bar.sum()): across, int(block.sum()): [(45.0, 38.5, 9.2, 0.6)]})
    (g, confidence), (none, no_confidence) = net_labeller_method(net, 6, FilterConfig())(scene)
    assert net.asked == [6]  # the grasp stage's peaks a part
    assert g[0] == pytest.approx(33.0) and confidence == pytest.approx(0.5)
    assert none is None and no_confidence is None
    # the filter sees every object of the row: with the knife alone the most confident grasp is clean
    alone = scene_targets(_row("blocked", [row["objects"][0]]), 9, AntipodalParams(), FilterConfig())
    (g, confidence), = net_labeller_method(net, 6, FilterConfig())(alone)
    assert g[0] == pytest.approx(47.5) and confidence == pytest.approx(0.9)
