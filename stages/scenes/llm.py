"""What the LLM scenes backends share: the prompt files, the requests, strict checking and one repair.

A request asks a chat model for one scene in the reply form of ``schemas/scene_reply.schema.json``:

- the system message is the paper's Table 1 steps (``prompts/llm/<version>/``), joined in order;
- ``prompt.few_shot`` example turns follow, each a request and a template scene as the reply, drawn from
  the catalog with the sample's generator (so examples vary across samples but a sample's prompt is fixed);
- the last user message asks for ``n`` objects (drawn in ``[min_objects, max_objects]``) in a setting
  drawn from the version's themes, on a surface from the catalog.

Every reply goes through :func:`stages.scenes.reply.parse_reply`. A refused reply gets one repair turn
(the reply and its problems are sent back, ``prompt.repair``); a reply refused again becomes a reject
that keeps the reason and the raw reply. A :class:`ChatModel` only turns messages into text: the
``openai`` and ``transformers`` backends implement it; caching and retries are theirs.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import yaml

from domain.catalog import PROMPTS_DIR
from pipeline.config import require
from stages.scenes.record import SceneError
from stages.scenes.reply import SCHEMA_PATH as REPLY_SCHEMA_PATH, parse_reply, reply_errors

LLM_PROMPTS_DIR = PROMPTS_DIR / "llm"
RAW_REPLY_CHARS = 4000  # how much of a refused reply a reject's detail keeps (the request cache keeps all)


@dataclass(frozen=True)
class PromptParams:
    """Which prompt the LLM backends send (``scenes.prompt``)."""

    version: str = "scene-v1"  # a folder under prompts/llm/
    few_shot: int = 2  # example (request, reply) turns drawn from the catalog per sample
    repair: bool = True  # one repair turn for a refused reply

    def __post_init__(self) -> None:
        require(bool(self.version) and "/" not in self.version and not self.version.startswith("."),
                "version", f"must name a folder under prompts/llm/, got {self.version!r}")
        require(0 <= self.few_shot <= 8, "few_shot", f"must be in [0, 8], got {self.few_shot}")


@dataclass(frozen=True)
class PromptSet:
    """One prompt version, loaded from ``prompts/llm/<version>/manifest.yaml``."""

    version: str
    system: str
    request: str
    repair: str
    themes: tuple[str, ...]
    fingerprint: str  # "<version>@<sha256[:12] of every file and of the reply schema>"

    @classmethod
    def load(cls, version: str, root: Path = LLM_PROMPTS_DIR) -> "PromptSet":
        folder = Path(root) / version
        manifest_path = folder / "manifest.yaml"
        if not manifest_path.is_file():
            known = sorted(p.name for p in Path(root).iterdir() if (p / "manifest.yaml").is_file()) if Path(root).is_dir() else []
            raise ValueError(f"scenes.prompt.version: no prompt '{version}' in {root} (have: {', '.join(known) or 'none'})")
        manifest = yaml.safe_load(manifest_path.read_text())
        if manifest.get("version") != version:
            raise ValueError(f"{manifest_path}: version {manifest.get('version')!r} != folder name {version!r}")
        digest = hashlib.sha256()
        texts: dict[str, str] = {}

        def read(name: str) -> str:
            path = folder / name
            if not path.is_file():
                raise ValueError(f"{manifest_path}: names {name}, which does not exist")
            text = path.read_text()
            digest.update(name.encode() + b"\0" + text.encode() + b"\0")
            texts[name] = text
            return text

        try:
            steps = [read(s).strip() for s in manifest["steps"]]
            request, repair = read(manifest["request"]).strip(), read(manifest["repair"]).strip()
            themes = yaml.safe_load(read(manifest["themes"]))["themes"]
        except (KeyError, TypeError) as exc:
            raise ValueError(f"{manifest_path}: missing entry {exc}") from None
        digest.update(REPLY_SCHEMA_PATH.read_bytes())
        for slot in ("{n_objects}", "{theme}", "{surface}"):
            if slot not in request:
                raise ValueError(f"{folder / manifest['request']}: the request template lacks the slot {slot}")
        if "{errors}" not in repair:
            raise ValueError(f"{folder / manifest['repair']}: the repair template lacks the slot {{errors}}")
        if not themes:
            raise ValueError(f"{folder / manifest['themes']}: no themes")
        return cls(version, "\n\n".join(steps), request, repair, tuple(str(t) for t in themes),
                   f"{version}@{digest.hexdigest()[:12]}")

    def request_text(self, n_objects: int, theme: str, surface: str) -> str:
        return self.request.format(n_objects=n_objects, theme=theme, surface=surface)

    def repair_text(self, errors: str) -> str:
        return self.repair.format(errors=errors)


def scene_to_reply(scene: dict[str, Any]) -> dict[str, Any]:
    """A scene record (e.g. a template scene) in the reply form the prompt asks for."""
    return {
        "description": scene["description"],
        "surface": scene["surface"],
        "objects": [{"name": o["name"], "phrase": o["phrase"], "parts": list(o["parts"])} for o in scene["objects"]],
        "instructions": [{"text": i["text"], "object_index": int(i["object_index"]), "part": i["part"],
                          "level": i["level"]} for i in scene["instructions"]],
    }


@dataclass(frozen=True)
class Request:
    """One chat request: the sample it is for, which attempt (0 = first, 1 = repair), the messages, a seed."""

    sample_id: str
    attempt: int
    messages: tuple[dict[str, str], ...]
    seed: int


@dataclass(frozen=True)
class Completion:
    text: str
    finish: str | None = None  # "stop", "length", ... as the model reports it


class RequestRefused(Exception):
    """The model refused this one request for good (e.g. HTTP 400: the prompt is too long); the sample is
    rejected with the reason. Anything transient is retried by the ChatModel, then raised as another error
    so the chunk is not written and a rerun asks again."""

    def __init__(self, reason: str, detail: str):
        super().__init__(f"{reason}: {detail}")
        self.reason, self.detail = reason, detail


class ChatModel(Protocol):
    model: str  # what goes into the scene's ``model`` field

    def complete(self, requests: Sequence[Request]) -> list[Completion | RequestRefused]:
        """One completion (or a refusal) per request, in order."""


@dataclass
class _Pending:
    row: dict
    request: Request
    replies: list[str] = field(default_factory=list)


class LLMScenes:
    """A scenes backend on top of a :class:`ChatModel` (see the module docstring)."""

    name: str

    def __init__(self, name: str, chat: ChatModel, config, prompt: PromptParams | None = None, examples=None):
        from domain.catalog import load_catalog
        from stages.scenes.template import DEFAULT_TEMPLATES, Templates, TemplateBackend

        self.name = name
        self.chat = chat
        self.model = chat.model
        self.config = config
        self.params = prompt if prompt is not None else config.prompt
        self.prompts = PromptSet.load(self.params.version)
        self.prompt = self.prompts.fingerprint
        # few-shot examples: template scenes from the catalog, not limited to one side of the split
        self.examples = examples if examples is not None else TemplateBackend(
            load_catalog(), Templates.load(DEFAULT_TEMPLATES), config.min_objects, config.max_objects,
            config.extra_part_instruction, balance=None)
        self.surfaces = tuple(self.examples.catalog.surface_phrases)

    def keep_requests(self, folder: Path) -> None:
        """Keep every answered request under ``folder`` (when the chat model has a request cache)."""
        if hasattr(self.chat, "use_cache"):
            self.chat.use_cache(folder)

    # --- requests ----------------------------------------------------------------------------------------
    def first_request(self, sample_id: str, rng: np.random.Generator) -> Request:
        c = self.config
        messages = [{"role": "system", "content": self.prompts.system}]
        for _ in range(self.params.few_shot):
            example = self._example(rng)
            messages.append({"role": "user", "content": self.prompts.request_text(
                len(example["objects"]), self.prompts.themes[int(rng.integers(len(self.prompts.themes)))],
                example["surface"])})
            messages.append({"role": "assistant", "content": json.dumps(scene_to_reply(example), ensure_ascii=False)})
        n = int(rng.integers(c.min_objects, c.max_objects + 1))
        theme = self.prompts.themes[int(rng.integers(len(self.prompts.themes)))]
        surface = self.surfaces[int(rng.integers(len(self.surfaces)))]
        messages.append({"role": "user", "content": self.prompts.request_text(n, theme, surface)})
        return Request(sample_id, 0, tuple(messages), int(rng.integers(2**31 - 1)))

    def _example(self, rng: np.random.Generator) -> dict[str, Any]:
        """A few-shot example: a template scene that the strict checker accepts as a reply (an example the
        checker would refuse would teach the model to be refused)."""
        for _ in range(20):
            example = self.examples.generate(-1, rng)
            try:
                parse_reply(json.dumps(scene_to_reply(example)))
            except SceneError:
                continue
            return example
        raise RuntimeError("the template backend produced 20 scenes in a row that parse_reply refuses")

    def repair_request(self, first: Request, reply: str, errors: str) -> Request:
        messages = (*first.messages, {"role": "assistant", "content": reply},
                    {"role": "user", "content": self.prompts.repair_text(errors)})
        return Request(first.sample_id, 1, messages, first.seed)

    # --- one chunk -----------------------------------------------------------------------------------------
    def generate_batch(self, rows: Sequence[dict], rngs: Sequence[np.random.Generator]) -> list[dict | Exception]:
        """A scene record, or the SceneError / RequestRefused that rejects it, per row (in order)."""
        pending = [_Pending(row, self.first_request(row["id"], rng)) for row, rng in zip(rows, rngs)]
        results: list[dict | Exception | None] = [None] * len(rows)
        todo = list(range(len(rows)))
        for attempt in range(2 if self.params.repair else 1):
            if not todo:
                break
            answers = self.chat.complete([pending[i].request for i in todo])
            retry = []
            for i, answer in zip(todo, answers):
                if isinstance(answer, RequestRefused):
                    results[i] = answer
                    continue
                p = pending[i]
                p.replies.append(answer.text)
                try:
                    results[i] = parse_reply(answer.text)
                except SceneError as exc:
                    if attempt == 0 and self.params.repair:
                        problems = "\n".join(f"- {e}" for e in reply_errors(answer.text)) or f"- {exc}"
                        p.request = self.repair_request(p.request, answer.text, problems)
                        retry.append(i)
                    else:
                        results[i] = _with_replies(exc, p.replies)
                    continue
            todo = retry
        return results  # type: ignore[return-value]


def _with_replies(exc, replies: list[str]):
    """The SceneError of a refused sample, its detail extended with the raw replies (capped)."""
    shown = " | ".join(f"reply {k + 1}: {r[:RAW_REPLY_CHARS]!r}" for k, r in enumerate(replies))
    suffix = f" (after {len(replies) - 1} repair)" if len(replies) > 1 else ""
    return SceneError(exc.reason, f"{exc.detail}{suffix} || {shown}")
