"""Grasp-net weights: read released checkpoints safely, convert them to safetensors, load them back.

The grasp stage reads **safetensors only** (:func:`load_net`): a safetensors file holds tensors and a
JSON header, and reading it cannot run code. Each file carries its :class:`~graspnet.netspec.NetSpec`
as ``__metadata__`` so it says which net to build. Everything else is converted once, up front, with
:func:`convert_weights` (``python -m pipeline convert-weights IN OUT [--trust-pickle]``):

- a **state dict** saved with ``torch.save(net.state_dict(), f)`` (zip or legacy format): read with
  ``torch.load(weights_only=True)``, torch's own restricted unpickler; no opt-in needed;
- a **safetensors** file (re-written with the spec in its metadata);
- a **whole pickled module**, as GR-ConvNet releases its checkpoints (``torch.save(net, f)``): unpickling
  can run arbitrary code, so it is an explicit opt-in (``trust_pickle=True`` / ``--trust-pickle``), and
  even then goes through :class:`RestrictedUnpickler`, which admits only the globals that release names.

The allow-list (:data:`ALLOWED_GLOBALS`), exactly the globals the GR-ConvNet Cornell RGB-D release's pickle
names (``../shared/models/grconvnet3-cornell-rgbd-ch16/SOURCE.md``), and why each is harmless:

- ``collections.OrderedDict``: the container of ``_parameters``, ``_buffers``, ``_modules`` and hooks;
- ``inference.models.grconvnet3.GenerativeResnet`` and ``ResidualBlock``: mapped to *our* classes in
  :mod:`graspnet.modeling.grconvnet` (same attribute names), so no upstream code is imported or needed;
- ``torch.FloatStorage``, ``torch.LongStorage``: storage dtypes (float32 weights, int64
  ``num_batches_tracked``); resolved to torch's inert ``StorageType`` dtype holders, as torch does;
- ``torch._utils._rebuild_tensor_v2``, ``torch._utils._rebuild_parameter``: build tensors and
  parameters over storages that torch's loader reads from the file;
- ``torch.nn.modules.batchnorm.BatchNorm2d``, ``torch.nn.modules.conv.Conv2d`` and ``ConvTranspose2d``,
  ``torch.nn.modules.dropout.Dropout``: the layer classes, built with ``__new__`` and given their state.

Any other global (``os.system``, ``builtins.eval``, ``torch.ByteStorage``, ...) raises
:class:`UnsafeCheckpointError` naming it, *before* it is imported or called. The check sits on the pickle
opcodes that name globals (``GLOBAL``, ``STACK_GLOBAL``, ``INST``; extension codes are refused), not only
in ``find_class``: torch's loaders subclass the given ``Unpickler`` and resolve every name containing
``Storage`` in their own ``find_class`` override without calling ours, so a ``find_class``-only check
would let any ``<module>.<X>Storage`` that names a storage type through. ``BUILD`` (state restore) is
admitted only on module and ``OrderedDict`` instances, so a pickle cannot set attributes on the allowed
classes or functions themselves (e.g. the ``__defaults__`` of ``_rebuild_tensor_v2``, process-wide).
Conversion then keeps only the tensors: it walks the unpickled module's ``_parameters`` and ``_buffers``
(no hooks run) and loads them into a fresh ``spec.build()``. Out of scope: a hostile pickle can still
exhaust memory (huge storages), as any file format that declares sizes can.

Both torch serialisation formats go through the same allow-list: the legacy one (the release's; the
pre-1.6 tar variant takes the same path, untested as current torch cannot write it) and the zip one
(``torch.save``'s default since 1.6). A module saved by a recent torch also holds a set
(``_non_persistent_buffers_set``); at protocol 2 (torch's default) the pickle names it as the global
``__builtin__.set``, which is not on the list, so such a file is refused naming it (at protocol 4 sets
have their own opcodes, and it loads). Re-save such a net's ``state_dict()`` instead, which needs no
opt-in. TorchScript archives are refused (``torch.load`` would hand them to ``torch.jit.load``).
"""

from __future__ import annotations

import collections
import dataclasses
import functools
import json
import os
import pickle
import re
import struct
import tarfile
import types
import warnings
import zipfile
from pathlib import Path
from typing import Any, Literal, NamedTuple

import torch
from torch import nn

from graspnet.netspec import CORNELL_RGBD_CH16, NetSpec

__all__ = [
    "ALLOWED_GLOBALS", "Converted", "RestrictedUnpickler", "UnsafeCheckpointError", "WeightsError",
    "convert_weights", "infer_spec", "load_net", "load_pickled_module", "spec_from_json",
]

CONVERT_HINT = "convert it first with python -m pipeline convert-weights IN OUT [--trust-pickle]"
TRUST_HINT = "pickled checkpoints can run code; pass --trust-pickle if you trust this file"

# (module, name) as the pickle spells them. The GR-ConvNet release's exact list (SOURCE.md).
ALLOWED_GLOBALS: tuple[tuple[str, str], ...] = (
    ("collections", "OrderedDict"),
    ("inference.models.grconvnet3", "GenerativeResnet"),
    ("inference.models.grconvnet3", "ResidualBlock"),
    ("torch", "FloatStorage"),
    ("torch", "LongStorage"),
    ("torch._utils", "_rebuild_parameter"),
    ("torch._utils", "_rebuild_tensor_v2"),
    ("torch.nn.modules.batchnorm", "BatchNorm2d"),
    ("torch.nn.modules.conv", "Conv2d"),
    ("torch.nn.modules.conv", "ConvTranspose2d"),
    ("torch.nn.modules.dropout", "Dropout"),
)


class WeightsError(ValueError):
    """A weights file that cannot be read, converted or loaded; the message says why and what to do."""


class UnsafeCheckpointError(WeightsError):
    """A pickle asks for something the allow-list does not admit (a global, or state on a non-module)."""


@functools.cache
def _allowed_objects() -> dict[tuple[str, str], Any]:
    """What each allowed ``(module, name)`` stands for: the upstream classes become ours."""
    from graspnet.modeling.grconvnet import GenerativeResnet, ResidualBlock

    table = {
        ("collections", "OrderedDict"): collections.OrderedDict,
        ("inference.models.grconvnet3", "GenerativeResnet"): GenerativeResnet,
        ("inference.models.grconvnet3", "ResidualBlock"): ResidualBlock,
        # What torch's own loaders resolve storage names to: an inert holder of a dtype.
        ("torch", "FloatStorage"): torch.serialization.StorageType("FloatStorage"),
        ("torch", "LongStorage"): torch.serialization.StorageType("LongStorage"),
        ("torch._utils", "_rebuild_parameter"): torch._utils._rebuild_parameter,
        ("torch._utils", "_rebuild_tensor_v2"): torch._utils._rebuild_tensor_v2,
        ("torch.nn.modules.batchnorm", "BatchNorm2d"): nn.BatchNorm2d,
        ("torch.nn.modules.conv", "Conv2d"): nn.Conv2d,
        ("torch.nn.modules.conv", "ConvTranspose2d"): nn.ConvTranspose2d,
        ("torch.nn.modules.dropout", "Dropout"): nn.Dropout,
    }
    if set(table) != set(ALLOWED_GLOBALS):  # pragma: no cover - the two lists are edited together
        raise AssertionError("ALLOWED_GLOBALS and the resolution table disagree")
    return table


def _check_global(module: Any, name: Any) -> None:
    if (module, name) not in ALLOWED_GLOBALS:
        allowed = ", ".join(f"{m}.{n}" for m, n in ALLOWED_GLOBALS)
        raise UnsafeCheckpointError(
            f"checkpoint names global '{module}.{name}', which is not on the allow-list of the GR-ConvNet "
            f"release ({allowed}); refusing to load it")


class RestrictedUnpickler(pickle._Unpickler):  # type: ignore[name-defined]
    """An unpickler that admits only :data:`ALLOWED_GLOBALS` (see the module docstring).

    Built on the pure-Python unpickler so that the check can sit on the opcodes themselves: ``GLOBAL``,
    ``STACK_GLOBAL`` and ``INST`` check ``(module, name)`` against the allow-list before calling
    ``self.find_class`` (which a subclass such as torch's ``UnpicklerWrapper`` may override); ``EXT1/2/4``
    (the copyreg extension registry) are refused; ``BUILD`` is admitted only on ``nn.Module`` and
    ``OrderedDict`` instances. :meth:`find_class` resolves allowed names without importing anything.
    """

    dispatch = dict(pickle._Unpickler.dispatch)  # type: ignore[attr-defined]

    def find_class(self, module: str, name: str) -> Any:
        _check_global(module, name)
        return _allowed_objects()[(module, name)]

    def _load_global(self) -> None:
        module = self.readline()[:-1].decode("utf-8")
        name = self.readline()[:-1].decode("utf-8")
        _check_global(module, name)
        self.append(self.find_class(module, name))

    def _load_stack_global(self) -> None:
        name = self.stack.pop()
        module = self.stack.pop()
        _check_global(module, name)
        self.append(self.find_class(module, name))

    def _load_inst(self) -> None:
        module = self.readline()[:-1].decode("ascii")
        name = self.readline()[:-1].decode("ascii")
        _check_global(module, name)
        self._instantiate(self.find_class(module, name), self.pop_mark())

    def _load_ext(self) -> None:
        raise UnsafeCheckpointError("checkpoint uses a pickle extension code (EXT opcode), which the "
                                    "GR-ConvNet release does not; refusing to load it")

    def _load_build(self) -> None:
        target = self.stack[-2]
        if not isinstance(target, (nn.Module, collections.OrderedDict)):
            raise UnsafeCheckpointError(
                f"checkpoint restores state on a {type(target).__name__} object ({target!r:.60}); only "
                "module and OrderedDict instances may receive state; refusing to load it")
        super().load_build()

    dispatch[pickle.GLOBAL[0]] = _load_global
    dispatch[pickle.STACK_GLOBAL[0]] = _load_stack_global
    dispatch[pickle.INST[0]] = _load_inst
    for _op in (pickle.EXT1, pickle.EXT2, pickle.EXT4):
        dispatch[_op[0]] = _load_ext
    dispatch[pickle.BUILD[0]] = _load_build
    del _op


def _restricted_load(file, **kwargs) -> Any:
    """``pickle.load`` through :class:`RestrictedUnpickler` (torch reads the legacy headers with it)."""
    return RestrictedUnpickler(file, **kwargs).load()


# What torch.load(pickle_module=...) needs of a pickle module: Unpickler (subclassed by torch), load, __name__.
_RESTRICTED_PICKLE = types.SimpleNamespace(__name__="graspnet.weights.restricted_pickle",
                                           Unpickler=RestrictedUnpickler, load=_restricted_load)


def _is_torchscript(path: Path) -> bool:
    if not zipfile.is_zipfile(path):
        return False
    with zipfile.ZipFile(path) as z:
        return any(n.rsplit("/", 1)[-1] == "constants.pkl" for n in z.namelist())


def _torchscript_refused(path: Path) -> WeightsError:
    return WeightsError(f"{path} is a TorchScript archive, which is not supported; save the net's "
                        "state_dict() with torch.save and convert that")


def _restricted_torch_load(path: Path) -> Any:
    if _is_torchscript(path):
        raise _torchscript_refused(path)
    with warnings.catch_warnings():
        # The pickle records the upstream classes' source; ours differ by design (same names and tensors).
        warnings.simplefilter("ignore", torch.serialization.SourceChangeWarning)
        # A ".safetensors" suffix would make torch.load read the file as safetensors; open it ourselves.
        with open(path, "rb") as f:
            return torch.load(f, map_location="cpu", weights_only=False, pickle_module=_RESTRICTED_PICKLE)


def load_pickled_module(path: str | os.PathLike, trust_pickle: bool = False) -> nn.Module:
    """The module pickled in a whole-module checkpoint (``torch.save(net, f)``), in eval mode.

    Refuses unless ``trust_pickle`` is True. Even then only :data:`ALLOWED_GLOBALS` are admitted (the
    GR-ConvNet release's upstream classes come back as :mod:`graspnet.modeling.grconvnet` classes); anything
    else raises :class:`UnsafeCheckpointError` naming the global, before it is imported or run. The
    module's non-tensor attributes are whatever the file says; :func:`convert_weights` keeps only tensors.
    """
    path = _existing(path)
    if not trust_pickle:
        raise WeightsError(f"{path}: {TRUST_HINT}")
    try:
        obj = _restricted_torch_load(path)
    except WeightsError:
        raise
    except Exception as exc:  # noqa: BLE001 - a corrupt or foreign file fails in many ways
        raise WeightsError(f"{path}: cannot unpickle it: {type(exc).__name__}: {exc}") from exc
    if not isinstance(obj, nn.Module):
        raise WeightsError(f"{path} holds a {type(obj).__name__}, not a pickled module")
    return obj.eval()


def infer_spec(module: nn.Module) -> NetSpec:
    """The :class:`NetSpec` of an unpickled GR-ConvNet release module.

    Architecture ``grconvnet3``; ``channel_size`` and the input channels from ``conv1``'s weight
    (4 -> depth + RGB, the Cornell / Jacquard RGB-D releases; 1 -> depth; 3 -> RGB); ``dropout`` from the
    module's ``dropout`` attribute (a bool or 0/1) and ``prob`` from ``dropout_pos.p``; input size 224,
    width scale 112 and angle sign -1 from :data:`~graspnet.netspec.CORNELL_RGBD_CH16` (the upstream
    loaders' conventions).
    """
    from graspnet.modeling.grconvnet import GenerativeResnet

    if not isinstance(module, GenerativeResnet):
        raise WeightsError(f"cannot infer a NetSpec for a {type(module).__name__}; pass one explicitly")
    conv1 = module._modules.get("conv1")
    weight = conv1._parameters.get("weight") if isinstance(conv1, nn.Module) else None
    if not isinstance(weight, torch.Tensor) or weight.dim() != 4:
        raise WeightsError("the pickled GenerativeResnet has no conv1 weight to infer its channels from")
    inputs = {4: ("depth", "rgb"), 1: ("depth",), 3: ("rgb",)}.get(int(weight.shape[1]))
    if inputs is None:
        raise WeightsError(f"the pickled GenerativeResnet reads {weight.shape[1]} input channels; pass a NetSpec "
                           "saying which they are")
    dropout = module.__dict__.get("dropout", False)
    drop = module._modules.get("dropout_pos")
    prob = drop.__dict__.get("p", 0.0) if isinstance(drop, nn.Dropout) else 0.0
    # The release stores the command-line flag as given: ``dropout`` is the int 1.
    if not (isinstance(dropout, int) and dropout in (0, 1)) or not isinstance(prob, (int, float)):
        raise WeightsError(f"the pickled GenerativeResnet's dropout attributes ({dropout!r}, p={prob!r}) are not "
                           "a 0/1 flag and a number")
    return dataclasses.replace(CORNELL_RGBD_CH16, inputs=inputs, channel_size=int(weight.shape[0]),
                               dropout=bool(dropout), prob=float(prob))


def _module_tensors(module: nn.Module) -> dict[str, torch.Tensor]:
    """Parameters and persistent buffers by state-dict name, read from the modules' dicts (no hooks run)."""
    out: dict[str, torch.Tensor] = {}
    seen: set[int] = set()

    def walk(m: Any, prefix: str) -> None:
        if not isinstance(m, nn.Module) or id(m) in seen:
            raise WeightsError(f"the pickled module tree is malformed at {prefix or 'the root'!r}")
        seen.add(id(m))
        d = m.__dict__
        skip = d.get("_non_persistent_buffers_set", set())
        items = list(d.get("_parameters", {}).items()) + [kv for kv in d.get("_buffers", {}).items() if kv[0] not in skip]
        for name, t in items:
            if t is None:
                continue
            if not isinstance(t, torch.Tensor):
                raise WeightsError(f"{prefix}{name} in the pickled module is a {type(t).__name__}, not a tensor")
            out[prefix + name] = t
        for name, child in d.get("_modules", {}).items():
            if child is not None:
                walk(child, f"{prefix}{name}.")

    walk(module, "")
    return out


def _matched(spec: NetSpec, tensors: dict[str, torch.Tensor], origin: str) -> dict[str, torch.Tensor]:
    """``tensors`` checked against ``spec.build()``'s state dict, in its order and dtypes, contiguous.

    Raises :class:`WeightsError` naming missing / unexpected keys, or the first key whose shape differs
    (with both shapes). A missing ``num_batches_tracked`` (checkpoints older than torch 0.4.1) becomes 0,
    as torch's BatchNorm loader does.
    """
    expected = spec.build().state_dict()
    tensors = dict(tensors)
    for key in expected:
        if key.endswith(".num_batches_tracked") and key not in tensors:
            tensors[key] = torch.zeros((), dtype=torch.long)
    missing = [k for k in expected if k not in tensors]
    unexpected = [k for k in tensors if k not in expected]
    if missing or unexpected:
        raise WeightsError(f"{origin} does not fit the {spec.arch} net of its spec ({spec.in_channels} input "
                           f"channels): missing {missing[:4]}{'...' if len(missing) > 4 else ''}, "
                           f"unexpected {unexpected[:4]}{'...' if len(unexpected) > 4 else ''}")
    out = {}
    for key, ref in expected.items():
        t = tensors[key]
        if tuple(t.shape) != tuple(ref.shape):
            raise WeightsError(f"{origin}: tensor {key!r} has shape {tuple(t.shape)}, but the {spec.arch} net of "
                               f"its spec expects {tuple(ref.shape)}")
        if t.is_floating_point() and not bool(torch.isfinite(t).all()):
            raise WeightsError(f"{origin}: tensor {key!r} holds NaN or infinite values")
        out[key] = t.detach().to(device="cpu", dtype=ref.dtype).contiguous().clone()
    return out


def _is_safetensors(path: Path) -> bool:
    """A safetensors file: an 8-byte little-endian header length, then a JSON object of that length."""
    size = path.stat().st_size
    with open(path, "rb") as f:
        head = f.read(9)
    if len(head) < 9:
        return False
    (n,) = struct.unpack("<Q", head[:8])
    return 2 <= n <= size - 8 and head[8:9] == b"{"


def _read_safetensors(path: Path) -> tuple[dict[str, torch.Tensor], dict[str, str] | None]:
    from safetensors import SafetensorError, safe_open

    try:
        with safe_open(str(path), framework="pt", device="cpu") as f:
            return {k: f.get_tensor(k) for k in f.keys()}, f.metadata()
    except SafetensorError as exc:
        raise WeightsError(f"{path} is not a readable safetensors file: {exc}") from None


def _existing(path: str | os.PathLike) -> Path:
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"{p}: no such weights file")
    return p


def spec_from_json(text: str) -> NetSpec:
    """A :class:`NetSpec` from a JSON object of its fields (the others keep their defaults)."""
    try:
        d = json.loads(text)
        if not isinstance(d, dict):
            raise ValueError("not a JSON object")
        if "inputs" in d:
            d["inputs"] = tuple(d["inputs"])
        return NetSpec(**d)
    except (ValueError, TypeError) as exc:
        raise WeightsError(f"bad NetSpec JSON {text!r}: {exc}") from None


class Converted(NamedTuple):
    """What :func:`convert_weights` wrote."""

    path: Path
    spec: NetSpec
    n_tensors: int
    source: Literal["pickled module", "state dict", "safetensors"]


def _sniff(path: Path) -> Literal["safetensors", "torchscript", "torch zip", "torch legacy", "unknown"]:
    """The file's format, from its first bytes (and, for zip archives, their member names)."""
    if _is_safetensors(path):
        return "safetensors"
    if zipfile.is_zipfile(path):
        return "torchscript" if _is_torchscript(path) else "torch zip"
    with open(path, "rb") as f:
        head = f.read(2)
    # The legacy format starts with a pickled magic number (PROTO opcode, then the protocol); the
    # pre-1.6 tar variant is a tar archive.
    if (len(head) == 2 and head[0] == pickle.PROTO[0] and 2 <= head[1] <= pickle.HIGHEST_PROTOCOL) or tarfile.is_tarfile(path):
        return "torch legacy"
    return "unknown"


def _read_source(src: Path, spec: NetSpec | None, trust_pickle: bool):
    kind = _sniff(src)
    if kind == "safetensors":
        tensors, metadata = _read_safetensors(src)
        if spec is None:
            try:
                spec = NetSpec.from_metadata(metadata)
            except (ValueError, TypeError, KeyError) as exc:
                raise WeightsError(f"{src}: {exc}; pass a NetSpec") from None
        return tensors, spec, "safetensors"
    if kind == "torchscript":
        raise _torchscript_refused(src)
    if kind == "unknown":
        raise WeightsError(f"{src} is not a torch checkpoint or a safetensors file")
    try:
        obj = torch.load(src, map_location="cpu", weights_only=True)
    except Exception as exc:  # noqa: BLE001 - any refusal or failure of the safe reader
        # weights_only refuses whole modules (their classes are globals) and the pre-1.6 tar format.
        named = re.search(r"Unsupported global: GLOBAL (\S+)", str(exc))
        what = f"it names {named.group(1)}" if named else f"{type(exc).__name__}: {str(exc).splitlines()[0][:200]}"
        if not trust_pickle:
            raise WeightsError(f"{src} is not a plain state dict ({what}); {TRUST_HINT}") from None
        module = load_pickled_module(src, trust_pickle=True)
        return _module_tensors(module), spec or infer_spec(module), "pickled module"
    if not (isinstance(obj, dict) and obj and all(isinstance(k, str) and isinstance(v, torch.Tensor) for k, v in obj.items())):
        raise WeightsError(f"{src} holds a {type(obj).__name__}, not a state dict of named tensors")
    if spec is None:
        raise WeightsError(f"{src} is a state dict, which does not say which net it belongs to; pass a NetSpec "
                           "(--spec '{\"arch\": ..., \"inputs\": [...], ...}' on the command line)")
    return obj, spec, "state dict"


def convert_weights(src: str | os.PathLike, dst: str | os.PathLike, spec: NetSpec | None = None,
                    trust_pickle: bool = False) -> Converted:
    """Write the weights in ``src`` to ``dst`` as safetensors with ``spec.to_metadata()`` as metadata.

    ``src`` may be a safetensors file, a state dict saved with ``torch.save`` (read with
    ``weights_only=True``; no opt-in) or a whole pickled GR-ConvNet module (needs ``trust_pickle``; read
    with :func:`load_pickled_module`). ``spec`` defaults to the source's own: a safetensors file's
    metadata, or for a pickled release module :func:`infer_spec`; a bare state dict needs one. The
    tensors must fit ``spec.build()`` exactly (same keys, same shapes, checked before anything is
    written); they are written contiguous, in the net's dtypes, BatchNorm running statistics and
    ``num_batches_tracked`` included. ``dst`` is written to a temporary name and then renamed. A
    safetensors source's ``graspgen.train_categories`` is kept; other sources have none (their training
    data is unknown).

    Raises :class:`WeightsError` (:class:`UnsafeCheckpointError` for a refused pickle) with the reason
    and what to do, or ``FileNotFoundError`` when ``src`` does not exist.
    """
    from graspnet.header import TRAIN_CATEGORIES_KEY, canonical, read_metadata, write_atomic

    src_path = _existing(src)
    tensors, spec, source = _read_source(src_path, spec, trust_pickle)
    tensors = _matched(spec, tensors, str(src_path))
    metadata = spec.to_metadata()
    if source == "safetensors":  # a re-converted file keeps what it says it trained on
        kept = read_metadata(src_path) or {}
        metadata.update({k: kept[k] for k in (TRAIN_CATEGORIES_KEY,) if k in kept})
    dst_path = write_atomic(canonical(tensors, metadata), dst)
    return Converted(dst_path, spec, len(tensors), source)


def load_net(path: str | os.PathLike) -> tuple[nn.Module, NetSpec]:
    """The grasp net in a safetensors file written by :func:`convert_weights`, in eval mode, and its spec.

    Reads safetensors only (nothing here unpickles). Raises :class:`WeightsError` when the file is not
    safetensors (with the hint to convert it), carries no ``graspgen.netspec`` metadata, or its tensors
    do not fit ``spec.build()`` (naming the first mismatching key and both shapes);
    ``FileNotFoundError`` when there is no such file.
    """
    p = _existing(path)
    if not _is_safetensors(p):
        raise WeightsError(f"{p} is not a safetensors file (the grasp stage reads safetensors only); {CONVERT_HINT}")
    tensors, metadata = _read_safetensors(p)
    try:
        spec = NetSpec.from_metadata(metadata)
    except json.JSONDecodeError as exc:
        raise WeightsError(f"{p}: its graspgen.netspec metadata is not valid JSON ({exc})") from None
    except (ValueError, TypeError, KeyError) as exc:
        raise WeightsError(f"{p}: {exc}") from None
    tensors = _matched(spec, tensors, str(p))
    net = spec.build()
    net.load_state_dict(tensors, strict=True)
    return net.eval(), spec
