import numpy as np
import pytest
import torch

from stages.dedup import DedupConfig, deduplicate


def jaccard(scene, refs):
    x = set(scene[1].lower().split())
    return np.array([len(x & set(t.lower().split())) / len(x | set(t.lower().split())) for _, t in refs])


SCENES = [
    ("s0", "a steel knife and a plate on a wooden table"),
    ("s1", "a steel knife and a plate on a wooden table"),  # exact duplicate of s0
    ("s2", "a red mug beside a pair of scissors on a desk"),
    # word sets: s0 = {a steel knife and plate on wooden table} (8); s3 adds {an, oak}, drops wooden: 7 / 10
    ("s3", "a steel knife and a plate on an oak table"),
    # s2 = {a red mug beside pair of scissors on desk} (9); s4 adds white: 9 / 10
    ("s4", "a red mug beside a pair of scissors on a white desk"),
]


def test_planted_duplicates_by_hand():
    d = deduplicate(SCENES, [], jaccard, threshold=0.85)
    assert [x.kept for x in d] == [True, False, True, True, False]
    assert d[1].nearest_id == "s0" and d[1].score == pytest.approx(1.0)
    assert d[3].nearest_id == "s0" and d[3].score == pytest.approx(0.7)
    assert d[4].nearest_id == "s2" and d[4].score == pytest.approx(0.9)
    assert d[0].nearest_id is None and d[0].score is None


def test_only_kept_scenes_count_and_threshold_is_strict():
    # s1 is dropped, so a later copy of s1 is compared with s0 (kept), not with s1
    d = deduplicate([("t", SCENES[0][1])], [SCENES[2]], jaccard, threshold=0.85)
    assert d[0].kept and d[0].nearest_id == "s2"
    d = deduplicate(SCENES[3:4], SCENES[:1], jaccard, threshold=0.7)  # equal to the threshold: kept
    assert d[0].kept


def test_candidate_retrieval_scores_only_the_nearest():
    # embeddings: unit vectors; the query is nearest to k1, so with candidates=1 only k1 is scored
    kept = [("k0", "x y z"), ("k1", "a b c")]
    new = [("n", "a b c")]
    emb = {"k0": np.array([1.0, 0.0]), "k1": np.array([0.0, 1.0]), "n": np.array([0.0, 1.0])}
    calls = []

    def scorer(scene, refs):
        calls.append([i for i, _ in refs])
        return jaccard(scene, refs)

    d = deduplicate(new, kept, scorer, 0.85, candidates=1, embeddings=emb)
    assert calls == [["k1"]]
    assert not d[0].kept and d[0].nearest_id == "k1"


def test_config_ranges():
    with pytest.raises(ValueError, match="threshold"):
        DedupConfig(threshold=0.0)
    with pytest.raises(ValueError, match="candidates"):
        DedupConfig(candidates=-1)


@pytest.mark.slow
def test_real_bertscore_minilm_on_planted_near_duplicates():
    from stages.dedup import BertScore

    bert = BertScore(DedupConfig())
    a = "A steel knife, a polished fork and a pristine ceramic plate on a wooden table."
    near = "A steel knife, a polished fork and a pristine porcelain plate on a wooden table."
    other = "A red plastic mug and a pair of scissors lie on a marble countertop under warm light."
    f = bert([a, a, a], [a, near, other])
    assert f[0] == pytest.approx(1.0, abs=1e-5)
    assert f[1] > 0.85  # DESIGN.md: a near-duplicate pair scores about 0.96
    assert f[2] < 0.6
    # the cached, one-sentence-at-a-time scores are the library's own BERTScorer.score F1
    _, _, lib = bert.scorer.score([a, a, a, near], [a, near, other, other])
    np.testing.assert_allclose(bert([a, a, a, near], [a, near, other, other]), lib.numpy(), atol=1e-5)

    def score(scene, refs):
        return bert([scene[1]] * len(refs), [t for _, t in refs])

    d = deduplicate([("a", a), ("b", near), ("c", other)], [], score, 0.85)
    assert [x.kept for x in d] == [True, False, True]
    assert d[1].nearest_id == "a" and d[1].score == pytest.approx(f[1])


@pytest.mark.slow
def test_idf_weighting_reads_every_scene_first(tmp_path):
    from pipeline.config import RunParams
    from pipeline.runner import run_stage
    from stages.dedup import DedupStage
    from stages.scenes import ScenesConfig, ScenesStage

    run = RunParams(seed=2, chunk_size=4)
    run_stage(ScenesStage(ScenesConfig(num_scenes=8), run), tmp_path, progress=False)
    stage = DedupStage(DedupConfig(idf=True), run)
    s = run_stage(stage, tmp_path, progress=False)
    assert s.n_in == 8 and len(stage._idf_sents) == 8
    assert stage.bert.scorer.idf and len(stage.bert.idf_dict) > 10  # weights over the corpus' word pieces


@pytest.mark.slow
def test_scoring_leaves_cached_encodings_untouched():
    """bert_score's greedy matching divides its idf and embedding arguments in place; scoring must not
    change the cached encodings, or a scene's F1 would depend on how often it was used before."""
    from stages.dedup import BertScore, DedupConfig

    b = BertScore(DedupConfig())
    a, c = b.encode("A steel knife and a red mug on a wooden table."), b.encode("A fork lies on a marble counter.")
    before = [t.clone() for t in (a.embedding, a.idf, c.embedding, c.idf)]
    first = b.f1(a, c)
    assert [b.f1(a, c) for _ in range(5)] == [first] * 5
    for t, u in zip(before, (a.embedding, a.idf, c.embedding, c.idf)):
        assert torch.equal(t, u)
