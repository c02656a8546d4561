"""A local HTTP server that speaks the chat-completions protocol (and Ollama's /api/chat), for the tests
of the ``openai`` scenes backend and its benchmark.

By default it answers every request with a good scene: a template scene drawn with the request's seed,
in the reply form, so the same request always gets the same reply. ``script`` holds scripted answers
served first, one per request in arrival order (an HTTP status with a body, a delay, a reply text, a
body that is not JSON); ``hang_after`` makes every request after the first n wait forever (a server
that stopped answering, to kill a client mid-chunk). Every request is recorded with its headers.

Faults and keys (tests/pipeline/test_faults.py, tests/pipeline/test_secrets.py): ``drop_after`` closes the connection of
every request after the first n without an answer (a server that crashed mid-batch; set it back to None
and the server is back); ``die_after`` stops the server itself after n requests (the listening socket
closes: later connections are refused; start a new ``ChatServer(port=...)`` to bring it back).
``api_key`` makes the server check ``Authorization: Bearer <api_key>`` and answer 401 otherwise, with an
error message that repeats the header it got (as careless servers do). ``Answer.echo_auth`` puts the
request's Authorization header into the scripted error body (or the reply text).

Run as a script (``python tests/chat_server.py PORT_FILE [DELAY_S]``) it serves in its own process and
writes its port to PORT_FILE.
"""

from __future__ import annotations

import json
import sys
import threading
import time
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


@dataclass
class Answer:
    status: int = 200
    text: str | None = None  # the reply's message content (None: a good scene)
    body: bytes | None = None  # the raw HTTP body (overrides everything else)
    delay_s: float = 0.0
    headers: dict[str, str] = field(default_factory=dict)
    finish: str = "stop"
    echo_auth: bool = False  # repeat the request's Authorization header in the error body / reply text


def good_scene_text(seed: int) -> str:
    """A usable scene in the reply form, drawn from the template backend with ``seed``."""
    from stages.scenes import ScenesConfig
    from stages.scenes.llm import scene_to_reply
    from stages.scenes.template import TemplateBackend

    global _TEMPLATE
    if _TEMPLATE is None:
        _TEMPLATE = TemplateBackend.from_config(ScenesConfig())
    scene = _TEMPLATE.generate(0, np.random.default_rng(seed))
    return json.dumps(scene_to_reply(scene))


_TEMPLATE = None


class ChatServer:
    def __init__(self, delay_s: float = 0.0, port: int = 0, api_key: str | None = None):
        self.delay_s = delay_s
        self.api_key = api_key
        self.script: list[Answer] = []
        self.hang_after: int | None = None
        self.drop_after: int | None = None
        self.die_after: int | None = None
        self.dropped = 0
        self.unauthorized = 0
        self._stopped = False
        self.requests: list[dict] = []  # {"path", "headers", "body"} in arrival order
        self.answered = 0
        self._lock = threading.Lock()
        self._release = threading.Event()
        good_scene_text(0)  # load the catalog now, not under the first concurrent requests
        server = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *args):  # quiet
                pass

            def do_POST(self):
                raw = self.rfile.read(int(self.headers.get("Content-Length", 0)))
                try:
                    body = json.loads(raw)
                except json.JSONDecodeError:
                    body = None
                with server._lock:
                    n = len(server.requests)
                    server.requests.append({"path": self.path, "headers": dict(self.headers), "body": body})
                    answer = server.script.pop(0) if server.script else Answer()
                if server.hang_after is not None and n >= server.hang_after:
                    server._release.wait()
                    return
                dying = server.die_after is not None and n >= server.die_after
                if dying or (server.drop_after is not None and n >= server.drop_after):
                    with server._lock:
                        server.dropped += 1
                    self.close_connection = True  # no answer: the client sees the connection close
                    if dying:
                        threading.Thread(target=server.stop, daemon=True).start()
                    return
                auth = self.headers.get("Authorization")
                if server.api_key is not None and auth != f"Bearer {server.api_key}":
                    with server._lock:
                        server.unauthorized += 1
                    answer = Answer(401, body=json.dumps({"error": {
                        "message": f"Incorrect API key provided: {auth!r}", "type": "invalid_request_error",
                        "code": "invalid_api_key"}}).encode())
                time.sleep(answer.delay_s or server.delay_s)
                if answer.body is not None:
                    payload = answer.body
                elif answer.status != 200:
                    message = f"scripted {answer.status}" + (f" for Authorization {auth}" if answer.echo_auth else "")
                    payload = json.dumps({"error": {"message": message}}).encode()
                else:
                    seed = (body or {}).get("seed") or (body or {}).get("options", {}).get("seed") or 0
                    text = answer.text if answer.text is not None else good_scene_text(int(seed))
                    if answer.echo_auth:
                        text = f"{text} (you sent {auth})"
                    if self.path.endswith("/api/chat"):
                        payload = json.dumps({"model": body["model"], "message": {"role": "assistant", "content": text},
                                              "done": True, "done_reason": answer.finish}).encode()
                    else:
                        payload = json.dumps({"id": f"chat-{n}", "object": "chat.completion", "model": body["model"],
                                              "choices": [{"index": 0, "finish_reason": answer.finish,
                                                           "message": {"role": "assistant", "content": text}}]}).encode()
                try:
                    self.send_response(answer.status)
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(payload)))
                    for k, v in answer.headers.items():
                        self.send_header(k, v)
                    self.end_headers()
                    self.wfile.write(payload)
                except (BrokenPipeError, ConnectionResetError):  # the client gave up (a timeout)
                    return
                with server._lock:
                    server.answered += 1

        self.httpd = ThreadingHTTPServer(("127.0.0.1", port), Handler)
        self.httpd.daemon_threads = True
        self.port = self.httpd.server_address[1]
        self.url = f"http://127.0.0.1:{self.port}/v1"
        self._thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    def __enter__(self) -> "ChatServer":
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop serving and close the listening socket (later connections are refused)."""
        with self._lock:
            if self._stopped:
                return
            self._stopped = True
        self._release.set()
        if self._thread.is_alive():
            self.httpd.shutdown()
        self.httpd.server_close()

    def __exit__(self, *exc) -> None:
        self.stop()


if __name__ == "__main__":
    port_file, delay = Path(sys.argv[1]), float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
    with ChatServer(delay_s=delay) as srv:
        port_file.write_text(str(srv.port))
        threading.Event().wait()
