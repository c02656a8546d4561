"""The bad-input corpus, params files: ``python -m pipeline check`` on the defaults with an unknown key, an
out-of-range value or a wrong type in every section and in the globals, or a file that is not YAML, must exit
with code 2 and an error naming the key (see ``tests/bad_input.py``). A section or key of the wrong shape (a
number, list or word where a mapping belongs, a mapping where a value belongs) must do the same in one line, for
``check`` and for ``run``, ``export`` and ``preview``; a null section is its defaults.

    pytest --collect-only -q tests/pipeline/test_bad_input_corpus_params.py     # the kinds and their count
"""

from __future__ import annotations

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from bad_input import ROOT, Case, Env, kind
from pipeline.cli import main
from stages import PARAM_SECTIONS


# --- params: python -m pipeline check ------------------------------------------------------------------------------
def _deep_merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _check(env: Env, params: dict | str) -> tuple[int, str]:
    path = env.tmp / "params.yaml"
    path.write_text(params if isinstance(params, str) else yaml.safe_dump(params))
    capsys = env.fixture("capsys")
    capsys.readouterr()
    rc = main(["--params", str(path), "check"])
    return rc, capsys.readouterr().err


def params_case(overlay: dict | str, message: str) -> Case:
    """``python -m pipeline check`` on the defaults (which pass) with ``overlay``: exit code 2, an error naming
    the key. A str overlay is the whole params file."""

    def case(env: Env) -> None:
        assert _check(env, {}) == (0, "")  # the defaults pass, so the overlay is what fails
        rc, err = _check(env, overlay if isinstance(overlay, str) else _deep_merge({}, overlay))
        assert rc == 2, err
        assert err.startswith("error: ") and message in err, err

    return case


def params_subprocess(env: Env) -> None:
    """The real command line: ``python -m pipeline --params F check`` exits 2 naming the key."""
    path = env.tmp / "params.yaml"
    path.write_text(yaml.safe_dump({"seed": 3, "rendr": {"width": 64}}))
    proc = subprocess.run([sys.executable, "-m", "pipeline", "--params", str(path), "check"], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "unknown top-level key 'rendr'" in proc.stderr and "Traceback" not in proc.stderr


# --- params of the wrong shape: every command ends in one line, never a traceback (issue 16) -------------------------
WRONG_SHAPES = (3, [1], "ray")  # a number, a list, a word: ``executor: ray`` is a slip for ``executor: {backend: ray}``


def _write(env: Env, params: dict) -> Path:
    path = env.tmp / "params.yaml"
    path.write_text(yaml.safe_dump(params))
    return path


def _one_error_line(rc: int, err: str, message: str) -> None:
    assert rc == 2, err
    assert err.startswith("error: ") and err.count("\n") == 1 and err.endswith("\n"), err
    assert message in err and "Traceback" not in err, err


def shape_case(name: str) -> Case:
    """Top-level section ``name`` given as a number, a list and a word: ``check`` exits 2 with the one line
    ``error: <file>: <name>: must be a mapping, got <type> <value>``. Null (an emptied section) is its defaults."""

    def case(env: Env) -> None:
        path = env.tmp / "params.yaml"
        for value in WRONG_SHAPES:
            rc, err = _check(env, {name: value})
            assert (rc, err) == (2, f"error: {path}: {name}: must be a mapping, got {type(value).__name__} {value!r}\n")
        assert _check(env, {name: None}) == (0, "")

    return case


def command_case(overlay: dict, message: str, command: str = "run") -> Case:
    """A command other than ``check`` on the defaults with ``overlay``: exit 2, one error line naming the key,
    and nothing written. ``run`` is ``run dedup`` (it reads its own section, the executor's and, for the
    cross-stage checks, every stage's); ``export`` and ``preview`` read ``shard.out_dir``."""

    def case(env: Env) -> None:
        path, data, out = _write(env, overlay), env.tmp / "data", env.tmp / "out"
        argv = {"run": ["run", "dedup", "--data", str(data), "--no-progress"],
                "export": ["export", "jacquard", "--out", str(out)],
                "preview": ["preview", "--out", str(out / "p.png")]}[command]
        capsys = env.fixture("capsys")
        capsys.readouterr()
        rc = main(["--params", str(path), *argv])
        _one_error_line(rc, capsys.readouterr().err, message)
        assert not data.exists() and not out.exists()

    return case


def backend_override_case(env: Env) -> None:
    """``make_stage`` with a ``--backend`` override copies the section to add the backend: a section that is a
    word fails naming it, as without the override (tests and benchmarks call make_stage without the CLI)."""
    from pipeline.config import ConfigError
    from pipeline.runner import make_stage
    from stages import get_stage

    with pytest.raises(ConfigError, match=r"^params: scenes: must be a mapping, got str 'template'$"):
        make_stage(get_stage("scenes"), {"scenes": "template"}, backend="template")
    assert make_stage(get_stage("scenes"), {"scenes": None}, backend="template").config.backend == "template"


def _leaves(cls: type, prefix: str):
    """(dotted key, whether a mapping belongs there) for every init field of config dataclass ``cls``, nested
    sections included (a field whose default is a dataclass, or a dict such as ``executor.stages``)."""
    import dataclasses

    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        key = f"{prefix}.{f.name}"
        default = f.default_factory() if f.default_factory is not dataclasses.MISSING else f.default
        yield key, dataclasses.is_dataclass(default) or isinstance(default, dict)
        if dataclasses.is_dataclass(default):
            yield from _leaves(type(default), key)


def _nested(key: str, value) -> dict:
    out = value
    for part in reversed(key.split(".")):
        out = {part: out}
    return out


def every_key_wrong_shape(env: Env) -> None:
    """Every key of every section, the wrong shape: a mapping where a value belongs (``render.width: {a: 1}``
    -> ``render.width: expected ...``), a number, a list or a word where a mapping belongs
    (``render.procedural: 3`` -> ``render.procedural: must be a mapping``). Each fails ``check`` with one line."""
    from pipeline.executors import ExecutorParams
    from stages import ORDER, get_stage
    from stages.grasp.train import TrainConfig

    configs = {name: get_stage(name).config_cls for name in ORDER} | {"train_grasp": TrainConfig,
                                                                      "executor": ExecutorParams}
    tried = 0
    for section, cls in configs.items():
        for key, mapping in _leaves(cls, section):
            for value in (WRONG_SHAPES if mapping else ({"a": 1},)):
                rc, err = _check(env, _nested(key, value))
                _one_error_line(rc, err, f"{key}: must be a mapping" if mapping else f"{key}: expected")
                tried += 1
    assert tried > 200  # about 250 keys: the walk reached the nested sections


def executor_word_subprocess(env: Env) -> None:
    """The real command line: ``executor: ray`` makes ``run`` exit 2 with one line, no traceback."""
    path = _write(env, {"executor": "ray"})
    proc = subprocess.run([sys.executable, "-m", "pipeline", "--params", str(path), "run", "dedup", "--data",
                           str(env.tmp / "data"), "--no-progress"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    _one_error_line(proc.returncode, proc.stderr, "executor: must be a mapping, got str 'ray'")


# --- the corpus -------------------------------------------------------------------------------------------------------
_NAN, _INF = float("nan"), float("inf")

CASES = [
    # params: an unknown key and an out-of-range value for every section, and the globals
    kind(params_case({"scenes": {"num_scene": 3}}, "scenes.num_scene: unknown key"), "params-scenes-unknown-key"),
    kind(params_case({"scenes": {"num_scenes": 0}}, "scenes.num_scenes: must be in [1, 1e8], got 0"), "params-scenes-out-of-range"),
    kind(params_case({"dedup": {"treshold": 0.5}}, "dedup.treshold: unknown key"), "params-dedup-unknown-key"),
    kind(params_case({"dedup": {"threshold": 1.5}}, "dedup.threshold: must be in (0, 1], got 1.5"), "params-dedup-out-of-range"),
    kind(params_case({"render": {"widht": 64}}, "render.widht: unknown key"), "params-render-unknown-key"),
    kind(params_case({"render": {"width": 16}}, "render.width: must be in [32, 4096], got 16"), "params-render-out-of-range"),
    kind(params_case({"ground": {"min_obj_area": 3}}, "ground.min_obj_area: unknown key"), "params-ground-unknown-key"),
    kind(params_case({"ground": {"min_object_area": 0}}, "ground.min_object_area: must be >= 1, got 0"),
         "params-ground-out-of-range"),
    kind(params_case({"grasp": {"net": {"per_parts": 3}}}, "grasp.net.per_parts: unknown key"), "params-grasp-unknown-key"),
    kind(params_case({"grasp": {"net": {"per_part": 0}}}, "grasp.net.per_part: must be in [1, 1000], got 0"),
         "params-grasp-out-of-range"),
    kind(params_case({"filter": {"clena": True}}, "filter.clena: unknown key"), "params-filter-unknown-key"),
    kind(params_case({"filter": {"max_jaw_overlap": 1.0}}, "filter.max_jaw_overlap: must be in [0, 1), got 1.0"),
         "params-filter-out-of-range"),
    kind(params_case({"split": {"base_frac": 0.5}}, "split.base_frac: unknown key"), "params-split-unknown-key"),
    # the template's partition is the split rule's now (domain/catalog/sides.py): an old params file that still
    # draws it by seed, or sets its share apart from split.base_fraction, fails naming the key
    kind(params_case({"scenes": {"balance": {"partition_seed": 0}}}, "scenes.balance.partition_seed: unknown key"),
         "params-scenes-removed-partition-seed"),
    kind(params_case({"scenes": {"balance": {"new_categories": 0.3}}}, "scenes.balance.new_categories: unknown key"),
         "params-scenes-removed-new-categories"),
    kind(params_case({"split": {"base_fraction": 1.0}}, "split.base_fraction: must be in (0, 1), got 1.0"),
         "params-split-out-of-range"),
    kind(params_case({"shard": {"max_row": 3}}, "shard.max_row: unknown key"), "params-shard-unknown-key"),
    kind(params_case({"shard": {"max_rows": 0}}, "shard.max_rows: must be >= 1, got 0"), "params-shard-out-of-range"),
    kind(params_case({"evaluate": {"baseline": True}}, "evaluate.baseline: unknown key"), "params-evaluate-unknown-key"),
    kind(params_case({"evaluate": {"teacher_per_part": [0]}}, "evaluate.teacher_per_part: needs one or more values in [1, 1000]"),
         "params-evaluate-out-of-range"),
    kind(params_case({"evaluate": {"max_images": 0}}, "evaluate.max_images: must be >= 1 (or null for all), got 0"),
         "params-evaluate-max-images"),
    kind(params_case({"report": {"metric": "m.json"}}, "report.metric: unknown key"), "params-report-unknown-key"),
    kind(params_case({"report": {"metrics": ""}}, "report.metrics: must be a file path, got ''"),
         "params-report-out-of-range"),
    kind(params_case({"executor": {"wokers": 2}}, "executor.wokers: unknown key"), "params-executor-unknown-key"),
    kind(params_case({"executor": {"ray": {"num_cpus": 0}}}, "executor.ray.num_cpus: must be > 0, got 0"),
         "params-executor-out-of-range"),
    kind(params_case({"report": {"metrics": 5}}, "report.metrics: expected a string, got 5"), "params-report-wrong-type"),
    kind(params_case({"train_grasp": {"step": 3}}, "train_grasp.step: unknown key"), "params-train-grasp-unknown-key"),
    kind(params_case({"train_grasp": {"lr": 0.0}}, "train_grasp.lr: must be > 0"), "params-train-grasp-out-of-range"),
    kind(params_case({"seed": -1}, "seed: must be >= 0, got -1"), "params-seed-out-of-range"),
    kind(params_case({"seed": "abc"}, "seed: expected an integer, got 'abc'"), "params-seed-wrong-type"),
    kind(params_case({"chunk_size": 0}, "chunk_size: must be in [1, 100000], got 0"), "params-chunk-size-out-of-range"),
    kind(params_case({"rendr": {"width": 64}}, "unknown top-level key 'rendr'"), "params-unknown-section"),
    kind(params_case({"filter": [1, 2]}, "filter: must be a mapping, got list"), "params-section-not-a-mapping"),
    kind(params_case({"ground": {"sam": {"mask_threshold": _NAN}}}, "ground.sam.mask_threshold: expected a finite number, got nan"),
         "params-nan"),
    kind(params_case({"scenes": {"openai": {"timeout_s": _INF}}}, "scenes.openai.timeout_s: expected a finite number, got inf"),
         "params-inf"),
    kind(params_case("seed: [1\nchunk_size: 8\n", "not valid YAML"), "params-invalid-yaml"),
    # params of the wrong shape: every top-level section, nested sections, the globals, every key; other commands
    *[kind(shape_case(name), f"params-{name.replace('_', '-')}-wrong-shape") for name in PARAM_SECTIONS],
    kind(params_case({"render": {"procedural": 3}}, "render.procedural: must be a mapping, got int 3"),
         "params-nested-section-number"),
    kind(params_case({"grasp": {"net": [1]}}, "grasp.net: must be a mapping, got list [1]"), "params-nested-section-list"),
    kind(params_case({"render": {"width": {"a": 1}}}, "render.width: expected an integer, got {'a': 1}"),
         "params-value-mapping"),
    kind(params_case({"seed": {"a": 1}}, "seed: expected an integer, got {'a': 1}"), "params-seed-mapping"),
    kind(params_case({"chunk_size": [1]}, "chunk_size: expected an integer, got [1]"), "params-chunk-size-list"),
    kind(params_case({"executor": {"stages": 3}}, "executor.stages: must be a mapping"), "params-executor-stages-number"),
    kind(every_key_wrong_shape, "params-every-key-wrong-shape"),
    kind(command_case({"executor": "ray"}, "executor: must be a mapping, got str 'ray'"), "run-executor-word"),
    kind(command_case({"train_grasp": 3}, "train_grasp: must be a mapping, got int 3"), "run-train-grasp-number"),
    kind(command_case({"train_grasp": [1]}, "train_grasp: must be a mapping, got list [1]"), "run-train-grasp-list"),
    kind(command_case({"dedup": [1]}, "dedup: must be a mapping, got list [1]"), "run-own-section-list"),
    kind(command_case({"report": "x"}, "report: must be a mapping, got str 'x'"), "run-other-section-word"),
    kind(command_case({"render": {"procedural": 3}}, "render.procedural: must be a mapping"), "run-nested-section"),
    kind(command_case({"seed": {"a": 1}}, "seed: expected an integer"), "run-seed-mapping"),
    kind(command_case({"shard": 3}, "shard: must be a mapping, got int 3", "export"), "export-shard-number"),
    kind(command_case({"shard": {"out_dir": {"a": 1}}}, "shard.out_dir: expected a string", "export"),
         "export-shard-out-dir-mapping"),
    kind(command_case({"shard": [1]}, "shard: must be a mapping, got list [1]", "preview"), "preview-shard-list"),
    kind(command_case({"shard": {"out_dir": 5}}, "shard.out_dir: expected a string, got 5", "preview"),
         "preview-shard-out-dir-number"),
    kind(backend_override_case, "params-backend-override-wrong-shape"),
    kind(executor_word_subprocess, "run-executor-word-command-line"),
    kind(params_subprocess, "params-check-command-line"),
]


@pytest.mark.parametrize("case", CASES)
def test_bad_input(case: Case, tmp_path: Path, request: pytest.FixtureRequest) -> None:
    case(Env(tmp_path, request))
