"""Cross-stage checks: a configuration that cannot work fails at start, naming its keys."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
import yaml

from pipeline.checks import cross_checks, looks_like_path
from pipeline.config import load_params
from pipeline.runner import make_stage
from stages import ORDER, get_stage

ROOT = Path(__file__).resolve().parents[2]


def configs(**changes):
    params = load_params(ROOT / "params.yaml")
    out = {name: make_stage(get_stage(name), params).config for name in ORDER}
    for name, kw in changes.items():
        out[name] = replace(out[name], **kw)
    return out


def keys(problems):
    return [p.keys for p in problems]


def test_the_default_configuration_passes():
    assert cross_checks(configs(), cuda_available=lambda: False, root=ROOT) == []


def test_text_to_image_with_the_renderer_ground_backend_fails_naming_both_keys():
    c = configs()
    c["render"] = replace(c["render"], backend="diffusers",
                          diffusers=replace(c["render"].diffusers, model="stabilityai/sd-turbo"))
    problems = cross_checks(c, environ={}, cuda_available=lambda: False, root=ROOT)  # online: hub ids are fetched
    assert keys(problems) == [("render.backend", "ground.backend")]
    assert "draws no object masks" in str(problems[0])


def test_a_missing_model_path_of_the_selected_backend_fails():
    c = configs()
    c["scenes"] = replace(c["scenes"], backend="transformers",
                          transformers=replace(c["scenes"].transformers, model="/nonexistent/gemma"))
    c["grasp"] = replace(c["grasp"], net=replace(c["grasp"].net, weights="models/graspnet/missing.safetensors"))
    problems = cross_checks(c, cuda_available=lambda: False, root=ROOT)
    assert keys(problems) == [("scenes.transformers.model",), ("grasp.net.weights",)]


def test_an_unused_backends_settings_are_not_checked():
    c = configs()
    c["scenes"] = replace(c["scenes"], transformers=replace(c["scenes"].transformers, model="/nonexistent/gemma"))
    assert cross_checks(c, cuda_available=lambda: False, root=ROOT) == []


def test_cuda_asked_for_and_absent():
    c = configs()
    c["scenes"] = replace(c["scenes"], backend="transformers",
                          transformers=replace(c["scenes"].transformers, device="cuda:0", model=str(ROOT)))
    problems = cross_checks(c, cuda_available=lambda: False, root=ROOT)
    assert keys(problems) == [("scenes.transformers.device",)]
    assert cross_checks(c, cuda_available=lambda: True, root=ROOT) == []


def test_openai_without_model_or_key():
    c = configs()
    c["scenes"] = replace(c["scenes"], backend="openai")
    problems = cross_checks(c, environ={}, cuda_available=lambda: False, root=ROOT)
    assert keys(problems) == [("scenes.openai.model",), ("scenes.openai.api_key_env",)]
    c["scenes"] = replace(c["scenes"], openai=replace(c["scenes"].openai, model="m"))
    assert cross_checks(c, environ={"OPENAI_API_KEY": "k"}, cuda_available=lambda: False, root=ROOT) == []


# what a chat server calls its model: llama.cpp names it after its GGUF file, vLLM after the folder it was given
SERVER_MODEL_NAMES = ["/models/gemma-3-270m-it-Q8_0.gguf", "gemma-3-270m-it-Q8_0.gguf",
                      "/data/models/Qwen2.5-0.5B-Instruct", "org/name/sub"]


def _openai(model: str):
    c = configs()
    c["scenes"] = replace(c["scenes"], backend="openai", openai=replace(c["scenes"].openai, model=model))
    return c


@pytest.mark.parametrize("model", SERVER_MODEL_NAMES)
def test_the_openai_model_is_the_servers_name_not_a_path(model):
    assert looks_like_path(model)  # each would be checked as a path in a field that holds one ...
    assert not (ROOT / model).exists() and not Path(model).exists()
    assert cross_checks(_openai(model), environ={"OPENAI_API_KEY": "k"}, cuda_available=lambda: False, root=ROOT) == []
    c = configs()  # ... as the transformers backend's model, a local folder, still is
    c["scenes"] = replace(c["scenes"], backend="transformers", transformers=replace(c["scenes"].transformers, model=model))
    problems = cross_checks(c, cuda_available=lambda: False, root=ROOT)
    assert keys(problems) == [("scenes.transformers.model",)] and "does not exist" in str(problems[0])


@pytest.mark.parametrize("model", ["", " ", "\t \n"], ids=["empty", "space", "whitespace"])
def test_a_blank_openai_model_is_refused(model):
    problems = cross_checks(_openai(model), environ={"OPENAI_API_KEY": "k"}, cuda_available=lambda: False, root=ROOT)
    assert keys(problems) == [("scenes.openai.model",)]
    assert str(problems[0]) == "scenes.openai.model: name the model the server serves"


def test_check_command_takes_a_gguf_model_name_and_refuses_a_blank_one(tmp_path, capsys):
    from pipeline.cli import main

    path = tmp_path / "params.yaml"
    for model, rc in (("/models/gemma-3-270m-it-Q8_0.gguf", 0), ("   ", 2)):
        path.write_text(yaml.safe_dump({"scenes": {"backend": "openai", "openai": {"model": model, "api_key_env": None}}}))
        assert main(["--params", str(path), "check"]) == rc
        err = capsys.readouterr().err
        assert ("scenes.openai.model: name the model the server serves" in err) == (rc == 2), err


def test_paths_and_hub_ids():
    assert looks_like_path("/abs/model") and looks_like_path("./m") and looks_like_path("models/a/b.safetensors")
    assert not looks_like_path("stabilityai/sd-turbo") and not looks_like_path("gpt-4o-mini")


def test_run_fails_before_any_work(tmp_path):
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    params["grasp"]["net"]["weights"] = str(tmp_path / "nothing.safetensors")
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(params))
    r = subprocess.run([sys.executable, "-m", "pipeline", "--params", str(path), "run", "scenes", "--data",
                        str(tmp_path / "data"), "--no-progress"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 2 and "grasp.net.weights" in r.stderr and "does not exist" in r.stderr
    assert not (tmp_path / "data").exists()  # nothing was written


def test_a_multi_model_backend_selects_its_sections_only():
    c = configs()
    g = c["ground"]
    c["ground"] = replace(g, backend="owlv2-sam", owlv2=replace(g.owlv2, model="/nonexistent/owl"),
                          grounding_dino=replace(g.grounding_dino, model="/nonexistent/dino"))
    online = {}  # the hub ids of sam and clipseg are fetched when they load
    assert keys(cross_checks(c, environ=online, cuda_available=lambda: False, root=ROOT)) == [("ground.owlv2.model",)]
    c["ground"] = replace(c["ground"], backend="grounding-dino-sam")
    assert keys(cross_checks(c, environ=online, cuda_available=lambda: False, root=ROOT)) == [
        ("ground.grounding_dino.model",)]


def _hub_cache(root: Path, repo_ids: list[str]) -> Path:
    """A hub cache as huggingface_hub lays it out: models--org--name/refs/main and its snapshot folder."""
    commit = "0123456789abcdef0123456789abcdef01234567"
    for repo_id in repo_ids:
        repo = root / f"models--{repo_id.replace('/', '--')}"
        (repo / "refs").mkdir(parents=True)
        (repo / "refs" / "main").write_text(commit)
        (repo / "snapshots" / commit).mkdir(parents=True)
        (repo / "snapshots" / commit / "config.json").write_text("{}")
    return root


def test_offline_a_hub_id_must_be_in_the_hub_cache(tmp_path):
    params = tmp_path / "params.yaml"
    params.write_text(yaml.safe_dump({"ground": {"backend": "owlv2-sam", "owlv2": {"model": "org/owl"},
                                                 "sam": {"model": "org/sam"}, "clipseg": {"model": "org/clipseg"}}}))

    def check(cached: list[str], offline: str = "1"):
        env = {"PATH": "/usr/bin:/bin", "HF_HUB_OFFLINE": offline,
               "HF_HUB_CACHE": str(_hub_cache(tmp_path / f"cache{len(cached)}{offline}", cached))}
        return subprocess.run([sys.executable, "-m", "pipeline", "--params", str(params), "check"], cwd=ROOT,
                              env=env, capture_output=True, text=True, timeout=120)

    r = check(["org/owl", "org/sam", "org/clipseg"])
    assert r.returncode == 0, r.stderr
    r = check(["org/owl", "org/clipseg"])  # sam not fetched
    assert r.returncode == 2 and "ground.sam.model: org/sam is a hub id that is not in the hub cache" in r.stderr
    assert "make fetch MODEL=org/sam" in r.stderr and "ground.owlv2" not in r.stderr and "Traceback" not in r.stderr
    assert check([], offline="0").returncode == 0  # online, the backends fetch what they load
