"""The weights' safetensors header: the training categories it carries, a canonical byte layout, and a
metadata rewrite that leaves every tensor as it was (the shipped net's included)."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_training_categories_round_trip_through_the_weights(tmp_path):
    import torch

    from graspnet.header import (TRAIN_CATEGORIES_KEY, canonical, read_metadata, rewrite_metadata, split_file,
                                 train_categories)
    from graspnet.netspec import NetSpec
    from graspnet.train import save_weights
    from graspnet.weights import convert_weights, load_net

    spec = NetSpec(channel_size=4, input_size=32, width_scale=16.0)
    torch.manual_seed(0)
    net = spec.build()
    a, b, plain = tmp_path / "a.safetensors", tmp_path / "b.safetensors", tmp_path / "plain.safetensors"
    save_weights(net, spec, a, train_categories=["mug", "knife", "mug"])
    save_weights(net, spec, b, train_categories={"knife", "mug"})
    save_weights(net, spec, plain)
    assert a.read_bytes() == b.read_bytes()  # two metadata keys, always in the same order
    assert read_metadata(a)[TRAIN_CATEGORIES_KEY] == '["knife", "mug"]'
    assert train_categories(a) == {"knife", "mug"} and train_categories(plain) is None
    load_net(a)  # the netspec is still read
    # the one-key file is what safetensors itself writes
    from safetensors.torch import save

    tensors = {k: v.detach().contiguous() for k, v in net.state_dict().items()}
    assert canonical(tensors, spec.to_metadata()) == save(tensors, metadata=spec.to_metadata()) == plain.read_bytes()
    # a rewrite changes the header only; a conversion of our own file keeps the categories
    rewrite_metadata(plain, {TRAIN_CATEGORIES_KEY: '["cup"]'}, out=tmp_path / "stamped.safetensors")
    assert split_file((tmp_path / "stamped.safetensors").read_bytes())[1] == split_file(plain.read_bytes())[1]
    assert train_categories(tmp_path / "stamped.safetensors") == {"cup"}
    convert_weights(a, tmp_path / "again.safetensors")
    assert train_categories(tmp_path / "again.safetensors") == {"knife", "mug"}


def test_bad_training_categories_are_refused():
    from graspnet.header import TRAIN_CATEGORIES_KEY, categories_from, categories_metadata

    assert categories_from({"graspgen.netspec": "{}"}) is None
    with pytest.raises(ValueError, match="JSON list of strings"):
        categories_from({TRAIN_CATEGORIES_KEY: '{"mug": 1}'})
    with pytest.raises(ValueError, match="not valid JSON"):
        categories_from({TRAIN_CATEGORIES_KEY: "[mug"})
    with pytest.raises(ValueError, match="non-empty strings"):
        categories_metadata(["mug", ""])


SHIPPED = ROOT / "models" / "graspnet" / "graspnet.safetensors"
# sha256 over "name|dtype|shape|" and the bytes of every tensor (names sorted) of the shipped weights, as
# make train-grasp wrote them (models/graspnet/README.md)
SHIPPED_TENSORS = "66d10af1e286c74d3554cae99ae37d09a995c5481d49655726b288a3d96b1372"


def test_the_shipped_weights_trained_on_base_categories_only_and_say_so():
    from safetensors import safe_open

    from domain.catalog.sides import catalog_sides
    from graspnet.header import train_categories
    from graspnet.weights import load_net

    digest = hashlib.sha256()
    with safe_open(str(SHIPPED), framework="np") as f:
        for k in sorted(f.keys()):
            a = f.get_tensor(k)
            digest.update(f"{k}|{a.dtype.str}|{a.shape}|".encode())
            digest.update(a.tobytes())
    assert digest.hexdigest() == SHIPPED_TENSORS
    cats = train_categories(SHIPPED)
    sides = catalog_sides()
    # trained on the base side of the fixed rule (train-data.yaml's base split): every base category of
    # the catalog, and not one new-side category, so eval-grasps' new figure is over all new objects
    assert cats == sides.base_catalog_categories
    assert {"knife", "teapot"} <= cats and not {"hammer", "mallet"} & cats  # hammer moved to new with the rule
    card = (SHIPPED.parent / "README.md").read_text()  # the model card lists them all
    assert "exactly the 120 base categories" in card and all(c in card for c in cats)
    load_net(SHIPPED)
