"""Checks across stages, run before any work (``python -m pipeline check`` and every ``run``).

Each section of the params is validated on its own when it is built (unknown keys, ranges). What only the
combination decides is checked here, so a configuration that cannot work fails at start, naming its keys,
instead of an hour into a run:

- each stage's own rules, from its :meth:`pipeline.stage.Stage.check` hook, which sees its config, every
  stage's config (for rules across stages) and the environment: a render backend that draws no masks with a
  ground backend that needs them, a chat server without its model name or key, ...;
- a model path of a selected backend that does not exist, or, when runs are offline (``HF_HUB_OFFLINE``, as
  ``make`` and the CLI set it), a hub id that is not in the local hub cache (fetch it first: ``make
  fetch``); a field marked :data:`NOT_A_PATH`, such as a chat server's model name, is never read as either;
- ``device: cuda`` asked for where torch sees no CUDA device.

Only the backends a stage has selected are checked for paths and devices: a bad path under an unused
backend's section is left alone. This module names no backend: which backend needs what is the stages'.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, fields, is_dataclass
from pathlib import Path
from typing import Any

# config fields that name a model file or folder
PATH_FIELDS = frozenset({"model", "weights", "model_path", "detector", "segmenter", "part_model", "depth_model",
                         "clip_model", "sam_model"})
# dataclass field metadata for a field named like a path that holds a name another program resolves: a chat
# server's model name is whatever the server calls it (llama.cpp: its GGUF file, "/models/m-Q8_0.gguf";
# vLLM: the folder it was started with), a path on that server's machine if anywhere, not on this one
NOT_A_PATH = {"path": False}


@dataclass(frozen=True)
class Problem:
    keys: tuple[str, ...]  # the params keys involved, e.g. ("render.backend", "ground.backend")
    message: str

    def __str__(self) -> str:
        return f"{' + '.join(self.keys)}: {self.message}"


def looks_like_path(value: str) -> bool:
    """A local path rather than a hub id ("org/name"): absolute, relative with ./ or ../, ~, or existing."""
    return value.startswith(("/", "./", "../", "~")) or value.count("/") > 1 or Path(value).suffix in (
        ".safetensors", ".gguf", ".bin", ".pt", ".pth", ".onnx")


def _selected_sections(stage: str, config: Any) -> Iterable[tuple[str, Any, bool]]:
    """(key prefix, dataclass, loaded) of the parts of a stage config in use: the top level, and the
    sub-sections that belong to the selected backend (a field named like the backend, or like a part of its
    name: ``owlv2-sam`` selects ``owlv2`` and ``sam``) or to no backend at all (e.g. ``render.depth``).
    ``loaded``: the section's models are surely loaded (the top level, the backend's own sections, and the
    backend-less ones under a backend that loads models: ``ground.clipseg`` under ``owlv2-sam``)."""
    from stages import get_stage

    backend = getattr(config, "backend", None)
    yield stage, config, True
    if not is_dataclass(config):
        return
    names = _name_parts(backend) if backend else set()
    backends = _backend_names(stage)
    loads = backend in get_stage(stage).model_backends
    for f in fields(config):
        value = getattr(config, f.name)
        if not is_dataclass(value):
            continue
        if f.name in backends and f.name not in names:
            continue  # another backend's settings
        yield f"{stage}.{f.name}", value, f.name in names or loads


def _backend_names(stage: str) -> set[str]:
    from stages import get_stage

    reg = get_stage(stage).backends
    if reg is None:
        return set()
    parts: set[str] = set()
    for name in reg.names():
        parts |= _name_parts(name)
    return parts


def _name_parts(backend: str) -> set[str]:
    """The section names a backend name selects: itself, its dash-separated parts and their runs joined by
    underscores (``grounding-dino-sam`` selects ``grounding_dino``, ``sam``, ``grounding_dino_sam``, ...)."""
    words = backend.replace("+", "-").split("-")
    runs = {"_".join(words[i:j]) for i in range(len(words)) for j in range(i + 1, len(words) + 1)}
    return {backend} | runs


def _paths(prefix: str, config: Any) -> Iterable[tuple[str, str]]:
    for f in fields(config):
        value = getattr(config, f.name)
        if f.name in PATH_FIELDS and f.metadata.get("path", True) and isinstance(value, str) and value:
            yield f"{prefix}.{f.name}", value


def _devices(prefix: str, config: Any) -> Iterable[tuple[str, str]]:
    for f in fields(config):
        value = getattr(config, f.name)
        if f.name == "device" and isinstance(value, str):
            yield f"{prefix}.{f.name}", value


def cross_checks(configs: Mapping[str, Any], environ: Mapping[str, str] = os.environ,
                 cuda_available: Callable[[], bool] | None = None, root: Path | None = None) -> list[Problem]:
    """Every problem of this combination of stage configs (by section name), in a stable order."""
    from stages import get_stage

    problems: list[Problem] = []
    for stage, config in configs.items():
        problems += get_stage(stage).check(config, configs, environ)
    wants_cuda = []
    for stage, config in configs.items():
        for prefix, section, loaded in _selected_sections(stage, config):
            if not is_dataclass(section):
                continue
            for key, value in _paths(prefix, section):
                if looks_like_path(value) or _resolve(value, root).exists():
                    if not _resolve(value, root).exists():
                        problems.append(Problem((key,), f"{value} does not exist"))
                elif loaded and _offline(environ) and not _in_hub_cache(value, getattr(section, "revision", None)):
                    problems.append(Problem((key,), f"{value} is a hub id that is not in the hub cache, and runs "
                                                    f"are offline (HF_HUB_OFFLINE): fetch it first, make fetch "
                                                    f"MODEL={value}, or name a local folder"))
            wants_cuda += [key for key, value in _devices(prefix, section) if value.startswith("cuda")]
    if wants_cuda:
        available = cuda_available or _cuda_available
        if not available():
            problems.append(Problem(tuple(wants_cuda), "asks for CUDA, and torch sees no CUDA device here "
                                                       "(use device: auto or cpu)"))
    return problems


def _offline(environ: Mapping[str, str]) -> bool:
    return environ.get("HF_HUB_OFFLINE", "").strip().lower() in ("1", "true", "yes", "on")


def _in_hub_cache(repo_id: str, revision: str | None) -> bool:
    """Whether the local hub cache holds a snapshot of ``repo_id`` (at ``revision``, else its main ref)."""
    try:
        from huggingface_hub import snapshot_download
        from huggingface_hub.errors import LocalEntryNotFoundError
    except ImportError:  # pragma: no cover - a dependency of transformers
        return True  # nothing to look in: the backend's own loading reports it
    try:
        snapshot_download(repo_id, revision=revision or None, local_files_only=True)
    except LocalEntryNotFoundError:
        return False
    except ValueError:  # not a valid repo id: the backend's own loading says what is wrong with it
        return True
    return True


def _resolve(value: str, root: Path | None) -> Path:
    path = Path(value).expanduser()
    if path.is_absolute() or path.exists() or root is None:
        return path
    return root / path  # paths relative to the repository (the shipped weights)


def _cuda_available() -> bool:
    try:
        import torch
    except ImportError:
        return False
    return bool(torch.cuda.is_available())
