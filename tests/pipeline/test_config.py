import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from pipeline.config import ConfigError, build, check_sections, load_params, require, run_params, section

ROOT = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Inner:
    k: int = 1

    def __post_init__(self):
        require(self.k > 0, "k", f"must be > 0, got {self.k}")


@dataclass(frozen=True)
class Cfg:
    width: int = 4
    ratio: float = 0.5
    name: str | None = None
    flag: bool = False
    inner: Inner = field(default_factory=Inner)

    def __post_init__(self):
        require(self.width >= 1, "width", f"must be >= 1, got {self.width}")


def test_defaults_and_coercion():
    c = build(Cfg, {"ratio": 1, "inner": {"k": 3}}, "sec")
    assert c == Cfg(ratio=1.0, inner=Inner(3))
    assert isinstance(c.ratio, float)


@pytest.mark.parametrize(
    "data, message",
    [
        ({"widht": 3}, "sec.widht: unknown key"),
        ({"width": "3"}, "sec.width: expected an integer"),
        ({"width": True}, "sec.width: expected an integer"),
        ({"width": 0}, "sec.width: must be >= 1, got 0"),
        ({"flag": "yes"}, "sec.flag: expected true or false"),
        ({"name": 5}, "sec.name: expected str or NoneType"),
        ({"inner": {"k": 0}}, "sec.inner.k: must be > 0"),
        ({"inner": {"kk": 1}}, "sec.inner.kk: unknown key"),
        ({"inner": 3}, "sec.inner: must be a mapping"),
    ],
)
def test_bad_values_name_the_key(data, message):
    with pytest.raises(ConfigError, match=message.replace(".", r"\.")):
        build(Cfg, data, "sec")


def test_globals_and_sections():
    assert run_params({"seed": 3, "chunk_size": 8}).chunk_size == 8
    with pytest.raises(ConfigError, match="chunk_size: must be in"):
        run_params({"chunk_size": 0})
    with pytest.raises(ConfigError, match="unknown top-level key 'rendr'"):
        check_sections({"seed": 1, "rendr": {}}, ["render"])


def test_section_is_a_copy_of_its_mapping_and_null_is_the_defaults():
    params = {"render": {"width": 64}, "ground": None}
    got = section(params, "render")
    assert got == {"width": 64}
    got["backend"] = "procedural"  # a caller adds its overrides to the copy ...
    assert params["render"] == {"width": 64}  # ... not to the params
    assert section(params, "ground") == {} and section(params, "grasp") == {}
    assert build(Cfg, section(params, "ground"), "ground") == Cfg()


@pytest.mark.parametrize("value, shown", [(3, "int 3"), ([1, 2], "list [1, 2]"), ("ray", "str 'ray'"),
                                          (True, "bool True"), ("x" * 100, "str '" + "x" * 36 + "...")],
                         ids=["number", "list", "word", "bool", "long-word-cut-to-40-chars"])
def test_a_section_that_is_not_a_mapping_names_its_key(value, shown):
    with pytest.raises(ConfigError) as info:
        section({"executor": value}, "executor", "p.yaml")
    assert str(info.value) == f"p.yaml: executor: must be a mapping, got {shown}"
    with pytest.raises(ConfigError, match="^p.yaml: executor: must be a mapping"):
        check_sections({"seed": 1, "executor": value}, ["executor"], "p.yaml")


def test_check_sections_leaves_the_globals_to_run_params():
    check_sections({"seed": 3, "chunk_size": 8, "render": None}, ["render"])  # no error: scalars belong there
    with pytest.raises(ConfigError, match="seed: expected an integer"):
        run_params({"seed": {"a": 1}})


def test_load_params_errors(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_params(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("seed: [1,\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_params(bad)
    lst = tmp_path / "list.yaml"
    lst.write_text("- 1\n")
    with pytest.raises(ConfigError, match="must be a mapping"):
        load_params(lst)


def _not_held(config, data, key: str) -> tuple[list[str], int]:
    """The keys of ``data`` (a params section) whose value the built ``config`` does not hold, and how many
    values were compared: a mapping is compared field by field, a list as a tuple, a number by value."""
    wrong, n = [], 0
    for k, v in (data or {}).items():
        got = getattr(config, k)
        if isinstance(v, dict):
            w, m = _not_held(got, v, f"{key}.{k}")
            wrong, n = wrong + w, n + m
        else:
            n += 1
            if (tuple(v) if isinstance(v, list) else v) != got:
                wrong.append(f"{key}.{k}: built {got!r}, the file says {v!r}")
    return wrong, n


def test_a_value_the_config_does_not_hold_is_found():
    assert _not_held(Cfg(width=4, inner=Inner(2)), {"width": 4, "inner": {"k": 3}}, "sec") == (
        ["sec.inner.k: built 2, the file says 3"], 2)


@pytest.mark.parametrize("path", ["params.yaml", "models/graspnet/train-data.yaml"])
def test_repo_params_are_valid(path):
    from pipeline.config import build
    from pipeline.runner import make_stage
    from stages import ORDER, PARAM_SECTIONS, get_stage
    from stages.grasp.train import TrainConfig

    params = load_params(ROOT / path)
    check_sections(params, PARAM_SECTIONS)
    wrong, compared = [], {}
    for name in ORDER:
        stage = make_stage(get_stage(name), params)
        assert (stage.run.seed, stage.run.chunk_size) == (params["seed"], params["chunk_size"]), name
        for section in (name, *stage.sections_read):  # each config holds every value the file sets
            w, compared[section] = _not_held(stage.config if section == name else stage.sections[section],
                                             params.get(section), section)
            wrong += w
    w, compared["train_grasp"] = _not_held(build(TrainConfig, params.get("train_grasp"), "train_grasp"),
                                           params.get("train_grasp"), "train_grasp")
    assert not wrong + w, wrong + w
    assert {s for s, n in compared.items() if n} == {s for s in (*ORDER, "train_grasp") if params.get(s)}  # none skipped


def test_train_grasp_params_fail_naming_the_key():
    from pipeline.config import build
    from stages.grasp.train import TrainConfig

    with pytest.raises(ConfigError, match="train_grasp.stpes: unknown key"):
        build(TrainConfig, {"stpes": 3}, "train_grasp")
    with pytest.raises(ConfigError, match="train_grasp.input_size: must be divisible by 4"):
        build(TrainConfig, {"input_size": 30}, "train_grasp")
    with pytest.raises(ConfigError, match="train_grasp.inputs: inputs must be"):
        build(TrainConfig, {"inputs": ["mask", "rgb"]}, "train_grasp")


def _cli(tmp_path, params_text, *args):
    p = tmp_path / "params.yaml"
    p.write_text(params_text)
    return subprocess.run([sys.executable, "-m", "pipeline", "--params", str(p), *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


def test_cli_fails_at_start_naming_the_key(tmp_path):
    r = _cli(tmp_path, "render:\n  widht: 416\n", "run", "render", "--data", str(tmp_path / "data"))
    assert r.returncode == 2
    assert "render.widht: unknown key" in r.stderr
    r = _cli(tmp_path, "render:\n  width: 8\n", "check")
    assert r.returncode == 2 and "render.width: must be in [32, 4096], got 8" in r.stderr
    r = _cli(tmp_path, "render:\n  backend: nope\n", "check")
    assert r.returncode == 2 and "render.backend: render: unknown backend 'nope' (available: diffusers, procedural)" in r.stderr
    r = _cli(tmp_path, "seed: 1\n", "run", "ground", "--data", str(tmp_path / "data"))
    assert r.returncode == 1 and "run the 'render' stage first" in r.stderr


def test_outside_the_environment_the_cli_says_how_to_run():
    """`python -m pipeline` without the project's packages (here: -S, no site-packages) explains itself."""
    import subprocess
    import sys
    from pathlib import Path

    r = subprocess.run([sys.executable, "-S", "-m", "pipeline", "check"], cwd=Path(__file__).resolve().parents[2],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "not the project's environment" in r.stderr and "make repro" in r.stderr
    assert "Traceback" not in r.stderr
