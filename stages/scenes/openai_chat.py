"""The ``openai`` scenes backend: any OpenAI-compatible chat-completions server (vLLM, llama.cpp, Ollama,
the OpenAI API), with retries, bounded concurrency and a per-request cache.

- **Key.** ``openai.api_key_env`` names the environment variable that holds the API key; the key is
  read at start, sent only in the ``Authorization`` header and never written (not to the cache, the
  rejects, the logs or an error message). ``null`` sends no key (local servers).
- **Structured output** (``openai.structured``), in the dialect the server speaks, all with the reply
  schema ``schemas/scene_reply.schema.json``:
  ``json_schema`` (OpenAI ``response_format: {type: json_schema}``), ``llamacpp`` (``response_format:
  {type: json_object, schema}``; llama.cpp answers the OpenAI form with HTTP 500), ``vllm``
  (``structured_outputs: {json}``, vLLM >= 0.10.2), ``vllm-guided`` (``guided_json``, older vLLM),
  ``ollama`` (Ollama's native ``/api/chat`` with ``format``) or ``none``.
- **Retries.** 429, 5xx, timeouts, connection errors and unreadable response bodies are retried up to
  ``retries`` times with exponential backoff (``backoff_s * 2**k``, capped at ``max_backoff_s``, honouring
  ``Retry-After``) and full jitter. When they run out, :class:`LLMUnavailable` stops the stage: the chunk
  is not written, and a rerun sends only what was never answered. 401/403/404 stop it at once (a
  configuration error). Other 4xx refuse that request alone: the sample is rejected with the server's
  message.
- **Cache.** Every answered request is stored as ``<cache>/<key[:2]>/<key>.json`` (atomic rename), keyed
  by sha256 of (sample id, request body): the messages (so the prompt version), the model and every
  sampling parameter. The base URL is not part of the key: the same model behind another server answers
  from the cache.
"""

from __future__ import annotations

import hashlib
import json
import os
import random
import threading
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pipeline.checks import NOT_A_PATH
from pipeline.config import require
from stages.scenes.llm import Completion, Request, RequestRefused
from stages.scenes.reply import reply_schema

DIALECTS = ("json_schema", "llamacpp", "vllm", "vllm-guided", "ollama", "none")
RETRY_STATUS = frozenset({408, 409, 425, 429, 500, 502, 503, 504})
FATAL_STATUS = frozenset({401, 403, 404})


@dataclass(frozen=True)
class OpenAIParams:
    """``scenes.openai``: where and how to ask."""

    base_url: str = "http://127.0.0.1:8000/v1"  # up to /v1 (Ollama: the server root, e.g. http://127.0.0.1:11434)
    model: str = field(default="", metadata=NOT_A_PATH)  # the server's model name, never a local path; required
    api_key_env: str | None = "OPENAI_API_KEY"  # name of the variable holding the key; null = no key
    structured: str = "json_schema"  # one of DIALECTS
    temperature: float = 0.8
    top_p: float | None = None
    max_tokens: int = 1024
    send_seed: bool = True  # a per-sample seed, for servers that take one
    timeout_s: float = 120.0  # per request (read); connecting gets min(timeout_s, 10)
    retries: int = 6
    backoff_s: float = 1.0
    max_backoff_s: float = 60.0
    concurrency: int = 8  # requests in flight at once

    def __post_init__(self) -> None:
        require(self.base_url.startswith(("http://", "https://")), "base_url", f"must be an http(s) URL, got {self.base_url!r}")
        require(self.structured in DIALECTS, "structured", f"must be one of {', '.join(DIALECTS)}, got {self.structured!r}")
        require(0.0 <= self.temperature <= 2.0, "temperature", f"must be in [0, 2], got {self.temperature}")
        require(self.top_p is None or 0.0 < self.top_p <= 1.0, "top_p", f"must be in (0, 1], got {self.top_p}")
        require(16 <= self.max_tokens <= 32768, "max_tokens", f"must be in [16, 32768], got {self.max_tokens}")
        require(self.timeout_s > 0, "timeout_s", f"must be > 0, got {self.timeout_s}")
        require(0 <= self.retries <= 20, "retries", f"must be in [0, 20], got {self.retries}")
        require(self.backoff_s >= 0 and self.max_backoff_s >= self.backoff_s, "backoff_s",
                "need 0 <= backoff_s <= max_backoff_s")
        require(1 <= self.concurrency <= 256, "concurrency", f"must be in [1, 256], got {self.concurrency}")


class LLMUnavailable(RuntimeError):
    """The server did not answer after every retry, or refused the configuration; nothing was lost."""


class RequestCache:
    """Answered requests, one JSON file each, written atomically."""

    def __init__(self, root: Path):
        self.root = Path(root)

    @staticmethod
    def key(sample_id: str, body: dict[str, Any]) -> str:
        blob = json.dumps({"sample_id": sample_id, "body": body}, sort_keys=True, ensure_ascii=False)
        return hashlib.sha256(blob.encode()).hexdigest()

    def path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.json"

    def get(self, key: str) -> dict[str, Any] | None:
        try:
            return json.loads(self.path(key).read_text())
        except (FileNotFoundError, json.JSONDecodeError):
            return None

    def put(self, key: str, entry: dict[str, Any]) -> None:
        path = self.path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
        tmp.write_text(json.dumps(entry, ensure_ascii=False, sort_keys=True))
        os.replace(tmp, path)


class OpenAIChat:
    """A :class:`stages.scenes.llm.ChatModel` over HTTP."""

    def __init__(self, params: OpenAIParams, cache_dir: Path | None = None, environ=os.environ, transport=None):
        import httpx

        if not params.model.strip():
            raise ValueError("scenes.openai.model: name the model the server serves (e.g. 'gpt-4o-mini', 'llama3.1')")
        self.params = params
        self.model = params.model
        self.cache = RequestCache(cache_dir) if cache_dir is not None else None
        headers = {"Content-Type": "application/json"}
        self._secret: str | None = None
        if params.api_key_env:
            key = environ.get(params.api_key_env)
            if not key:
                raise ValueError(f"scenes.openai.api_key_env: the environment variable {params.api_key_env} is not "
                                 "set (set it, or api_key_env: null for a server without keys)")
            headers["Authorization"] = f"Bearer {key}"
            self._secret = key
        self._schema = reply_schema()
        timeout = httpx.Timeout(params.timeout_s, connect=min(params.timeout_s, 10.0))
        limits = httpx.Limits(max_connections=params.concurrency, max_keepalive_connections=params.concurrency)
        self._client = httpx.Client(base_url=params.base_url.rstrip("/"), headers=headers, timeout=timeout,
                                    limits=limits, transport=transport)
        self._httpx = httpx
        self.stats = {"sent": 0, "cached": 0, "retried": 0}
        self._lock = threading.Lock()

    def use_cache(self, folder: Path) -> None:
        self.cache = RequestCache(folder)

    def close(self) -> None:
        self._client.close()

    # --- the request body, per dialect -------------------------------------------------------------------
    @property
    def path(self) -> str:
        return "/api/chat" if self.params.structured == "ollama" else "/chat/completions"

    def body(self, request: Request) -> dict[str, Any]:
        p, schema = self.params, self._schema
        messages = [dict(m) for m in request.messages]
        if p.structured == "ollama":
            options: dict[str, Any] = {"temperature": p.temperature, "num_predict": p.max_tokens}
            if p.top_p is not None:
                options["top_p"] = p.top_p
            if p.send_seed:
                options["seed"] = request.seed
            return {"model": p.model, "messages": messages, "stream": False, "format": schema, "options": options}
        body: dict[str, Any] = {"model": p.model, "messages": messages, "temperature": p.temperature,
                                "max_tokens": p.max_tokens}
        if p.top_p is not None:
            body["top_p"] = p.top_p
        if p.send_seed:
            body["seed"] = request.seed
        if p.structured == "json_schema":
            body["response_format"] = {"type": "json_schema", "json_schema": {"name": "scene", "strict": True, "schema": schema}}
        elif p.structured == "llamacpp":
            body["response_format"] = {"type": "json_object", "schema": schema}
        elif p.structured == "vllm":
            body["structured_outputs"] = {"json": schema}
        elif p.structured == "vllm-guided":
            body["guided_json"] = schema
        return body

    def _parse(self, payload: Any) -> Completion:
        """The text of a reply body; ValueError when the body is not a chat completion."""
        if self.params.structured == "ollama":
            msg = payload.get("message") if isinstance(payload, dict) else None
            if not isinstance(msg, dict) or not isinstance(msg.get("content"), str):
                raise ValueError("no message.content in the reply")
            return Completion(msg["content"], payload.get("done_reason"))
        choices = payload.get("choices") if isinstance(payload, dict) else None
        if not isinstance(choices, list) or not choices or not isinstance(choices[0], dict):
            raise ValueError("no choices in the reply")
        msg = choices[0].get("message")
        if not isinstance(msg, dict) or not isinstance(msg.get("content"), str):
            raise ValueError("no choices[0].message.content in the reply")
        return Completion(msg["content"], choices[0].get("finish_reason"))

    # --- sending -------------------------------------------------------------------------------------------
    def _send(self, request: Request) -> Completion | RequestRefused:
        body = self.body(request)
        key = RequestCache.key(request.sample_id, body)
        if self.cache is not None and (hit := self.cache.get(key)) is not None:
            with self._lock:
                self.stats["cached"] += 1
            return Completion(hit["reply"], hit.get("finish"))
        p = self.params
        jitter = random.Random(key)  # the wait is random, but the same for the same request
        last = ""
        for k in range(p.retries + 1):
            if k:
                with self._lock:
                    self.stats["retried"] += 1
            wait = None
            try:
                with self._lock:
                    self.stats["sent"] += 1
                response = self._client.post(self.path, json=body)
            except (self._httpx.TimeoutException, self._httpx.TransportError) as exc:
                last = f"{type(exc).__name__}"
            else:
                status = response.status_code
                if status == 200:
                    try:
                        completion = self._parse(response.json())
                    except ValueError as exc:  # includes a body that is not JSON
                        last = f"HTTP 200 with an unreadable body ({exc})"
                    else:
                        # a reply that repeats the key (an echoing proxy, a prompt-injected model) must not
                        # carry it into the cache, the rejects ledger or the shards
                        completion = Completion(self._blank(completion.text), completion.finish)
                        if self.cache is not None:  # no timings: the same answers give the same bytes
                            self.cache.put(key, {"key": key, "sample_id": request.sample_id, "attempt": request.attempt,
                                                 "request": body, "reply": completion.text, "finish": completion.finish})
                        return completion
                elif status in FATAL_STATUS:
                    raise LLMUnavailable(f"{p.base_url}{self.path}: HTTP {status} {self._brief(response)} "
                                         "(check scenes.openai.base_url, model and api_key_env)")
                elif status in RETRY_STATUS or status >= 500:
                    last = f"HTTP {status} {self._brief(response)}"
                    wait = _retry_after(response)
                elif self._refuses_model(response):  # a wrong model name refuses every request alike
                    raise LLMUnavailable(f"{p.base_url}{self.path}: HTTP {status} {self._brief(response)} (the server "
                                         f"does not serve scenes.openai.model {p.model!r}; GET {p.base_url}/models "
                                         "lists what it does)")
                else:
                    return RequestRefused("request_refused", f"HTTP {status} {self._brief(response)}")
            if k < p.retries:
                cap = min(p.max_backoff_s, p.backoff_s * 2**k)
                time.sleep(min(p.max_backoff_s, wait) if wait is not None else jitter.uniform(0, cap))
        raise LLMUnavailable(f"{p.base_url}{self.path}: no answer for sample {request.sample_id} after "
                             f"{p.retries + 1} tries (last: {last}); answered requests are cached, rerun to resume")

    def _blank(self, text: str) -> str:
        return text.replace(self._secret, "***") if self._secret else text

    def _refuses_model(self, response) -> bool:
        """Whether a refusal is about the model name rather than this request: its error quotes the configured
        model (OpenAI and vLLM: "The model `x` does not exist"; transformers serve: "Server is pinned to 'y';
        requested 'x'.")."""
        m = self.params.model
        return any(q in response.text for q in (f"`{m}`", f"'{m}'", f'"{m}"', f'\\"{m}\\"'))

    def _brief(self, response) -> str:
        """The start of an error body, for a message (servers put the reason there), the key blanked out."""
        return self._blank(response.text.strip().replace("\n", " "))[:300]

    def complete(self, requests: Sequence[Request]) -> list[Completion | RequestRefused]:
        if len(requests) <= 1 or self.params.concurrency == 1:
            return [self._send(r) for r in requests]
        with ThreadPoolExecutor(max_workers=min(self.params.concurrency, len(requests))) as pool:
            return list(pool.map(self._send, requests))


def _retry_after(response) -> float | None:
    value = response.headers.get("retry-after")
    try:
        return max(0.0, float(value)) if value is not None else None
    except ValueError:
        return None
