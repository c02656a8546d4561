"""Grasp-net weights: restricted unpickling of the GR-ConvNet release, conversion to safetensors, load_net.

The real checkpoint lives in ../shared/models (next to the repository, never inside it); the tests that
need it skip when it is absent. Hostile pickles are written by the tests themselves, with payloads that
would create a marker file, and the tests assert the marker never appears.
"""

from __future__ import annotations

import collections
import os
import pickle
import shlex
import sys
import types
from pathlib import Path

import pytest
import torch
from safetensors.torch import load_file, save_file

from pipeline.cli import main
from graspnet.modeling.ggcnn import GGCNN
from graspnet.modeling.grconvnet import GenerativeResnet, ResidualBlock
from graspnet.netspec import CORNELL_RGBD_CH16, NetSpec
from graspnet.weights import (
    ALLOWED_GLOBALS, UnsafeCheckpointError, WeightsError, convert_weights, infer_spec, load_net,
    load_pickled_module,
)

RELEASE = (Path(__file__).resolve().parents[3] / "shared" / "models" / "grconvnet3-cornell-rgbd-ch16"
           / "epoch_20_iou_0.97")
needs_release = pytest.mark.skipif(not RELEASE.is_file(), reason=f"GR-ConvNet release checkpoint absent ({RELEASE})")

SMALL = NetSpec(arch="grconvnet3", inputs=("rgb", "mask"), channel_size=4, input_size=32, width_scale=16.0)
GGCNN_SPEC = NetSpec(arch="ggcnn", inputs=("depth",), input_size=300, width_scale=150.0, angle_sign=-1)


def _same_maps(a, b) -> bool:
    return len(a) == len(b) == 4 and all(torch.equal(x, y) for x, y in zip(a, b))


def _run(net, x):
    with torch.no_grad():
        return net(x)


def _legacy_stream(payload: bytes) -> bytes:
    """A legacy-format torch file whose object pickle is ``payload`` (headers as torch writes them)."""
    ser = torch.serialization
    return (pickle.dumps(ser.MAGIC_NUMBER, protocol=2) + pickle.dumps(ser.PROTOCOL_VERSION, protocol=2)
            + pickle.dumps({"protocol_version": ser.PROTOCOL_VERSION, "little_endian": True}, protocol=2) + payload)


def _trained_like(spec: NetSpec, seed: int = 0):
    """A net of ``spec`` with non-trivial BatchNorm statistics, in eval mode."""
    torch.manual_seed(seed)
    net = spec.build()
    net.train()
    with torch.no_grad():
        net(torch.randn(2, spec.in_channels, spec.input_size, spec.input_size))
    return net.eval()


# --- the release checkpoint -------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def release_module():
    if not RELEASE.is_file():
        pytest.skip(f"GR-ConvNet release checkpoint absent ({RELEASE})")
    return load_pickled_module(RELEASE, trust_pickle=True)


def test_release_loads_through_the_allow_list(release_module):
    m = release_module
    assert type(m) is GenerativeResnet and not m.training
    assert isinstance(m.res1, ResidualBlock)
    assert m.conv1.weight.shape == (16, 4, 9, 9)
    assert infer_spec(m) == CORNELL_RGBD_CH16
    ref = GenerativeResnet(4, 1, 16, True, 0.1).eval()
    assert set(m.state_dict()) == set(ref.state_dict())


@needs_release
def test_release_refused_without_opt_in(tmp_path):
    with pytest.raises(WeightsError, match="--trust-pickle"):
        load_pickled_module(RELEASE, trust_pickle=False)
    with pytest.raises(WeightsError, match="--trust-pickle"):
        convert_weights(RELEASE, tmp_path / "x.safetensors")
    assert not (tmp_path / "x.safetensors").exists()


def test_release_converted_equals_unpickled(release_module, tmp_path):
    out = tmp_path / "gr.safetensors"
    done = convert_weights(RELEASE, out, trust_pickle=True)
    assert done.source == "pickled module" and done.spec == CORNELL_RGBD_CH16
    tensors = load_file(out)
    sd = release_module.state_dict()
    assert done.n_tensors == len(tensors) == len(sd)
    assert all(torch.equal(tensors[k], v) for k, v in sd.items())
    assert "bn1.running_var" in tensors and tensors["bn1.num_batches_tracked"].dtype == torch.long
    net, spec = load_net(out)
    assert spec == CORNELL_RGBD_CH16 and not net.training
    x = torch.randn(1, 4, 64, 64, generator=torch.Generator().manual_seed(1))
    assert _same_maps(_run(net, x), _run(release_module, x))


@needs_release
def test_load_net_refuses_pickles_with_the_convert_hint(tmp_path):
    with pytest.raises(WeightsError, match="convert-weights IN OUT"):
        load_net(RELEASE)


@needs_release
def test_cli_converts_the_release(tmp_path, capsys):
    out = tmp_path / "cli.safetensors"
    assert main(["convert-weights", str(RELEASE), str(out), "--trust-pickle"]) == 0
    assert out.is_file()
    line = capsys.readouterr().out.strip()
    assert "115 tensors" in line and "grconvnet3" in line and "\n" not in line
    assert load_net(out)[1] == CORNELL_RGBD_CH16

    refused = tmp_path / "refused.safetensors"
    assert main(["convert-weights", str(RELEASE), str(refused)]) != 0
    err = capsys.readouterr().err
    assert "--trust-pickle" in err and "Traceback" not in err
    assert not refused.exists()


# --- hostile pickles --------------------------------------------------------------------------------------

class _Payload:
    """Unpickling this would run ``os.system("touch MARKER")``."""

    def __init__(self, marker: Path):
        self.cmd = f"touch {shlex.quote(str(marker))}"

    def __reduce__(self):
        return os.system, (self.cmd,)


def test_os_system_payload_is_refused_and_never_runs(tmp_path):
    marker = tmp_path / "pwned"
    src = tmp_path / "evil.pt"
    torch.save({"net": _Payload(marker)}, src, _use_new_zipfile_serialization=False)
    name = f"{os.system.__module__}.system"  # posix.system on Linux
    with pytest.raises(UnsafeCheckpointError, match=rf"global '{name}'.*not on the allow-list"):
        load_pickled_module(src, trust_pickle=True)
    with pytest.raises(UnsafeCheckpointError, match=name):
        convert_weights(src, tmp_path / "out.safetensors", trust_pickle=True)
    with pytest.raises(WeightsError, match="--trust-pickle"):
        convert_weights(src, tmp_path / "out.safetensors")
    assert not marker.exists()
    assert not (tmp_path / "out.safetensors").exists()


def test_zip_format_payload_is_refused(tmp_path):
    marker = tmp_path / "pwned"
    src = tmp_path / "evil_zip.pt"
    torch.save(_Payload(marker), src)
    with pytest.raises(UnsafeCheckpointError, match=f"{os.system.__module__}.system"):
        load_pickled_module(src, trust_pickle=True)
    assert not marker.exists()


def _eval_payload(marker: Path) -> str:
    return f"open({str(marker)!r}, 'w').close()"


@pytest.mark.parametrize("protocol", [0, 2, 4])
def test_builtins_eval_refused_at_every_protocol(tmp_path, protocol):
    """GLOBAL (protocols 0-3) and STACK_GLOBAL (4+) are both checked."""
    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return eval, (_eval_payload(marker),)

    src = tmp_path / "eval.pt"
    src.write_bytes(_legacy_stream(pickle.dumps(Evil(), protocol=protocol)))
    # Protocols < 3 spell the module as Python 2 did (pickle's fix_imports): __builtin__.
    with pytest.raises(UnsafeCheckpointError, match=r"'(builtins|__builtin__)\.eval'"):
        load_pickled_module(src, trust_pickle=True)
    assert not marker.exists()


def test_inst_opcode_is_checked(tmp_path):
    marker = tmp_path / "pwned"
    payload = b"(V" + f"touch {shlex.quote(str(marker))}".encode() + b"\nios\nsystem\n."
    src = tmp_path / "inst.pt"
    src.write_bytes(_legacy_stream(payload))
    with pytest.raises(UnsafeCheckpointError, match="'os.system'"):
        load_pickled_module(src, trust_pickle=True)
    assert not marker.exists()


@pytest.mark.parametrize("module, name", [("torch", "ByteStorage"), ("os", "FloatStorage")])
def test_storage_names_do_not_bypass_the_allow_list(tmp_path, module, name):
    """torch's UnpicklerWrapper resolves any name containing "Storage" itself, without our find_class."""
    src = tmp_path / "storage.pt"
    src.write_bytes(_legacy_stream(b"\x80\x02c" + f"{module}\n{name}\n".encode() + b"."))
    with pytest.raises(UnsafeCheckpointError, match=f"'{module}.{name}'"):
        load_pickled_module(src, trust_pickle=True)


def test_legacy_uint8_tensor_is_refused_by_storage_type(tmp_path):
    src = tmp_path / "bytes.pt"
    torch.save({"w": torch.zeros(3, dtype=torch.uint8)}, src, _use_new_zipfile_serialization=False)
    with pytest.raises(UnsafeCheckpointError, match="'torch.ByteStorage'"):
        load_pickled_module(src, trust_pickle=True)


def test_build_on_an_allowed_function_is_refused(tmp_path):
    """A pickle must not set attributes (here ``__defaults__``) on the allowed callables themselves."""
    before = torch._utils._rebuild_tensor_v2.__defaults__
    key = b"__defaults__"
    payload = (b"\x80\x02ctorch._utils\n_rebuild_tensor_v2\n" + b"N}X" + len(key).to_bytes(4, "little") + key
               + b"K\x07\x85s\x86b.")  # BUILD(func, (None, {"__defaults__": (7,)}))
    src = tmp_path / "build.pt"
    src.write_bytes(_legacy_stream(payload))
    with pytest.raises(UnsafeCheckpointError, match="restores state on a function"):
        load_pickled_module(src, trust_pickle=True)
    assert torch._utils._rebuild_tensor_v2.__defaults__ == before


def test_extension_codes_are_refused(tmp_path):
    src = tmp_path / "ext.pt"
    src.write_bytes(_legacy_stream(b"\x80\x02\x82\x01."))
    with pytest.raises(UnsafeCheckpointError, match="extension code"):
        load_pickled_module(src, trust_pickle=True)


def test_allow_list_is_the_release_list():
    assert len(ALLOWED_GLOBALS) == len(set(ALLOWED_GLOBALS)) == 11
    assert ("inference.models.grconvnet3", "GenerativeResnet") in ALLOWED_GLOBALS
    assert not any(m in ("builtins", "__builtin__", "os", "posix", "subprocess") for m, _ in ALLOWED_GLOBALS)


@pytest.mark.filterwarnings("ignore:Detected pickle protocol 4")  # torch's weights_only probe in convert_weights
def test_zip_module_with_upstream_names_loads(tmp_path, monkeypatch):
    """A zip-format whole module naming only the release's globals (protocol 4: sets need no global)."""
    fake = types.ModuleType("inference.models.grconvnet3")

    class UpstreamGR(GenerativeResnet):
        pass

    class UpstreamRB(ResidualBlock):
        pass

    for cls, name in ((UpstreamGR, "GenerativeResnet"), (UpstreamRB, "ResidualBlock")):
        cls.__module__, cls.__name__, cls.__qualname__ = fake.__name__, name, name
        setattr(fake, name, cls)
    for mod in ("inference", "inference.models", "inference.models.grconvnet3"):
        monkeypatch.setitem(sys.modules, mod, fake if mod == fake.__name__ else types.ModuleType(mod))
    net = _trained_like(NetSpec(inputs=("depth", "rgb"), channel_size=4, dropout=True, prob=0.1, input_size=32))
    net.__class__ = UpstreamGR
    for m in net.modules():
        if type(m) is ResidualBlock:
            m.__class__ = UpstreamRB
    src = tmp_path / "zip_module.pt"
    torch.save(net, src, pickle_protocol=4)
    for mod in ("inference", "inference.models", "inference.models.grconvnet3"):
        monkeypatch.delitem(sys.modules, mod)  # loading must not need the upstream code

    loaded = load_pickled_module(src, trust_pickle=True)
    assert type(loaded) is GenerativeResnet and type(loaded.res3) is ResidualBlock
    x = torch.randn(1, 4, 32, 32)
    assert _same_maps(_run(loaded, x), _run(net, x))
    done = convert_weights(src, tmp_path / "zip.safetensors", trust_pickle=True)
    assert done.spec.channel_size == 4 and done.spec.inputs == ("depth", "rgb") and done.spec.dropout
    assert _same_maps(_run(load_net(done.path)[0], x), _run(net, x))


def test_zip_module_at_protocol_2_names_builtin_set(tmp_path):
    net = _trained_like(SMALL)
    src = tmp_path / "ours.pt"
    torch.save(net, src)  # names graspnet.modeling.grconvnet.* and __builtin__.set: not the release's globals
    with pytest.raises(UnsafeCheckpointError, match="graspnet.modeling.grconvnet.GenerativeResnet|__builtin__.set"):
        load_pickled_module(src, trust_pickle=True)


# --- state dicts, safetensors and load_net ----------------------------------------------------------------

@pytest.mark.parametrize("zip_format", [True, False])
def test_state_dict_round_trip_needs_no_opt_in(tmp_path, zip_format):
    net = _trained_like(SMALL)
    src = tmp_path / "sd.pt"
    torch.save(net.state_dict(), src, _use_new_zipfile_serialization=zip_format)
    done = convert_weights(src, tmp_path / "sd.safetensors", SMALL)
    assert done.source == "state dict" and done.n_tensors == len(net.state_dict())
    loaded, spec = load_net(done.path)
    assert spec == SMALL
    x = torch.randn(2, SMALL.in_channels, 32, 32)
    assert _same_maps(_run(loaded, x), _run(net, x))
    with pytest.raises(WeightsError, match="convert-weights IN OUT"):
        load_net(src)


def test_state_dict_without_spec_is_refused(tmp_path):
    src = tmp_path / "sd.pt"
    torch.save(_trained_like(SMALL).state_dict(), src)
    with pytest.raises(WeightsError, match="pass a NetSpec"):
        convert_weights(src, tmp_path / "x.safetensors")


def test_ggcnn_state_dict_round_trip(tmp_path):
    torch.manual_seed(3)
    net = GGCNN(1).eval()
    src = tmp_path / "ggcnn_statedict.pt"
    torch.save(net.state_dict(), src)
    done = convert_weights(src, tmp_path / "ggcnn.safetensors", GGCNN_SPEC)
    loaded, spec = load_net(done.path)
    assert spec == GGCNN_SPEC and isinstance(loaded, GGCNN)
    x = torch.randn(1, 1, 96, 96)
    assert _same_maps(_run(loaded, x), _run(net, x))


def test_safetensors_source_keeps_or_replaces_its_spec(tmp_path):
    net = _trained_like(SMALL)
    first = convert_weights(_save_sd(net, tmp_path / "a.pt"), tmp_path / "a.safetensors", SMALL).path
    again = convert_weights(first, tmp_path / "b.safetensors")
    assert again.source == "safetensors" and again.spec == SMALL
    other = NetSpec(arch="grconvnet3", inputs=("rgb", "mask"), channel_size=4, input_size=64, width_scale=32.0)
    assert load_net(convert_weights(first, tmp_path / "c.safetensors", other).path)[1] == other


def _save_sd(net, path: Path) -> Path:
    torch.save(net.state_dict(), path)
    return path


def test_load_net_names_the_wrong_shape(tmp_path):
    tensors = {k: v.contiguous() for k, v in _trained_like(SMALL).state_dict().items()}
    tensors["conv2.weight"] = torch.zeros(8, 5, 4, 4)
    bad = tmp_path / "bad.safetensors"
    save_file(tensors, str(bad), metadata=SMALL.to_metadata())
    with pytest.raises(WeightsError, match=r"'conv2\.weight' has shape \(8, 5, 4, 4\).*expects \(8, 4, 4, 4\)"):
        load_net(bad)


def test_load_net_names_missing_keys_and_metadata(tmp_path):
    tensors = {k: v.contiguous() for k, v in _trained_like(SMALL).state_dict().items()}
    plain = tmp_path / "plain.safetensors"
    save_file(tensors, str(plain))
    with pytest.raises(WeightsError, match="graspgen.netspec"):
        load_net(plain)
    del tensors["res2.bn1.running_mean"]
    short = tmp_path / "short.safetensors"
    save_file(tensors, str(short), metadata=SMALL.to_metadata())
    with pytest.raises(WeightsError, match="missing.*res2.bn1.running_mean"):
        load_net(short)


def test_spec_must_fit_the_weights(tmp_path):
    src = _save_sd(_trained_like(SMALL), tmp_path / "sd.pt")
    wrong = NetSpec(arch="grconvnet3", inputs=("depth", "rgb", "mask"), channel_size=4)
    with pytest.raises(WeightsError, match=r"'conv1\.weight' has shape \(4, 4, 9, 9\).*expects \(4, 5, 9, 9\)"):
        convert_weights(src, tmp_path / "x.safetensors", wrong)
    assert not (tmp_path / "x.safetensors").exists()


def test_not_weights_at_all(tmp_path):
    junk = tmp_path / "junk.bin"
    junk.write_bytes(b"hello, not a checkpoint")
    with pytest.raises(WeightsError, match="not a torch checkpoint"):
        convert_weights(junk, tmp_path / "x.safetensors")
    with pytest.raises(FileNotFoundError, match="no such weights file"):
        convert_weights(tmp_path / "absent.pt", tmp_path / "x.safetensors")
    with pytest.raises(WeightsError, match="not a safetensors file"):
        load_net(junk)


def test_cli_state_dict_with_spec_and_errors(tmp_path, capsys):
    src = _save_sd(GGCNN(1), tmp_path / "g.pt")
    out = tmp_path / "g.safetensors"
    spec = '{"arch": "ggcnn", "inputs": ["depth"], "input_size": 300, "width_scale": 150.0, "angle_sign": -1}'
    assert main(["convert-weights", str(src), str(out), "--spec", spec]) == 0
    assert "state dict" in capsys.readouterr().out
    assert load_net(out)[1] == GGCNN_SPEC
    assert main(["convert-weights", str(src), str(tmp_path / "y.safetensors")]) == 1
    assert "pass a NetSpec" in capsys.readouterr().err
    assert main(["convert-weights", str(tmp_path / "absent.pt"), str(tmp_path / "y.safetensors")]) == 1
    assert "no such weights file" in capsys.readouterr().err
    assert main(["convert-weights", str(src), str(tmp_path / "y.safetensors"), "--spec", '{"arch": "x"}']) == 1
    err = capsys.readouterr().err
    assert "unknown grasp-net architecture" in err and "Traceback" not in err


def test_cli_refuses_a_pickle_without_opt_in(tmp_path, capsys):
    marker = tmp_path / "pwned"
    src = tmp_path / "evil.pt"
    torch.save(collections.OrderedDict(x=_Payload(marker)), src, _use_new_zipfile_serialization=False)
    assert main(["convert-weights", str(src), str(tmp_path / "o.safetensors")]) == 1
    assert "--trust-pickle" in capsys.readouterr().err
    assert main(["convert-weights", str(src), str(tmp_path / "o.safetensors"), "--trust-pickle"]) == 1
    assert "not on the allow-list" in capsys.readouterr().err
    assert not marker.exists()
