"""Stage 1, scenes: scene descriptions, object lists, part lists and grasp instructions.

Backends (``scenes.backend``):

- ``template``: offline; catalog + templates in ``prompts/``;
- ``openai``: any OpenAI-compatible chat-completions server (``scenes.openai``, stages/scenes/openai_chat.py);
- ``transformers``: a local causal LM, optionally grammar-constrained (``scenes.transformers``,
  stages/scenes/hf_chat.py).

The LLM backends send the prompt ``scenes.prompt.version`` (``prompts/llm/<version>/``) and check every
reply strictly with :func:`parse_reply` (one repair turn, then a reject that keeps the raw reply). Every
record, from any backend, is checked again by :func:`validate_scene`, so malformed output becomes a
reject with a reason instead of a crash. A scene's ``prompt`` field names the prompt fingerprint.

The record's contract (:class:`SceneError`, :func:`validate_scene`, :data:`MAX_OBJECTS`) is in
stages/scenes/record.py, the reply checker in stages/scenes/reply.py; this package re-exports both.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

import schemas
from pipeline.checks import Problem
from pipeline.config import require
from pipeline.ids import sample_id
from pipeline.registry import Registry
from pipeline.chunk import ChunkContext, Reject
from pipeline.stage import Stage
from stages.scenes.hf_chat import TransformersParams
from stages.scenes.llm import PromptParams, RequestRefused
from stages.scenes.openai_chat import OpenAIParams
from stages.scenes.record import MAX_OBJECTS, SceneError, validate_scene
from stages.scenes.reply import parse_reply, reply_errors

BACKENDS = Registry("scenes")


@dataclass(frozen=True)
class BalanceParams:
    """How the ``template`` backend keeps base images plentiful without leaking new categories.

    The catalog's categories are on the sides the base/new rule gives them (:mod:`domain.catalog.sides`:
    LVIS v1 train image counts, ``split.base_fraction`` of the catalog's categories base), fixed before any
    scene is drawn and the same in every run. A scene is a base scene with probability ``base_scenes``: all
    its objects are of base categories. Otherwise it holds exactly one object of a new category among base
    ones, so about ``base_scenes`` of the images are base (the split stage's image rule) and every new
    category is seen in new images only.
    """

    enabled: bool = True
    base_scenes: float = 0.7

    def __post_init__(self) -> None:
        require(0.0 <= self.base_scenes <= 1.0, "base_scenes", f"must be in [0, 1], got {self.base_scenes}")


@dataclass(frozen=True)
class ScenesConfig:
    backend: str = "template"
    num_scenes: int = 300
    min_objects: int = 2
    max_objects: int = 5
    extra_part_instruction: float = 0.5  # chance of a part-level instruction for a part other than the first
    balance: BalanceParams = field(default_factory=BalanceParams)  # template backend only
    prompt: PromptParams = field(default_factory=PromptParams)  # LLM backends
    openai: OpenAIParams = field(default_factory=OpenAIParams)
    transformers: TransformersParams = field(default_factory=TransformersParams)

    def __post_init__(self) -> None:
        require(1 <= self.num_scenes <= 100_000_000, "num_scenes", f"must be in [1, 1e8], got {self.num_scenes}")
        require(1 <= self.min_objects <= MAX_OBJECTS, "min_objects", f"must be in [1, {MAX_OBJECTS}], got {self.min_objects}")
        require(
            self.min_objects <= self.max_objects <= MAX_OBJECTS,
            "max_objects",
            f"must be in [min_objects={self.min_objects}, {MAX_OBJECTS}], got {self.max_objects}",
        )
        require(0.0 <= self.extra_part_instruction <= 1.0, "extra_part_instruction", "must be in [0, 1]")


class SceneBackend(Protocol):
    """One scene per sample (``generate``), or a chunk at once (``generate_batch``, preferred when present:
    the LLM backends batch and send requests concurrently)."""

    name: str
    model: str | None
    prompt: str | None  # the prompt fingerprint (LLM backends) or None

    def generate(self, index: int, rng: np.random.Generator) -> dict[str, Any]:
        """Return ``{description, surface, objects, instructions}`` (see schemas.SCENES) or raise SceneError."""


class ScenesStage(Stage):
    name = "scenes"
    model_backends = frozenset({"transformers"})  # Ray: actors that hold the LLM
    globals_read = ("seed", "chunk_size")
    sections_read = ("split",)  # split.base_fraction: the sides the template backend balances by
    upstream = None
    config_cls = ScenesConfig
    schema = schemas.SCENES
    code = ("stages/__init__.py", "stages/scenes", "prompts/catalog.yaml", "prompts/materials.yaml",
            "prompts/templates.yaml", "prompts/lvis_v1_categories.tsv", "prompts/llm")
    backends = BACKENDS

    @classmethod
    def check(cls, config: ScenesConfig, configs: Mapping[str, Any], environ: Mapping[str, str]) -> list[Problem]:
        """The ``openai`` backend needs the model's name (any non-blank text: it is the server's name for the
        model, not checked as a path), and the key's variable set when it names one."""
        problems: list[Problem] = []
        if config.backend != "openai":
            return problems
        if not config.openai.model.strip():
            problems.append(Problem(("scenes.openai.model",), "name the model the server serves"))
        env = config.openai.api_key_env
        if env and not environ.get(env):
            problems.append(Problem(("scenes.openai.api_key_env",),
                                    f"the environment variable {env} is not set (or api_key_env: null for a server "
                                    "without keys)"))
        return problems

    def setup(self) -> None:
        # a stage built without its sections (a test) gets the split section's defaults
        self.backend = BACKENDS.create(self.config.backend, self.config, self.sections.get("split"))
        if self.out_dir is not None and hasattr(self.backend, "keep_requests"):
            self.backend.keep_requests(self.out_dir / "requests")  # the openai backend's request cache

    def source_rows(self) -> list[dict]:
        return [{"id": sample_id(self.run.seed, i), "index": i} for i in range(self.config.num_scenes)]

    def _scenes(self, rows: list[dict], ctx: ChunkContext) -> list[dict | Exception]:
        if hasattr(self.backend, "generate_batch"):
            return self.backend.generate_batch(rows, [ctx.rng(row["id"]) for row in rows])
        out: list[dict | Exception] = []
        for row in rows:
            try:
                out.append(self.backend.generate(row["index"], ctx.rng(row["id"])))
            except SceneError as exc:
                out.append(exc)
        return out

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        for row, scene in zip(rows, self._scenes(rows, ctx), strict=True):
            if isinstance(scene, (SceneError, RequestRefused)):
                yield Reject(row["id"], scene.reason, scene.detail)
                continue
            why = validate_scene(scene)
            if why is not None:
                yield Reject(row["id"], "invalid_scene", why)
                continue
            yield {
                "id": row["id"],
                "index": row["index"],
                "description": scene["description"],
                "surface": scene.get("surface"),
                "objects": scene["objects"],
                "instructions": scene["instructions"],
                "backend": self.backend.name,
                "model": self.backend.model,
                "prompt": getattr(self.backend, "prompt", None),
            }


# every factory takes the scenes config and the split section (None: its defaults); only the template
# backend reads the latter (split.base_fraction)
@BACKENDS.register("template")
def _template(config: ScenesConfig, split=None):
    from domain.catalog import DEFAULT_BASE_FRACTION
    from stages.scenes.template import TemplateBackend

    return TemplateBackend.from_config(config, split.base_fraction if split is not None else DEFAULT_BASE_FRACTION)


@BACKENDS.register("openai")
def _openai(config: ScenesConfig, split=None):
    from stages.scenes.llm import LLMScenes
    from stages.scenes.openai_chat import OpenAIChat

    return LLMScenes("openai", OpenAIChat(config.openai), config)


@BACKENDS.register("transformers")
def _transformers(config: ScenesConfig, split=None):
    from stages.scenes.hf_chat import TransformersChat
    from stages.scenes.llm import LLMScenes

    return LLMScenes("transformers", TransformersChat(config.transformers), config)


__all__ = ["BACKENDS", "MAX_OBJECTS", "BalanceParams", "SceneError", "ScenesConfig", "ScenesStage",
           "parse_reply", "reply_errors", "validate_scene"]


STAGE = ScenesStage
