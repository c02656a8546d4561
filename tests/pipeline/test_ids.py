import hashlib

from pipeline.ids import derive_seed, rng_for, sample_id


def test_sample_id_is_index_plus_hash_of_seed_and_index():
    # worked out independently: blake2b over "sample\x1f<seed>\x1f<index>", 6-byte digest
    digest = hashlib.blake2b("sample\x1f7\x1f42".encode(), digest_size=6).hexdigest()
    assert sample_id(7, 42) == f"0000042-{digest}"


def test_ids_are_stable_distinct_and_parse_back_from_export_names():
    ids = [sample_id(1, i) for i in range(1000)]
    assert ids == [sample_id(1, i) for i in range(1000)]
    assert len(set(ids)) == 1000
    assert sample_id(1, 5) != sample_id(2, 5)
    assert all("_" not in i for i in ids)
    assert sorted(ids) == ids  # the index prefix keeps ids in index order


def test_derived_seeds_depend_on_every_part():
    base = derive_seed(1, "a", "render")
    assert base == derive_seed(1, "a", "render")
    assert len({base, derive_seed(2, "a", "render"), derive_seed(1, "b", "render"), derive_seed(1, "a", "grasp"),
                derive_seed(1, "a", "render", 3)}) == 5
    assert 0 <= base < 2**63
    assert rng_for(1, "a", "x").random() == rng_for(1, "a", "x").random()
