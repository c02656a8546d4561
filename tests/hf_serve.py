"""``transformers serve`` as a subprocess: an OpenAI-compatible chat-completions server that somebody else
wrote (the ``transformers[serving]`` extra), for the tests of the ``openai`` scenes backend.

:class:`TransformersServe` starts ``transformers serve MODEL`` on a free local port, CPU only, offline,
in a process group of its own (the server spawns a model process; the whole group is killed on exit),
and waits until ``/v1/models`` lists the model as loaded. Started with a model argument, the server
serves that model alone and answers another ``model`` name with HTTP 400. It logs one line per request
it takes (``--enable-log-requests``); :meth:`TransformersServe.requests` reads them back, so a test
counts what the server itself received.

Facts of transformers 5.27.1 that the tests rely on: ``response_format`` is dropped with a logged
warning (the replies are unconstrained); ``seed`` seeds torch before each generation and requests are
generated one at a time, so a seeded request gets the same reply whatever else is in flight; and the
request's ``temperature`` samples only when the model's generation config says ``do_sample`` (a model
without one decodes greedily and the temperature is ignored, with a warning).
"""

from __future__ import annotations

import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

# "[transformers] Request <id>: model <name>, <n> prompt tokens, generate, stream False, {..., 'seed': 5}"
REQUEST_LINE = re.compile(r"\[transformers\] Request (\S+): model .*?, (\d+) prompt tokens, (.*)")
SEED = re.compile(r"'seed': (\d+)")
IGNORED_LINE = "Ignoring unsupported fields in the request:"


def serving_available() -> str | None:
    """Why ``transformers serve`` cannot run here (a missing package), or None when it can."""
    import importlib.util

    from transformers.utils.import_utils import is_serve_available

    if not is_serve_available():
        return "transformers serve needs the transformers[serving] extra (fastapi, uvicorn, openai)"
    if importlib.util.find_spec("accelerate") is None:
        return "transformers serve needs accelerate (the transformers[serving] extra)"
    return None


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class TransformersServe:
    """``transformers serve <model>`` for the length of a ``with`` block; its log goes to ``log``."""

    def __init__(self, model: str, log: Path, startup_s: float = 300.0):
        self.model = model
        self.log = Path(log)
        self.startup_s = startup_s
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}/v1"
        self.proc: subprocess.Popen | None = None

    def __enter__(self) -> "TransformersServe":
        env = {**os.environ, "OMP_NUM_THREADS": "1", "HF_HUB_OFFLINE": "1", "TOKENIZERS_PARALLELISM": "false",
               "PYTHONUNBUFFERED": "1"}
        cmd = [sys.executable, "-m", "transformers.cli.transformers", "serve", self.model, "--host", "127.0.0.1",
               "--port", str(self.port), "--device", "cpu", "--enable-log-requests"]
        with self.log.open("wb") as out:
            self.proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                         env=env, start_new_session=True)
        try:
            self._wait_ready()
        except BaseException:
            self.stop()
            raise
        return self

    def _wait_ready(self) -> None:
        deadline = time.monotonic() + self.startup_s
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"transformers serve exited with {self.proc.returncode}:\n{self.log_tail()}")
            try:
                with urllib.request.urlopen(f"{self.url}/models", timeout=5) as r:
                    models = json.loads(r.read())["data"]
            except (urllib.error.URLError, OSError, ValueError, KeyError):
                time.sleep(0.25)
                continue
            if any(m.get("id") == self.model and m.get("status", {}).get("value") == "loaded" for m in models):
                return
            time.sleep(0.25)
        raise TimeoutError(f"transformers serve not ready after {self.startup_s} s:\n{self.log_tail()}")

    def log_text(self) -> str:
        return self.log.read_text(errors="replace")

    def log_tail(self, n: int = 40) -> str:
        return "\n".join(self.log_text().splitlines()[-n:])

    def requests(self) -> list[dict]:
        """Every chat request the server took, in order: ``{"id", "prompt_tokens", "seed"}``."""
        out = []
        for m in REQUEST_LINE.finditer(self.log_text()):
            seed = SEED.search(m[3])
            out.append({"id": m[1], "prompt_tokens": int(m[2]), "seed": int(seed[1]) if seed else None})
        return out

    def settled_requests(self, quiet_s: float = 1.0, limit_s: float = 30.0) -> list[dict]:
        """:meth:`requests` once no new one has been logged for ``quiet_s`` (a client killed mid-request
        may have sent one that the server logs a moment later)."""
        seen, since, deadline = self.requests(), time.monotonic(), time.monotonic() + limit_s
        while time.monotonic() - since < quiet_s and time.monotonic() < deadline:
            time.sleep(0.1)
            now = self.requests()
            if len(now) != len(seen):
                seen, since = now, time.monotonic()
        return seen

    def ignored_fields(self) -> set[str]:
        """The request fields the server said it ignored."""
        fields: set[str] = set()
        for line in self.log_text().splitlines():
            if IGNORED_LINE in line:
                fields |= set(re.findall(r"'([^']+)'", line.split(IGNORED_LINE, 1)[1]))
        return fields

    def stop(self) -> None:
        if self.proc is None or self.proc.poll() is not None:
            return
        for sig, wait_s in ((signal.SIGTERM, 15), (signal.SIGKILL, 15)):
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                return
            try:
                self.proc.wait(wait_s)
                break
            except subprocess.TimeoutExpired:
                continue
        try:  # the model process, should it outlive the server
            os.killpg(self.proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass

    def __exit__(self, *exc) -> None:
        self.stop()
