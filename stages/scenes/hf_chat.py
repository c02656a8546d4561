"""The ``transformers`` scenes backend: a local causal LM (a model folder, or a GGUF file in it), batched
generation, optionally constrained to the reply schema with xgrammar.

- ``transformers.model``: a local folder (``from_pretrained`` with ``local_files_only``); with
  ``gguf_file`` the weights and tokenizer come from that GGUF file in the folder (needs ``gguf`` and
  ``accelerate``).
- ``device: auto`` takes CUDA when present, else the CPU; ``dtype: auto`` is bfloat16 on CUDA and
  float32 on the CPU (float16 matmuls are slow or missing there).
- Prompts go through the tokenizer's chat template when it has one; a base model without one gets the
  turns as plain "System/User/Assistant" text.
- ``constrained: true`` compiles the reply schema into a grammar once per run
  (``xgrammar.GrammarCompiler.compile_json_schema``) and masks every step's logits with it, so the reply
  is valid JSON of that schema unless ``max_new_tokens`` cuts it off. Valid JSON is not a usable scene:
  every reply is still checked by ``parse_reply``.
- Seeding: before each batch the torch generator is seeded from the batch's request seeds, so a chunk
  gives the same replies on every run with the same batches (sampling in a batch depends on the batch,
  so this backend resumes per chunk; it has no request cache).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from pipeline.config import require
from stages.scenes.llm import Completion, Request
from stages.scenes.reply import reply_schema


@dataclass(frozen=True)
class TransformersParams:
    """``scenes.transformers``: which local model, where it runs, how it samples."""

    model: str | None = None  # local model folder; required
    gguf_file: str | None = None  # a GGUF file inside ``model``
    device: str = "auto"  # auto | cpu | cuda | cuda:N
    dtype: str = "auto"  # auto | float32 | bfloat16 | float16
    batch_size: int = 8
    max_new_tokens: int = 768
    temperature: float = 0.8  # 0 = greedy
    top_p: float = 0.95
    constrained: bool = True  # xgrammar JSON-schema-constrained decoding

    def __post_init__(self) -> None:
        require(self.device == "auto" or self.device == "cpu" or self.device.startswith("cuda"), "device",
                f"must be auto, cpu or cuda[:N], got {self.device!r}")
        require(self.dtype in ("auto", "float32", "bfloat16", "float16"), "dtype",
                f"must be auto, float32, bfloat16 or float16, got {self.dtype!r}")
        require(1 <= self.batch_size <= 512, "batch_size", f"must be in [1, 512], got {self.batch_size}")
        require(16 <= self.max_new_tokens <= 8192, "max_new_tokens", f"must be in [16, 8192], got {self.max_new_tokens}")
        require(0.0 <= self.temperature <= 2.0, "temperature", f"must be in [0, 2], got {self.temperature}")
        require(0.0 < self.top_p <= 1.0, "top_p", f"must be in (0, 1], got {self.top_p}")


def plain_prompt(messages: Sequence[dict[str, str]]) -> str:
    """Chat turns as text for a tokenizer without a chat template (a base model), ending at the answer."""
    names = {"system": "System", "user": "User", "assistant": "Assistant"}
    turns = [f"{names[m['role']]}:\n{m['content']}" for m in messages]
    return "\n\n".join(turns) + "\n\nAssistant:\n"


def compile_reply_grammar(tokenizer, vocab_size: int | None = None):
    """The reply schema as an xgrammar grammar over this tokenizer's vocabulary (compact JSON: no free
    whitespace between tokens, which a sampling model would otherwise spend tokens on)."""
    import xgrammar

    info = xgrammar.TokenizerInfo.from_huggingface(tokenizer, vocab_size=vocab_size or len(tokenizer))
    return xgrammar.GrammarCompiler(info).compile_json_schema(json.dumps(reply_schema()), any_whitespace=False)


class GrammarMask:
    """A transformers logits processor: each row's next-token logits outside the grammar set to -inf.

    One xgrammar matcher per row takes the token sampled at the previous step, then fills the row's
    bitmask of allowed tokens. A row whose matcher has terminated (it accepted a stop token) keeps its
    last mask: stop tokens only. (Our own, small: xgrammar 0.1.34's ``contrib.hf`` processor passes a
    tensor where its matcher takes an int.)
    """

    def __init__(self, compiled, batch_size: int):
        import xgrammar

        self._xgr = xgrammar
        self.matchers = [xgrammar.GrammarMatcher(compiled) for _ in range(batch_size)]
        self.bitmask = None

    def __call__(self, input_ids, scores):
        xgr = self._xgr
        if self.bitmask is None:
            self.bitmask = xgr.allocate_token_bitmask(len(self.matchers), scores.shape[-1])
        else:
            for m, token in zip(self.matchers, input_ids[:, -1].tolist()):
                if not m.is_terminated() and not m.accept_token(int(token)):
                    raise RuntimeError(f"constrained decoding sampled token {token} outside the grammar")
        for i, m in enumerate(self.matchers):
            if not m.is_terminated():
                m.fill_next_token_bitmask(self.bitmask, i)
        device = scores.device
        scores = scores.to("cpu") if device.type not in ("cpu", "cuda") else scores
        xgr.apply_token_bitmask_inplace(scores, self.bitmask.to(scores.device))
        return scores.to(device)


class TransformersChat:
    """A :class:`stages.scenes.llm.ChatModel` on a local transformers model."""

    def __init__(self, params: TransformersParams):
        import torch
        from transformers import AutoModelForCausalLM, AutoTokenizer

        if not params.model:
            raise ValueError("scenes.transformers.model: give a local model folder")
        folder = Path(params.model).expanduser()
        if not folder.is_dir():
            raise ValueError(f"scenes.transformers.model: {folder} is not a folder")
        if params.gguf_file and not (folder / params.gguf_file).is_file():
            raise ValueError(f"scenes.transformers.gguf_file: {folder / params.gguf_file} does not exist")
        self.params = params
        self.device = ("cuda" if torch.cuda.is_available() else "cpu") if params.device == "auto" else params.device
        dtype = params.dtype
        if dtype == "auto":
            dtype = "bfloat16" if self.device.startswith("cuda") else "float32"
        kw = {"local_files_only": True}
        if params.gguf_file:
            kw["gguf_file"] = params.gguf_file
        self.tokenizer = AutoTokenizer.from_pretrained(folder, **kw)
        self.tokenizer.padding_side = "left"  # generation appends on the right
        if self.tokenizer.pad_token_id is None:
            self.tokenizer.pad_token = self.tokenizer.eos_token
        self.net = AutoModelForCausalLM.from_pretrained(folder, dtype=getattr(torch, dtype), **kw).to(self.device).eval()
        self.model = f"{folder.name}/{params.gguf_file}" if params.gguf_file else folder.name
        self._torch = torch
        self._grammar = None
        if params.constrained:
            self._grammar = compile_reply_grammar(self.tokenizer, getattr(self.net.config, "vocab_size", None))

    def prompt_text(self, request: Request) -> str:
        if getattr(self.tokenizer, "chat_template", None):
            return self.tokenizer.apply_chat_template(list(request.messages), tokenize=False, add_generation_prompt=True)
        return plain_prompt(request.messages)

    def _batch(self, requests: Sequence[Request]) -> list[Completion]:
        torch, p = self._torch, self.params
        texts = [self.prompt_text(r) for r in requests]
        enc = self.tokenizer(texts, return_tensors="pt", padding=True, add_special_tokens=False).to(self.device)
        seed = int.from_bytes(hashlib.sha256(json.dumps([r.seed for r in requests]).encode()).digest()[:8], "little")
        torch.manual_seed(seed % 2**63)
        kw = {"max_new_tokens": p.max_new_tokens, "pad_token_id": self.tokenizer.pad_token_id}
        if p.temperature > 0:
            kw.update(do_sample=True, temperature=p.temperature, top_p=p.top_p)
        else:
            kw.update(do_sample=False)
        if self._grammar is not None:
            kw["logits_processor"] = [GrammarMask(self._grammar, len(requests))]
        with torch.inference_mode():
            out = self.net.generate(**enc, **kw)
        new = out[:, enc["input_ids"].shape[1]:]
        eos = self.tokenizer.eos_token_id
        completions = []
        for row in new.tolist():
            ended = eos in row  # else max_new_tokens cut it off
            completions.append(Completion(self.tokenizer.decode(row, skip_special_tokens=True),
                                          "stop" if ended else "length"))
        return completions

    def complete(self, requests: Sequence[Request]) -> list[Completion]:
        out: list[Completion] = []
        bs = self.params.batch_size
        for i in range(0, len(requests), bs):
            out.extend(self._batch(requests[i:i + bs]))
        return out
