"""The ``openai`` scenes backend against a local chat-completions server (tests/chat_server.py)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import yaml

from chat_server import Answer, ChatServer, good_scene_text
from pipeline.config import build
from pipeline.runner import RunParams, run_stage
from pipeline.store import ChunkStore
from stages.scenes import ScenesConfig, ScenesStage
from stages.scenes.llm import PromptSet, Request
from stages.scenes.openai_chat import LLMUnavailable, OpenAIChat, OpenAIParams, RequestCache

ROOT = Path(__file__).resolve().parents[3]
KEY = "sk-test-PLANTED-4f9c2e7a1b"  # must never reach a file
ENV = "GRASPGEN_TEST_KEY"


def config(url: str, **openai) -> ScenesConfig:
    params = {"base_url": url, "model": "test-model", "api_key_env": ENV, "retries": 3, "backoff_s": 0.0,
              "max_backoff_s": 0.05, "timeout_s": 5.0, **openai}
    return build(ScenesConfig, {"backend": "openai", "num_scenes": 6, "openai": params}, "scenes")


def run(cfg: ScenesConfig, data: Path, chunk_size: int = 4):
    stage = ScenesStage(cfg, RunParams(seed=5, chunk_size=chunk_size))
    return run_stage(stage, data_dir=data, progress=False)


@pytest.fixture
def server():
    with ChatServer() as srv:
        yield srv


@pytest.fixture(autouse=True)
def api_key(monkeypatch):
    monkeypatch.setenv(ENV, KEY)


def rows(data: Path) -> list[dict]:
    store = ChunkStore(data / "scenes")
    return [r for k in store.chunks() for r in store.read(k).to_pylist()]


def rejects(data: Path) -> list[dict]:
    store = ChunkStore(data / "scenes")
    return [r for k in store.chunks() for r in store.read_rejects(k).to_pylist()]


def assert_key_nowhere(root: Path) -> None:
    for path in root.rglob("*"):
        if path.is_file():
            assert KEY.encode() not in path.read_bytes(), f"the API key leaked into {path}"


def test_good_replies_become_scenes_and_the_key_stays_in_the_header(server, tmp_path):
    summary = run(config(server.url), tmp_path)
    out = rows(tmp_path)
    assert summary.n_out == 6 and len(out) == 6 and not rejects(tmp_path)
    prompt = PromptSet.load("scene-v1").fingerprint
    assert {r["backend"] for r in out} == {"openai"} and {r["model"] for r in out} == {"test-model"}
    assert {r["prompt"] for r in out} == {prompt}
    # each reply is the template scene the server drew with the request's seed, parsed back
    bodies = [r["body"] for r in server.requests]
    texts = {json.loads(good_scene_text(b["seed"]))["description"] for b in bodies}
    assert {r["description"] for r in out} == texts
    assert len(server.requests) == 6  # no repair turns for good replies
    for req in server.requests:
        assert req["path"] == "/v1/chat/completions"
        assert req["headers"]["Authorization"] == f"Bearer {KEY}"
        body = req["body"]
        assert body["model"] == "test-model" and body["temperature"] == 0.8 and isinstance(body["seed"], int)
        assert body["response_format"]["type"] == "json_schema"
        assert body["response_format"]["json_schema"]["schema"]["properties"].keys() >= {"description", "objects", "instructions"}
        roles = [m["role"] for m in body["messages"]]
        assert roles == ["system", "user", "assistant", "user", "assistant", "user"]  # two few-shot turns
        assert "most graspable" in body["messages"][0]["content"]
    cached = list((tmp_path / "scenes" / "requests").rglob("*.json"))
    assert len(cached) == 6
    assert_key_nowhere(tmp_path)


def test_rerun_answers_from_the_stage_and_a_new_chunking_from_the_cache(server, tmp_path):
    run(config(server.url), tmp_path)
    first = rows(tmp_path)
    assert len(server.requests) == 6
    run(config(server.url), tmp_path)  # finished chunks are skipped
    assert len(server.requests) == 6
    for p in (tmp_path / "scenes").glob("chunk-*"):
        p.unlink()  # the chunks are gone, the request cache is not
    run(config(server.url), tmp_path, chunk_size=2)
    assert len(server.requests) == 6 and rows(tmp_path) == first


@pytest.mark.parametrize("dialect, check", [
    ("json_schema", lambda b: b["response_format"]["type"] == "json_schema" and b["response_format"]["json_schema"]["strict"]),
    ("llamacpp", lambda b: b["response_format"] == {"type": "json_object", "schema": b["response_format"]["schema"]}
        and "objects" in b["response_format"]["schema"]["properties"]),
    ("vllm", lambda b: "objects" in b["structured_outputs"]["json"]["properties"] and "response_format" not in b),
    ("vllm-guided", lambda b: "objects" in b["guided_json"]["properties"] and "response_format" not in b),
    ("none", lambda b: not {"response_format", "guided_json", "structured_outputs", "format"} & set(b)),
])
def test_each_structured_output_dialect(server, tmp_path, dialect, check):
    run(config(server.url, structured=dialect), tmp_path)
    assert len(rows(tmp_path)) == 6
    assert all(check(r["body"]) for r in server.requests)


def test_ollama_speaks_its_native_chat_api(server, tmp_path):
    cfg = config(server.url[: -len("/v1")], structured="ollama", api_key_env=None)
    run(cfg, tmp_path)
    assert len(rows(tmp_path)) == 6
    for req in server.requests:
        assert req["path"] == "/api/chat" and "Authorization" not in req["headers"]
        body = req["body"]
        assert body["stream"] is False and "objects" in body["format"]["properties"]
        assert body["options"]["temperature"] == 0.8 and isinstance(body["options"]["seed"], int)


def test_429_500_timeouts_and_unreadable_bodies_are_retried(server, tmp_path):
    server.script = [Answer(429, headers={"Retry-After": "0"}), Answer(500), Answer(503),
                     Answer(delay_s=1.5), Answer(body=b'{"choices": [{"mess'), Answer(body=b"<html>busy</html>")]
    cfg = config(server.url, timeout_s=0.5, retries=8, concurrency=1)
    summary = run(cfg, tmp_path)
    assert summary.n_out == 6 and not rejects(tmp_path)
    assert len(server.requests) == 6 + 6  # six scripted failures, each retried once


def test_retries_run_out_then_the_chunk_is_not_written_and_a_rerun_resumes(server, tmp_path):
    server.script = [Answer(), Answer()] + [Answer(503)] * 4  # two answered, then one sample fails 4 times
    cfg = config(server.url, retries=3, concurrency=1)
    with pytest.raises(LLMUnavailable, match="after 4 tries"):
        run(cfg, tmp_path)
    assert ChunkStore(tmp_path / "scenes").chunks() == []  # nothing half-written
    assert len(list((tmp_path / "scenes" / "requests").rglob("*.json"))) == 2
    sent = len(server.requests)
    run(cfg, tmp_path)
    assert len(server.requests) - sent == 4  # only the four never answered
    assert len(rows(tmp_path)) == 6


def test_a_wrong_key_or_url_stops_at_once(server, tmp_path):
    server.script = [Answer(401)]
    with pytest.raises(LLMUnavailable, match="HTTP 401"):
        run(config(server.url, concurrency=1), tmp_path)
    assert len(server.requests) == 1  # not retried


def test_a_refusal_that_only_mentions_a_model_rejects_its_sample_only(server, tmp_path):
    server.script = [Answer(400, body=json.dumps({"error": {"message": "this model refuses that prompt"}}).encode())]
    run(config(server.url, concurrency=1), tmp_path)
    assert [r["reason"] for r in rejects(tmp_path)] == ["request_refused"] and len(rows(tmp_path)) == 5


def test_a_refused_request_rejects_its_sample_only(server, tmp_path):
    server.script = [Answer(400)]
    run(config(server.url, concurrency=1), tmp_path)
    rej = rejects(tmp_path)
    assert len(rows(tmp_path)) == 5 and [r["reason"] for r in rej] == ["request_refused"]
    assert "HTTP 400" in rej[0]["detail"]


def test_a_model_the_server_does_not_serve_stops_at_once(server, tmp_path):
    # what OpenAI, vLLM and transformers serve answer for a wrong model name: a 400/404 naming it, for every
    # request alike, so it stops the stage instead of rejecting every scene as request_refused
    # (transformers serve 5.27.1, seen: {"detail":"Server is pinned to '/tmp/m'; requested 'no-such-model'."})
    server.script = [Answer(400, body=json.dumps({"detail": "Server is pinned to '/m'; requested 'test-model'."}).encode())]
    with pytest.raises(LLMUnavailable, match="does not serve scenes.openai.model 'test-model'"):
        run(config(server.url, concurrency=1), tmp_path)
    assert len(server.requests) == 1 and not rows(tmp_path)


def test_bad_replies_get_one_repair_turn_then_a_reject_with_the_raw_reply(server, tmp_path):
    truncated = good_scene_text(3)[:120]
    # chunk 0 sends four first requests, then the repair turns of the refused ones, in order
    server.script = [Answer(text=truncated, finish="length"),  # sample 0: truncated ...
                     Answer(text='{"description": "A mug."}'),  # sample 1: misses fields ...
                     Answer(), Answer(),
                     Answer(text=truncated)]  # ... sample 0 again truncated: rejected; sample 1 repaired
    run(config(server.url, concurrency=1), tmp_path)
    out, rej = rows(tmp_path), rejects(tmp_path)
    assert len(out) == 5 and len(rej) == 1
    assert truncated[:60] in rej[0]["detail"] and "repair" in rej[0]["detail"]
    assert len(server.requests) == 6 + 2
    repair = server.requests[4]["body"]["messages"]
    assert repair[-2] == {"role": "assistant", "content": truncated}
    assert repair[-1]["role"] == "user" and "could not be used" in repair[-1]["content"]
    assert repair[:-2] == server.requests[0]["body"]["messages"]


def test_no_repair_turn_when_repair_is_off(server, tmp_path):
    server.script = [Answer(text="not a scene")]
    cfg = config(server.url, concurrency=1)
    cfg = replace(cfg, prompt=replace(cfg.prompt, repair=False))
    run(cfg, tmp_path)
    assert len(server.requests) == 6 and len(rejects(tmp_path)) == 1


def test_missing_key_variable_is_a_clear_error(monkeypatch, server):
    monkeypatch.delenv(ENV)
    with pytest.raises(ValueError, match=ENV):
        OpenAIChat(config(server.url).openai)


def test_the_model_name_is_sent_as_given_and_a_blank_one_is_refused():
    gguf = "/models/gemma-3-270m-it-Q8_0.gguf"  # llama.cpp's name for its model: a path on the server, not here
    chat = OpenAIChat(OpenAIParams(model=gguf, api_key_env=None))
    assert chat.body(Request("s1", 0, ({"role": "user", "content": "hi"},), 7))["model"] == gguf
    for blank in ("", "  "):
        with pytest.raises(ValueError, match="scenes.openai.model"):
            OpenAIChat(OpenAIParams(model=blank, api_key_env=None))


def test_cache_key_covers_sample_prompt_model_and_sampling():
    chat_params = OpenAIParams(model="m", api_key_env=None)
    chat = OpenAIChat(chat_params)
    req = Request("s1", 0, ({"role": "user", "content": "hi"},), 7)
    base = RequestCache.key("s1", chat.body(req))
    assert RequestCache.key("s2", chat.body(req)) != base
    assert RequestCache.key("s1", chat.body(replace(req, messages=({"role": "user", "content": "ho"},)))) != base
    assert RequestCache.key("s1", chat.body(replace(req, seed=8))) != base
    other = OpenAIChat(replace(chat_params, temperature=0.1))
    assert RequestCache.key("s1", other.body(req)) != base
    moved = OpenAIChat(replace(chat_params, base_url="http://10.0.0.1:9000/v1"))
    assert RequestCache.key("s1", moved.body(req)) == base  # the same model elsewhere answers from the cache


@pytest.mark.slow
def test_kill_mid_chunk_then_rerun_sends_only_the_unanswered(tmp_path):
    """A real kill (SIGKILL of `python -m pipeline run scenes`) while requests are in flight."""
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    env = {**os.environ, ENV: KEY, "OMP_NUM_THREADS": "1"}

    def params_file(url: str) -> Path:
        p = dict(params)
        p["chunk_size"] = 8
        p["scenes"] = {**params["scenes"], "backend": "openai", "num_scenes": 8,
                       "openai": {**params["scenes"]["openai"], "base_url": url, "model": "test-model",
                                  "api_key_env": ENV, "concurrency": 2, "retries": 0}}
        path = tmp_path / "params.yaml"
        path.write_text(yaml.safe_dump(p))
        return path

    cmd = [sys.executable, "-m", "pipeline", "--params"]
    with ChatServer() as srv:
        srv.hang_after = 5
        proc = subprocess.Popen([*cmd, str(params_file(srv.url)), "run", "scenes", "--data", str(tmp_path / "a")],
                                cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.time() + 120
        while len(srv.requests) < 7 and time.time() < deadline:  # 5 answered, 2 hanging
            time.sleep(0.05)
        time.sleep(0.3)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    cache = tmp_path / "a" / "scenes" / "requests"
    assert len(list(cache.rglob("*.json"))) == 5 and ChunkStore(tmp_path / "a" / "scenes").chunks() == []
    with ChatServer() as srv:
        subprocess.run([*cmd, str(params_file(srv.url)), "run", "scenes", "--data", str(tmp_path / "a")],
                       cwd=ROOT, env=env, check=True, capture_output=True)
        assert len(srv.requests) == 3  # the five answered ones came from the cache
    with ChatServer() as srv:  # an uninterrupted run gives the same bytes
        subprocess.run([*cmd, str(params_file(srv.url)), "run", "scenes", "--data", str(tmp_path / "b")],
                       cwd=ROOT, env=env, check=True, capture_output=True)
    a, b = (pq.read_table(tmp_path / d / "scenes" / "chunk-00000.parquet") for d in ("a", "b"))
    assert a.equals(b) and a.num_rows == 8
    assert_key_nowhere(tmp_path)
