"""bench/bench_dedup_graph.py's analysis of a scored graph, on a graph small enough to work out by hand."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))

import bench_dedup_graph as bg  # noqa: E402

from stages.dedup import DedupConfig  # noqa: E402


def test_a_gate_that_cuts_a_duplicate_pair_loses_its_drop():
    # scenes 1 and 2 duplicate 0 (F1 0.9), overlapping it 0.7 and 0.5; 3 is near neither 0 (0.5, overlap
    # 0.52) nor 2 (0.6). Keep-first over all pairs drops 1 and 2 against 0, and 3 is kept with 0 its nearest
    # (2 is gone). A 0.55 gate keeps (1, 0) only: 2 is kept, recall 1/2, precision 1, and no kept scene has
    # a nearest; the highest F1 it cut is 0.9, the lowest overlap of a pair above the threshold that it
    # kept 0.7. One cluster (4 scenes), so step 3 encodes the scenes in a pair: all 4, then 2. The pooled
    # embeddings are orthogonal (cosine 0), so a pair's joint value is its overlap: a joint gate of 0.75
    # on top of the 0.55 one cuts (1, 0) too, and nothing is scored or dropped.
    graph = {"q": np.array([1, 2, 3, 3]), "c": np.array([0, 0, 0, 2]), "f1": np.array([0.9, 0.9, 0.5, 0.6]),
             "ov": np.array([0.7, 0.5, 0.52, 0.4], np.float32),
             "pooled": np.eye(4, 8, dtype=np.float32)}
    assert bg.drops(4, graph["q"], graph["c"], graph["f1"], 0.85) == ({1: 0, 2: 0}, 1)
    lines = bg.analyse(graph, [4], [0.55], DedupConfig(), [0.75])
    assert lines[0].split() == ["scenes", "overlap", "joint", "pairs/scene", "in", "pair", "E", "dropped", "recall",
                                "precision", "max", "F1", "cut", "min", "dup", "ov", "min", "dup", "joint", "nearest"]
    ungated, gated, joint = (line.split() for line in lines[1:])
    assert ungated == ["4", "0.00", "0.00", "1.00", "1.000", "1.000", "2", "1.00000", "1.00000", "nan", "0.500",
                       "0.500", "1"]
    assert gated == ["4", "0.55", "0.00", "0.25", "0.500", "0.500", "1", "0.50000", "1.00000", "0.900", "0.700",
                     "0.700", "0"]
    assert joint == ["4", "0.55", "0.75", "0.00", "0.000", "0.000", "0", "0.00000", "1.00000", "0.900", "nan",
                     "nan", "0"]


def test_step3_encodings_count_a_scene_once_a_group():
    # clusters 0 0 0 1 1 1; pairs (1, 0), (2, 0) inside the first, (4, 3), (5, 3) inside the second and
    # (3, 2) across. The label rounds move nobody (2 sees 0, 0 and 1; 3 sees 1, 1, 1 and 0), and a pair
    # goes to its query's group: group 0 encodes 0, 1, 2 and group 1 encodes 3, 4, 5 and 2 again: 7
    q, c = np.array([1, 2, 3, 4, 5]), np.array([0, 0, 2, 3, 3])
    assert bg.step3_encodings(q, c, np.array([0, 0, 0, 1, 1, 1])) == 7
    assert bg.step3_encodings(q, c, np.zeros(6, np.int64)) == 6  # one group: each scene once
    assert bg.step3_encodings(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(4, np.int64)) == 0


def test_a_graph_without_measured_overlaps_is_refused():
    graph = {"q": np.array([1]), "c": np.array([0]), "f1": np.array([0.9]), "ov": np.array([np.nan], np.float32),
             "pooled": np.eye(2, 4, dtype=np.float32)}
    with pytest.raises(SystemExit, match="word overlap"):
        bg.analyse(graph, [2], [0.5], DedupConfig())
