"""The grasp stage's net backend: a safetensors net run per part through :mod:`graspnet.predict`."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from graspnet.netspec import NetSpec
from graspnet.predict import frame_for


def test_net_backend_proposes_per_part_with_scores(tmp_path):
    from stages.grasp import GraspConfig, NetBackend, NetParams, ObjectInput, SceneInput
    from graspnet.train import save_weights

    spec = NetSpec(channel_size=4, input_size=32, width_scale=16.0)
    torch.manual_seed(0)
    path = tmp_path / "tiny.safetensors"
    save_weights(spec.build(), spec, path)
    backend = NetBackend(GraspConfig(backend="grconvnet", net=NetParams(weights=str(path), per_part=3)), "grconvnet3")
    assert backend.model.startswith("tiny.safetensors@sha256:")
    obj = np.zeros((128, 160), bool)
    obj[40:60, 30:130] = True
    handle, head = obj.copy(), obj.copy()
    handle[:, 80:] = False
    head[:, :80] = False
    scene = SceneInput("x", np.zeros((128, 160, 3), np.uint8), None,
                       [ObjectInput(0, obj, (30, 40, 130, 60), [(0, handle), (1, head)])])
    out = backend.propose_scene(scene, rng=None)
    assert set(out) == {(0, 0), (0, 1)}
    for (i, j), (g, s) in out.items():
        assert 1 <= len(g) <= 3 and g.shape[1] == 5 and np.all(np.diff(s) <= 0)
        part = handle if j == 0 else head
        # every centre lies on its part (the decoder keeps to the target mask), up to one input pixel
        px = frame_for(spec, (30, 40, 130, 60)).side / 32
        ys, xs = np.nonzero(part)
        for cx, cy in g[:, :2]:
            assert np.min(np.hypot(xs - cx, ys - cy)) <= px
    assert backend.name == "grconvnet"
    with pytest.raises(ValueError, match="holds a grconvnet3 net; use grasp.backend: grconvnet"):
        NetBackend(GraspConfig(net=NetParams(weights=str(path))), "ggcnn")


def test_each_net_architecture_is_a_model_backend_of_the_stage():
    from graspnet.build import ARCHS
    from stages.grasp import BACKEND_OF_ARCH, BACKENDS, GraspStage

    assert BACKEND_OF_ARCH == {"grconvnet3": "grconvnet", "ggcnn": "ggcnn"}
    assert GraspStage.model_backends == {a.backend for a in ARCHS.values()}
    assert BACKENDS.names() == ["antipodal", "ggcnn", "grconvnet"]
