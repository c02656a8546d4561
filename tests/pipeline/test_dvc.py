"""dvc.yaml must say what the stage classes do: the command, the params keys, the code and data deps."""

from pathlib import Path

import yaml

from pipeline.runner import CORE_CODE
from stages import ORDER, get_stage

ROOT = Path(__file__).resolve().parents[2]
DVC = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]


def test_every_stage_is_in_the_dag_in_order():
    assert list(DVC) == list(ORDER)


def test_training_is_out_of_the_dag_and_the_weights_it_wrote_are_a_plain_dep():
    # dvc repro (and repro -f) never retrains: training is a Make target, the weights are committed files
    weights = "models/graspnet/graspnet.safetensors"
    assert not any("train-grasp" in entry["cmd"] for entry in DVC.values())
    assert not any(weights in (o if isinstance(o, str) else next(iter(o))) for e in DVC.values() for o in e.get("outs", []))
    assert weights in DVC["grasp"]["deps"] and weights in DVC["evaluate"]["deps"]
    make = (ROOT / "Makefile").read_text()
    assert "-m pipeline --params $(TRAIN_PARAMS) train-grasp" in make and "TRAIN_PARAMS := models/graspnet/train-data.yaml" in make


def test_cmd_params_and_deps_match_the_stage_declarations():
    for name in ORDER:
        cls, entry = get_stage(name), DVC[name]
        assert entry["cmd"] == f"python -m pipeline run {name}", name
        assert entry["params"] == [*cls.globals_read, name, *cls.sections_read], name
        deps = set(entry["deps"])
        code = set(CORE_CODE) | set(cls.code) | {"stages/__init__.py", f"stages/{name}" if (ROOT / "stages" / name).is_dir() else f"stages/{name}.py"}
        missing = {c for c in code if not any(c == d or c.startswith(f"{d}/") for d in deps)}  # a folder covers its files
        assert not missing, f"{name}: code deps missing from dvc.yaml: {sorted(missing)}"
        data = {d for d in deps if d.startswith("data/")}
        if name not in ("shard", "evaluate", "report"):
            wanted = {f"data/{s}" for s in ((cls.upstream,) if cls.upstream else ()) + cls.reads}
            assert data == wanted, f"{name}: data deps {sorted(data)} != {sorted(wanted)}"
        produced = {out if isinstance(out, str) else next(iter(out)) for e in DVC.values() for out in e.get("outs", [])}
        for dep in deps - data - produced:  # an output of another stage is absent on a clean clone
            assert (ROOT / dep).exists(), f"{name}: dep {dep} does not exist"


def test_shard_and_report_depend_on_every_stage_output():
    from stages.shard import SOURCES

    assert {f"data/{s}" for s in SOURCES} <= set(DVC["shard"]["deps"])
    assert {f"data/{s}" for s in ORDER if s != "report"} <= set(DVC["report"]["deps"])
    assert {"shards", "data/shard"} <= set(DVC["evaluate"]["deps"])


def test_dvc_config_turns_off_analytics_and_update_checks():
    text = (ROOT / ".dvc" / "config").read_text()
    assert "analytics = false" in text and "check_update = false" in text
