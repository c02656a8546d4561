"""dedup: keep-first near-duplicates by BERTScore F1 over retrieved candidates, and the stage.

Most tests use bag-of-words encodings built by hand (each word a one-hot token, uniform weights), whose
BERTScore F1 can be worked out on paper: P = share of the scene's words found in the other, R = the
other way round, F1 = 2PR / (P + R). The ``slow`` ones load the packaged MiniLM.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

import stages.dedup as dd
from stages.dedup import DedupConfig, Encoded, bertscore_f1, find_duplicates, keep_first_texts

WORDS = [f"w{i}" for i in range(40)]


def bow(texts: list[str]) -> Encoded:
    """Bag-of-words encodings: token = one-hot of its word, weights 1/L, pooled = normalised word counts."""
    dim = len(WORDS)
    rows = [[WORDS.index(w) for w in t.split()] for t in texts]
    tokens = np.concatenate([np.eye(dim, dtype=np.float32)[r] for r in rows])
    weights = np.concatenate([np.full(len(r), 1 / len(r), np.float32) for r in rows])
    pooled = np.stack([np.bincount(r, minlength=dim) for r in rows]).astype(np.float32)
    pooled /= np.linalg.norm(pooled, axis=1, keepdims=True)
    offsets = np.concatenate([[0], np.cumsum([len(r) for r in rows])]).astype(np.int64)
    return Encoded(tokens, weights, offsets, pooled, np.concatenate(rows).astype(np.int64))


def words(*idx: int) -> str:
    return " ".join(WORDS[i] for i in idx)


class Bow:
    """A stand-in for the encoder: bag-of-words encodings (:func:`bow`), no baseline."""

    baseline = None
    dim = len(WORDS)
    special_ids = ()

    def encode(self, texts):
        return bow(list(texts))


def decide(texts, threshold=0.85, candidates=64, block=4096, gate=-1.0, overlap=0.0, joint=0.0):
    """Decisions for ``texts`` in blocks of ``block`` scenes (no gates by default); and the exact pairs."""
    stats = {}
    config = DedupConfig(threshold=threshold, candidates=candidates, block=block, gate=gate, overlap=overlap,
                         joint=joint)
    return keep_first_texts(texts, config, encoder=Bow(), stats=stats), stats["exact_pairs"]


A = words(*range(8))  # eight words: weights 1/8, so the F1 values below are exact in float32
B = words(*range(7), 30)  # A with one word replaced: P = R = 7/8, F1 = 0.875
C = words(*range(6), 30, 31)  # B with one more: F1(B, C) = 0.875, F1(A, C) = 0.75
D = words(*range(20, 28))  # no word in common with A, B, C: F1 = 0


def test_bertscore_f1_by_hand():
    enc = bow([A, B, C, D, words(0, 1, 2, 3), words(0, 1, 2, 3, 4)])
    q_tok, q_w = enc.sentence(0)
    rows = slice(enc.offsets[1], enc.offsets[4])
    f = bertscore_f1(q_tok, q_w, enc.tokens[rows], enc.weights[rows], enc.offsets[1:4] - enc.offsets[1])
    np.testing.assert_allclose(f, [0.875, 0.75, 0.0], atol=1e-6)
    # P = 1 (every word of the short one is in the long one), R = 4/5: F1 = 2 * 0.8 / 1.8
    f = bertscore_f1(*enc.sentence(4), *enc.sentence(5), np.array([0]))
    np.testing.assert_allclose(f, [8 / 9], atol=1e-6)


def test_keep_first_chain_compares_c_with_kept_a_only():
    d, _ = decide([A, B, C, D])
    assert [x.kept for x in d] == [True, False, True, True]
    assert d[0].nearest is None and d[0].score is None
    assert (d[1].nearest, d[1].score) == (0, 0.875)  # B ~ A: dropped
    # C ~ B (0.875) but B was dropped: C is compared with A only (0.75), kept, nearest A (position 0)
    assert d[2].kept and (d[2].nearest, d[2].score) == (0, 0.75)
    assert d[3].kept and (d[3].nearest, d[3].score) == (0, 0.0)  # 0 against A and C: the earlier


def test_threshold_is_strict_and_the_match_is_the_best_scoring_kept_scene():
    d, _ = decide([A, C], threshold=0.75)  # F1 = 0.75 exactly is not above 0.75
    assert d[1].kept and d[1].score == 0.75
    # e is above the threshold against A (5/8) and f (7/8), both kept: matched to f, the best, not the earlier
    f = words(0, 1, 2, 3, 10, 11, 12, 13)  # 0.5 against A: kept
    e = words(0, 1, 2, 3, 4, 10, 11, 12)
    d, _ = decide([A, f, e], threshold=0.6)
    assert d[1].kept and not d[2].kept and (d[2].nearest, d[2].score) == (1, 0.875)


def test_equal_scores_and_equal_cosines_go_to_the_earliest_kept_scene(monkeypatch):
    monkeypatch.setattr(dd.retrieval, "TILE_ELEMENTS", 6)  # tiles of 2k rows: several tiles, every merge path
    # four words: pooled entries 1/2, so every cosine and F1 is exact and copies tie exactly (a cosine
    # computed in two different matrix products may otherwise differ in its last bit)
    copies = [words(0, 1, 2, 3)] * 40  # more ties than numpy's small-array (stable) sorts see
    for block in (40, 1, 13, 7):
        d, pairs = decide(copies, threshold=1.0, candidates=1, block=block)  # F1 = 1 is not above 1: kept
        assert all(x.kept for x in d) and [x.nearest for x in d] == [None] + [0] * 39, block
        assert pairs == 39  # one candidate each: the first copy
    for candidates, block in ((0, 40), (3, 1), (3, 13)):  # equal F1: the first copy
        d, _ = decide(copies, threshold=1.0, candidates=candidates, block=block)
        assert [x.nearest for x in d] == [None] + [0] * 39, (candidates, block)


def test_equal_scores_go_to_the_earlier_scene_whatever_the_retrieval_order():
    q = words(0, 1, 2, 3)
    early = words(0, 0, 0, 0, 1, 2, 8, 9)  # F1 with q: P = 3/4, R = 6/8, so 0.75; cosine 0.67
    late = words(0, 1, 2, 10)  # F1 with q 0.75 too, cosine 0.75: retrieved first
    d, _ = decide([early, late, q], threshold=0.8, candidates=2, block=2)
    assert all(x.kept for x in d) and (d[2].nearest, d[2].score) == (0, 0.75)


def test_retrieval_is_the_exact_top_k_among_earlier_scenes_above_the_gate(monkeypatch):
    monkeypatch.setattr(dd.retrieval, "TILE_ELEMENTS", 50)  # tiles of a few scenes: every merge path
    rng = np.random.default_rng(3)

    def units(n):  # four entries +-1/2, the rest 0: unit norm, and every cosine is a multiple of 1/4, exactly
        v = np.zeros((n, 8), np.float32)
        for row in v:
            row[rng.choice(8, 4, replace=False)] = rng.choice([-0.5, 0.5], 4)
        return v

    pooled = units(60)  # many exact ties
    blocks = [pooled[s:s + 16] for s in range(0, 60, 16)]
    sims = pooled @ pooled.T
    for k, gate in ((7, -1.0), (7, 0.25), (0, 0.5)):
        got: dict[int, list[int]] = {}
        for b, q in enumerate(blocks):
            rows, cols, cos = dd.retrieve(q, 16 * b, lambda p: blocks[p], b, 16, k, gate)
            assert np.all(cols < rows)  # earlier scenes only
            assert cos.dtype == np.float32 and np.array_equal(cos, sims[rows, cols])  # multiples of 1/4: exact
            for r, c in zip(rows.tolist(), cols.tolist()):
                got.setdefault(r, []).append(c)
        for i in range(60):
            earlier = [j for j in range(i) if sims[i, j] >= gate]
            want = sorted(sorted(earlier, key=lambda j: (-sims[i, j], j))[: k or None])  # then the earlier
            assert got.get(i, []) == want, (k, gate, i)


def test_candidates_bound_the_exact_evaluations():
    texts = [A, D, words(*range(10, 18)), words(*range(32, 40)), B, C]
    d_all, pairs_all = decide(texts, candidates=0)  # every earlier scene, kept or not
    assert pairs_all == 0 + 1 + 2 + 3 + 4 + 5
    d_k, pairs_k = decide(texts, candidates=2)
    assert pairs_k == 0 + 1 + 2 + 2 + 2 + 2
    assert [(x.kept, x.nearest) for x in d_k] == [(x.kept, x.nearest) for x in d_all]  # the nearest suffices


def test_the_gate_prunes_candidates_by_pooled_cosine():
    # B's pooled cosine with A is 7/8 and C's 6/8 (one-hot words, eight each): a gate of 0.8 keeps A as B's
    # candidate and leaves C without any (so C is kept, with no nearest scene)
    d, pairs = decide([A, B, C], threshold=0.7, gate=0.8)
    assert pairs == 2  # B-A and C-B (7/8), not C-A (6/8)
    assert [x.kept for x in d] == [True, False, True] and d[2].nearest is None and d[2].score is None
    d, pairs = decide([A, B, C], threshold=0.7, gate=-1.0)
    assert pairs == 3 and [x.kept for x in d] == [True, False, False] and d[2].nearest == 0  # C ~ A: 0.75


def test_spread_labels_moves_a_scene_to_its_partners_group_by_hand():
    # two triangles of pairs, 0-1-2 and 3-4-5, joined by the pair 3-2; scene 2 starts in the second group.
    # Round 1: scene 2 sees itself (1) and 0, 1, 3 (0, 0, 1): two votes each, the lower label wins; 0, 1
    # keep 0 and 3, 4, 5 keep 1. Round 2 changes nothing. -1 neither votes nor is kept when there is a
    # vote; scene 6, in no pair, keeps its label.
    q = np.array([1, 2, 2, 4, 5, 5, 3])
    c = np.array([0, 0, 1, 3, 3, 4, 2])
    before = np.array([0, 0, 1, 1, 1, 1, 5])
    after = dd.spread_labels(q, c, before)
    assert after.tolist() == [0, 0, 0, 1, 1, 1, 5] and before.tolist() == [0, 0, 1, 1, 1, 1, 5]

    def encodings(label):  # what the score step encodes: each scene of a group's pairs, once per group
        g = label[q]
        return len(set(zip(g, q)) | set(zip(g, c)))

    assert (encodings(before), encodings(after)) == (2 + 6, 3 + 4)  # {0, 1} + {0..5}, then {0, 1, 2} + {2..5}
    assert dd.spread_labels(np.array([1]), np.array([0]), np.array([-1, 0])).tolist() == [0, 0]
    assert dd.spread_labels(q[:0], c[:0], before).tolist() == before.tolist()


def test_clusters_and_groups_do_not_change_decisions():
    # near-copies of A and of a second family, spread through 24 scenes: with one cluster, and with three
    # (k-means runs on at most n / 8 of them), so pairs cross clusters and groups
    other = [words(*range(10, 18)), words(*range(10, 17), 35), words(*range(11, 18), 36)]
    texts = [[A, B, C, D][i % 4] if i % 2 else other[i % 3] for i in range(24)]
    ref, _ = decide(texts, block=4, gate=0.5)  # the gate keeps the families apart (cosine 0 across)
    for cluster in (1, 8, 24):
        config = DedupConfig(threshold=0.85, candidates=64, block=4, gate=0.5, overlap=0.0, joint=0.0,
                             cluster_scenes=cluster, sample_scenes=len(texts))
        stats = {}
        assert keep_first_texts(texts, config, encoder=Bow(), stats=stats) == ref
        assert stats["clusters"] == {1: 3, 8: 3, 24: 1}[cluster]
        assert stats["score_tasks"] >= (2 if stats["clusters"] > 1 else 1)


def test_block_boundaries_do_not_change_decisions():
    texts = [A, D, B, words(*range(10, 18)), C, words(*range(10, 17), 35), A, D]
    ref, _ = decide(texts)
    for block in (1, 3, 2, 7):
        d, _ = decide(texts, block=block)
        assert d == ref, block


def test_word_overlap_by_hand():
    # wordpieces 5, 7, 5 against 5, 9 (1 and 2 the special tokens): the multisets share one 5, so
    # Dice = 2 x 1 / (3 + 2) = 0.4; a sentence against itself 1; nothing in common 0
    ids = np.array([1, 5, 7, 5, 2, 1, 5, 9, 2, 1, 8, 2], np.int64)
    keys, off = dd.wordpiece_keys(ids, np.array([0, 5, 9, 12]), (1, 2))
    s = [keys[off[i]:off[i + 1]] for i in range(3)]
    assert [len(x) for x in s] == [3, 2, 1]
    assert dd.word_overlap(s[0], s[1]) == pytest.approx(0.4)
    assert dd.word_overlap(s[0], s[0]) == 1.0 and dd.word_overlap(s[0], s[2]) == 0.0


@pytest.mark.parametrize("overlap, joint", [(0.8, 0.0), (0.0, 1.6)])
def test_a_word_gate_scores_fewer_pairs_and_drops_the_same_scenes(overlap, joint):
    # bag of words, eight distinct words a scene: F1, the word overlap (Dice) and the pooled cosine of a
    # pair are all the share of words in common. (B, A) and (C, B) share 7/8 (joint 7/8 + 7/8 = 1.75),
    # (C, A) 6/8 (joint 1.5), D nothing: an overlap gate of 0.8, or a joint gate of 1.6, scores only the
    # first two, every pair that could drop a scene.
    texts = [A, B, C, D]
    stats = {}
    config = DedupConfig(threshold=0.85, candidates=64, gate=-1.0, overlap=overlap, joint=joint)
    gated = keep_first_texts(texts, config, encoder=Bow(), stats=stats)
    assert stats["retrieved_pairs"] == 6 and stats["exact_pairs"] == 2
    # the closest near-duplicates: both scored pairs, F1 0.875 > 0.85
    assert stats["duplicate_overlap"] == pytest.approx(0.875) and stats["duplicate_joint"] == pytest.approx(1.75)
    ref, pairs = decide(texts)
    assert pairs == 6
    assert [d.kept for d in gated] == [d.kept for d in ref] == [True, False, True, True]
    assert (gated[1].nearest, gated[1].score) == (ref[1].nearest, ref[1].score) == (0, pytest.approx(0.875))
    # C's only kept candidate above the gate was B, which is dropped: no nearest, where all pairs give A's 0.75
    assert gated[2].nearest is None and (ref[2].nearest, ref[2].score) == (0, pytest.approx(0.75))


def test_a_lower_joint_gate_lets_the_next_pair_through():
    _, pairs = decide([A, B, C, D], joint=1.49)  # (C, A) at 1.5 passes now; D's pairs (0) do not
    assert pairs == 3


def test_the_closest_duplicates_gated_values_and_the_warnings_by_hand():
    from stages.dedup.steps import GATE_MARGIN, closest_duplicate, gate_warning, gate_warnings

    # pairs above 0.85 overlap 0.9 and 0.6; 0.62 scores 0.85 (not above), the NaN one was not gated
    ov = np.array([0.9, 0.6, 0.62, np.nan], np.float32)
    assert closest_duplicate(ov, np.array([0.9, 0.86, 0.85, 0.99]), 0.85) == pytest.approx(0.6)
    assert closest_duplicate(ov, np.array([0.5, 0.5, 0.85, 0.99]), 0.85) is None
    assert GATE_MARGIN == 0.05
    w = gate_warning(0.6, 0.56, "dedup.overlap", "word overlap")
    assert "word overlap is only 0.600" in w and "dedup.overlap (0.56)" in w
    assert gate_warning(0.61, 0.55, "dedup.overlap", "x") is None and gate_warning(None, 0.55, "dedup.overlap", "x") is None
    assert gate_warning(0.6, 0.0, "dedup.overlap", "x") is None  # no gate: nothing to warn about
    # both gates from a run's stats: 1.50 is within 0.05 of a 1.47 joint gate, 0.70 clear of 0.55
    found = gate_warnings({"duplicate_overlap": 0.70, "duplicate_joint": 1.50}, DedupConfig())
    assert len(found) == 1 and "dedup.joint (1.47)" in found[0] and "1.500" in found[0]
    assert gate_warnings({"duplicate_overlap": 0.58, "duplicate_joint": 1.53}, DedupConfig(joint=0.0))[0].count("dedup.overlap") == 2


def test_the_graph_carries_every_scored_pair_with_its_overlap_measured_even_without_the_gate():
    # bag of words of distinct words: the word overlap (Dice) of two scenes equals their F1 (see above)
    texts = [A, B, C, D]
    graph = {}
    config = DedupConfig(threshold=0.85, candidates=64, gate=-1.0, overlap=0.0, joint=0.0)
    keep_first_texts(texts, config, encoder=Bow(), graph=graph)
    assert graph["q"].tolist() == [1, 2, 2, 3, 3, 3] and graph["c"].tolist() == [0, 0, 1, 0, 1, 2]
    assert graph["f1"] == pytest.approx([0.875, 0.75, 0.875, 0, 0, 0])
    assert graph["ov"] == pytest.approx(graph["f1"]) and graph["cos"] == pytest.approx(graph["f1"], abs=1e-6)
    assert graph["pooled"].shape == (4, len(WORDS)) and graph["cluster"].shape == (4,)


def test_keep_first_by_hand():
    # pairs (q, c, f1) sorted by (q, c); scene 1 drops against 0; 2's best kept candidate is 0 (1 is dropped)
    q, c, f1 = np.array([1, 2, 2, 3]), np.array([0, 0, 1, 2]), np.array([0.9, 0.6, 0.95, 0.86])
    kept = np.zeros(4, bool)
    d = dd.keep_first([0, 1, 2, 3], q, c, f1, 0.85, kept)
    assert [d[i].kept for i in range(4)] == [True, False, True, False] and kept.tolist() == [True, False, True, False]
    assert (d[2].nearest, d[2].score) == (0, 0.6) and (d[3].nearest, d[3].score) == (2, 0.86)
    kept = np.array([True, True, False, False])  # a resumed run: 0 and 1 decided (kept) before
    d = dd.keep_first([2, 3], q, c, f1, 0.85, kept)
    assert not d[2].kept and d[2].nearest == 1 and d[3].kept and d[3].nearest is None


def test_config_ranges():
    with pytest.raises(ValueError, match="threshold"):
        DedupConfig(threshold=0.0)
    with pytest.raises(ValueError, match="candidates"):
        DedupConfig(candidates=-1)
    with pytest.raises(ValueError, match="gate"):
        DedupConfig(gate=1.5)
    with pytest.raises(ValueError, match="overlap"):
        DedupConfig(overlap=1.5)
    with pytest.raises(ValueError, match="joint"):
        DedupConfig(joint=2.5)
    with pytest.raises(ValueError, match="block"):
        DedupConfig(block=0)
    with pytest.raises(ValueError, match="device"):
        DedupConfig(device="tpu")


# --- the real encoder ----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def encoder():
    yield dd.Encoder(DedupConfig())


PLANTED = [  # (text, index of the earlier text it nearly copies, or None)
    ("A steel knife, a polished fork and a pristine ceramic plate on a wooden table.", None),
    ("A red plastic mug and a pair of scissors lie on a marble countertop under warm light.", None),
    ("A steel knife, a polished fork and a pristine porcelain plate on a wooden table.", 0),
    ("Three tennis balls roll across a green felt billiard table in a dim basement.", None),
    ("A red plastic mug and a pair of scissors lie on a marble countertop under bright light.", 1),
    ("A yellow sponge next to a chrome faucet, seen from above on a kitchen sink.", None),
    ("Three tennis balls roll across a green felt billiard table in a dark basement.", 3),
    ("An old leather wallet and a set of brass keys rest on a cluttered office desk.", None),
    ("A steel knife, a polished fork and a pristine ceramic plate on a wooden table.", 0),
    ("A screwdriver, a hammer and a tape measure are laid out on a workshop bench.", None),
    ("An old leather wallet and a set of brass keys sit on a cluttered office desk.", 7),
    ("A glass of water stands beside a folded newspaper on a garden patio table.", None),
]


@pytest.mark.slow
def test_planted_near_duplicates_are_found_and_distinct_scenes_kept(encoder):
    texts = [t for t, _ in PLANTED]
    found = find_duplicates(texts, encoder=encoder)
    assert {i: j for i, (j, _) in found.items()} == {i: j for i, (_, j) in enumerate(PLANTED) if j is not None}
    assert found[8][1] == pytest.approx(1.0, abs=1e-6)  # the exact copy
    assert all(0.85 < f < 1.0 for i, (_, f) in found.items() if i != 8)


COLOURS = ["red", "blue", "green", "black", "white", "yellow", "grey", "brown"]
MATERIALS = ["plastic", "steel", "wooden", "glass", "ceramic", "rubber", "paper", "leather"]
OBJECTS = ["mug", "knife", "bowl", "spoon", "stapler", "bottle", "brush", "hammer", "wallet", "lamp",
           "scissors", "plate", "sponge", "remote", "notebook", "kettle"]
PLACES = ["on a kitchen counter", "on an office desk", "on a tiled floor", "on a workbench",
          "on a picnic table", "in a sink"]


def _scene_texts(n: int) -> list[str]:
    """n scene-like sentences from small word lists; every fifth one is the scene four back with every
    m-th word (m = 3..9) replaced, so some copies score above 0.85 and some below."""
    rng = np.random.default_rng(11)
    texts = []
    for i in range(n):
        if i % 5 == 4:
            w = texts[i - 4].split()
            m = 3 + (i // 5) % 7
            texts.append(" ".join("item" if j % m == m - 1 else x for j, x in enumerate(w)))
            continue
        objs = [f"a {rng.choice(COLOURS)} {rng.choice(MATERIALS)} {o}" for o in rng.choice(OBJECTS, 3, replace=False)]
        texts.append(f"{objs[0].capitalize()}, {objs[1]} and {objs[2]} lie {rng.choice(PLACES)}.")
    return texts


@pytest.mark.slow
def test_find_duplicates_agrees_with_all_pairs_bert_score(encoder):
    """The reference: keep-first over EVERY earlier kept scene, F1 from bert_score's own BERTScorer.score."""
    texts = _scene_texts(50) + [t for t, _ in PLANTED[:3]]
    n = len(texts)
    ii, jj = np.tril_indices(n, -1)
    _, _, f = encoder.scorer.score([texts[i] for i in ii], [texts[j] for j in jj], batch_size=256)
    F = np.zeros((n, n))
    F[ii, jj] = f.numpy()
    assert np.abs(F[ii, jj] - 0.85).min() > 1e-4  # no pair so close to the threshold that 1e-6 could flip it
    ref, kept = {}, [0]
    for i in range(1, n):
        b = kept[int(np.argmax(F[i, kept]))]
        if F[i, b] > 0.85:
            ref[i] = (b, F[i, b])
        else:
            kept.append(i)
    assert 5 <= len(ref) <= 15  # the test means something: drops, and edited copies that stay
    # every earlier scene; the default retrieval
    for candidates, gate, overlap, joint in ((0, -1.0, 0.0, 0.0), (4, DedupConfig.gate, DedupConfig.overlap, DedupConfig.joint)):
        got = find_duplicates(texts, candidates=candidates, gate=gate, overlap=overlap, joint=joint, encoder=encoder,
                              block_size=16)
        assert {i: j for i, (j, _) in got.items()} == {i: j for i, (j, _) in ref.items()}
        np.testing.assert_allclose([got[i][1] for i in ref], [ref[i][1] for i in ref], atol=1e-5)


@pytest.mark.slow
def test_encodings_do_not_depend_on_the_batch_and_runs_repeat(encoder):
    texts = _scene_texts(20)
    whole = encoder.encode(texts)
    part = encoder.encode(texts[7:12][::-1])
    for j, i in enumerate(range(11, 6, -1)):  # bit for bit, whoever shares the batch
        assert np.array_equal(part.sentence(j)[0], whole.sentence(i)[0])
        assert np.array_equal(part.pooled[j], whole.pooled[i])
    first = find_duplicates(texts, 0.7, encoder=encoder)
    assert first and find_duplicates(texts, 0.7, encoder=encoder) == first
    assert find_duplicates(texts, 0.7, encoder=encoder, block_size=3) == first
    from pipeline.executors import LocalPoolExecutor

    pool = LocalPoolExecutor(2)  # worker processes with encoders of their own: the same bits
    assert find_duplicates(texts, 0.7, executor=pool, block_size=8) == first


@pytest.mark.slow
def test_bertscore_f1_is_the_librarys(encoder):
    a = "A steel knife, a polished fork and a pristine ceramic plate on a wooden table."
    near = "A steel knife, a polished fork and a pristine porcelain plate on a wooden table."
    other = "A red plastic mug and a pair of scissors lie on a marble countertop under warm light."
    texts = [a, near, other, ""]
    enc = encoder.encode(texts)
    pairs = [(0, 0), (0, 1), (0, 2), (1, 2), (2, 1)]
    ours = [bertscore_f1(*enc.sentence(x), *enc.sentence(y), np.array([0]))[0] for x, y in pairs]
    _, _, lib = encoder.scorer.score([texts[x] for x, _ in pairs], [texts[y] for _, y in pairs])
    np.testing.assert_allclose(ours, lib.numpy(), atol=1e-5)
    assert ours[1] > 0.85 and ours[2] < 0.6 and ours[3] == pytest.approx(ours[4], abs=1e-6)  # symmetric
    # an empty text (only CLS and SEP: no weight) scores 0, as bert_score sets it (whose own tokenising
    # of "" fails under transformers 5)
    assert bertscore_f1(*enc.sentence(3), *enc.sentence(0), np.array([0]))[0] == 0.0


@pytest.mark.slow
def test_stage_matches_find_duplicates_and_resumes_to_the_same_bytes(tmp_path, encoder):
    from pipeline.config import RunParams
    from pipeline.runner import run_stage
    from pipeline.store import ChunkStore
    from stages.dedup import DedupStage
    from stages.scenes import ScenesConfig, ScenesStage

    run = RunParams(seed=4, chunk_size=4)
    run_stage(ScenesStage(ScenesConfig(num_scenes=24), run), tmp_path, progress=False)
    # template scenes rarely reach 0.85: lower it, with no gates (the word gates are set for the 0.85
    # threshold); blocks of 5 scenes across chunks of 4
    config = DedupConfig(threshold=0.5, candidates=3, gate=-1.0, overlap=0.0, joint=0.0, block=5)
    s = run_stage(DedupStage(config, run), tmp_path, progress=False)
    assert not (tmp_path / "dedup" / "_work").exists()  # the scratch is gone once the decisions are made
    store = ChunkStore(tmp_path / "dedup")
    up = ChunkStore(tmp_path / "scenes")
    scenes = [r for k in up.chunks() for r in up.read(k).to_pylist()]
    found = find_duplicates([r["description"] for r in scenes], config=config, encoder=encoder)
    assert s.n_rejected == len(found) > 0
    rejects = [r for k in store.chunks() for r in store.read_rejects(k).to_pylist()]
    want = {scenes[i]["id"]: scenes[j]["id"] for i, (j, _) in found.items()}
    assert {r["id"]: r["detail"].split()[-1] for r in rejects} == want  # "... against kept scene <id>"
    assert all(r["reason"] == "near_duplicate" for r in rejects)
    kept = [r for k in store.chunks() for r in store.read(k).to_pylist()]
    assert kept[0]["nearest_id"] is None
    assert all((r["nearest_id"] is None) == (r["nearest_score"] is None) for r in kept)
    # a kept scene's nearest is its best kept candidate, below the threshold; none when every one of its
    # 3 candidates was itself dropped (seed 4 has such a scene: 10 of its 24 scenes go at 0.5)
    assert all(0 <= r["nearest_score"] <= 0.5 for r in kept[1:] if r["nearest_score"] is not None)

    def tree():
        return {p.name: p.read_bytes() for p in sorted((tmp_path / "dedup").iterdir())}

    before = tree()
    for k in (3, 4, 5):
        os.remove(store.manifest_path(k))  # chunks 3.. lost: chunks 0-2 are read back, their scenes re-encoded
    s = run_stage(DedupStage(config, run), tmp_path, progress=False)
    assert s.computed_in == 12 and s.chunks_skipped == 3
    assert tree() == before


def test_steps_are_timed_in_order_and_the_line_reads_them():
    stats = {}
    config = DedupConfig(threshold=0.85, candidates=64, block=2, gate=-1.0)
    keep_first_texts([A, D, B, C, A], config, encoder=Bow(), stats=stats)
    steps = stats["steps"]
    assert list(steps) == ["encode", "cluster", "retrieve", "group", "score", "decide"]
    assert all(v["wall"] >= 0 and 0 <= v["longest"] <= v["busy"] for v in steps.values())
    assert steps["encode"]["tasks"] == steps["retrieve"]["tasks"] == 3  # blocks {0, 1}, {2, 3}, {4}
    assert steps["score"]["tasks"] == stats["score_tasks"]
    for k in ("cluster", "group", "decide"):  # run by the stage's process: busy is its wall time
        assert steps[k]["busy"] == steps[k]["longest"] == steps[k]["wall"] and steps[k]["tasks"] == 0
    line = dd.steps_line({"encode": {"wall": 10.0, "busy": 19.96, "longest": 4.04, "tasks": 5},
                          "cluster": {"wall": 0.31, "busy": 0.31, "longest": 0.31, "tasks": 0}})
    assert line == "encode 10.0/20.0 s (5 tasks, longest 4.0 s), cluster 0.3 s"
