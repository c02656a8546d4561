"""The bad-input corpus, LLM replies: each reply of ``tests/corpus/replies/`` is sent by the local chat server
to the scenes stage's ``openai`` backend, as the answer to the first request and to the repair turn, and must
end in a reject of the scenes ledger with its reason and both raw replies (see ``tests/bad_input.py``).

    pytest --collect-only -q tests/pipeline/test_bad_input_corpus_llm.py     # the kinds and their count
"""

from __future__ import annotations

from pathlib import Path

import pytest

from bad_input import Case, Env, kind, read_details, read_ledger, reply_text, run_balanced
from chat_server import Answer, ChatServer
from pipeline.config import RunParams, build
from stages.scenes import ScenesConfig, ScenesStage
from stages.scenes.llm import RAW_REPLY_CHARS


# --- the scenes stage with an LLM: replies from the corpus ------------------------------------------------------
@pytest.fixture(scope="module")
def chat():
    with ChatServer() as srv:
        yield srv


def _llm_config(url: str, num_scenes: int = 1) -> ScenesConfig:
    return build(ScenesConfig, {"backend": "openai", "num_scenes": num_scenes,
                                "openai": {"base_url": url, "model": "corpus-model", "api_key_env": None, "retries": 0,
                                           "concurrency": 1, "timeout_s": 10.0}}, "scenes")


def llm_reply(name: str, reason: str, detail: str) -> Case:
    """The reply is sent to the first request and to the repair turn: the sample is rejected with ``reason``
    (its detail containing ``detail`` and both raw replies), and the repair turn named the problem."""

    def case(env: Env) -> None:
        srv, text = env.fixture("chat"), reply_text(name)
        srv.script = [Answer(text=text, finish="length" if reason == "truncated" else "stop"), Answer(text=text)]
        sent = len(srv.requests)
        s = run_balanced(ScenesStage(_llm_config(srv.url), RunParams(seed=1, chunk_size=4)), env.tmp, (1, 0, 1))
        assert s.reasons == {reason: 1}
        [(sid, item, got)] = read_ledger(env.tmp, "scenes")
        assert (item, got) == (None, reason)
        why = read_details(env.tmp, "scenes")[(sid, None, reason)]
        assert detail in why and "(after 1 repair)" in why
        assert f"reply 1: {text[:RAW_REPLY_CHARS]!r} | reply 2: {text[:RAW_REPLY_CHARS]!r}" in why
        assert len(srv.requests) - sent == 2  # the first request and one repair turn, no more
        repair = srv.requests[-1]["body"]["messages"]
        assert repair[-2] == {"role": "assistant", "content": text}
        assert f"- {reason}: " in repair[-1]["content"]  # the repair turn told the model what was wrong

    return case


CASES = [
    # LLM replies, through the openai backend and the chat server, to a reject in the scenes ledger
    kind(llm_reply("truncated.txt", "truncated", "never closes"), "llm-reply-truncated-json"),
    kind(llm_reply("malformed.json", "bad_json", "invalid JSON at character"), "llm-reply-malformed-json"),
    kind(llm_reply("not_an_object.json", "not_object", "a JSON list"), "llm-reply-json-list-not-object"),
    kind(llm_reply("two_objects.txt", "multiple_objects", "a second JSON object"), "llm-reply-two-json-objects"),
    kind(llm_reply("whitespace_only.txt", "empty", "the reply is empty"), "llm-reply-whitespace-only"),
    kind(llm_reply("name_path_traversal.json", "bad_name", "'../../etc/passwd' is not a plain noun"), "name-path-traversal"),
    kind(llm_reply("name_control_chars.json", "control_chars", "U+0007, U+001B"), "name-control-chars"),
    kind(llm_reply("name_zero_width.json", "control_chars", "U+200B"), "name-zero-width-char"),
    kind(llm_reply("name_script_tag.json", "markup", "markup '<script>'"), "name-script-tag"),
    kind(llm_reply("name_10000_chars", "schema", "at objects[0].name: 'knife knife"), "name-10000-chars"),
    kind(llm_reply("part_is_other_object.json", "part_names_object", "'knife' of 'mug' is the name of another object"),
         "name-of-another-object-as-part"),
    kind(llm_reply("object_name_repeated.json", "duplicate_object", "objects[1] 'knife' repeats objects[0]"),
         "name-of-another-object-repeated"),
    kind(llm_reply("instruction_names_other.json", "instruction_names_other", "names 'knife', but its object_index 1"),
         "instruction-names-another-object"),
    kind(llm_reply("parts_empty.json", "schema", "at objects[0].parts: [] should be non-empty"), "llm-part-list-empty"),
    kind(llm_reply("parts_repeated.json", "duplicate_part", "'handle' is listed twice"), "llm-part-list-repeated"),
]


@pytest.mark.parametrize("case", CASES)
def test_bad_input(case: Case, tmp_path: Path, request: pytest.FixtureRequest) -> None:
    case(Env(tmp_path, request))
