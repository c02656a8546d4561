"""Typed, validated configuration.

``params.yaml`` has two global keys (``seed``, ``chunk_size``) and one section per stage. Each stage owns a
frozen dataclass for its section; :func:`build` turns a mapping into it, failing at start with a message
that names the offending key (``params.yaml: render.widht: unknown key ...``). Range checks live in each
config's ``__post_init__`` and use :func:`require`, so a bad value is reported the same way.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal, get_args, get_origin

import yaml

DEFAULT_PARAMS = Path("params.yaml")
GLOBAL_KEYS = ("seed", "chunk_size")


class ConfigError(ValueError):
    """A params key is unknown, ill-typed or out of range. The message names the key."""


class FieldError(ValueError):
    """Raised by ``__post_init__`` checks; :func:`build` prefixes the section and re-raises ConfigError."""

    def __init__(self, field: str, message: str):
        super().__init__(f"{field}: {message}")
        self.field = field
        self.message = message


def require(condition: bool, field: str, message: str) -> None:
    """Range/consistency check for a config field (use inside ``__post_init__``)."""
    if not condition:
        raise FieldError(field, message)


@dataclasses.dataclass(frozen=True)
class RunParams:
    """The global keys every stage reads: the run seed and the chunk size (samples per chunk file)."""

    seed: int = 0
    chunk_size: int = 64

    def __post_init__(self) -> None:
        require(self.seed >= 0, "seed", f"must be >= 0, got {self.seed}")
        require(1 <= self.chunk_size <= 100_000, "chunk_size", f"must be in [1, 100000], got {self.chunk_size}")


def load_params(path: str | Path = DEFAULT_PARAMS) -> dict[str, Any]:
    """Read a params YAML file into a dict (an empty file is an empty dict)."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"{path}: params file not found")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML: {exc}") from exc
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: top level must be a mapping, got {type(data).__name__}")
    return data


def check_sections(params: Mapping[str, Any], known_sections: typing.Iterable[str], source: str = "params") -> None:
    """Fail on a top-level key that is neither global nor a known section (a typo such as ``rendr:``), and on
    a known section that is not a mapping (``executor: ray`` for ``executor: {backend: ray}``), so every
    command stops at start with one line naming the key, whichever sections it goes on to read."""
    known = set(GLOBAL_KEYS) | set(known_sections)
    for key in params:
        if key not in known:
            raise ConfigError(f"{source}: unknown top-level key '{key}' (known: {', '.join(sorted(known))})")
        if key not in GLOBAL_KEYS:
            section(params, key, source)


def section(params: Mapping[str, Any], name: str, source: str = "params") -> dict[str, Any]:
    """A copy of the mapping ``params[name]``, for a caller to read or extend with overrides.

    A section that is absent or null (``train_grasp:`` with nothing under it, as YAML reads an emptied
    section) is ``{}``: every key at its default. Any other value that is not a mapping (a scalar, a list)
    raises ConfigError naming the key. Every reader of a section goes through here or :func:`build`."""
    return _mapping(params.get(name), name, source)


def _mapping(value: Any, key: str, source: str) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        shown = repr(value)
        shown = shown if len(shown) <= 40 else shown[:37] + "..."
        raise ConfigError(f"{source}: {key}: must be a mapping, got {type(value).__name__} {shown}")
    return dict(value)


def run_params(params: Mapping[str, Any], source: str = "params") -> RunParams:
    return build(RunParams, {k: params[k] for k in GLOBAL_KEYS if k in params}, section="", source=source)


def build(cls: type, data: Mapping[str, Any] | None, section: str, source: str = "params") -> Any:
    """Build the frozen dataclass ``cls`` from ``data`` (the ``section`` of the params), checking every key."""
    prefix = f"{section}." if section else ""
    data = _mapping(data, section or "params", source)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    for key in data:
        if key not in fields:
            raise ConfigError(
                f"{source}: {prefix}{key}: unknown key (known keys of '{section or 'globals'}': "
                f"{', '.join(fields)})"
            )
    hints = typing.get_type_hints(cls)
    kwargs = {}
    for name, field in fields.items():
        if name not in data:
            continue
        kwargs[name] = _coerce(data[name], hints[name], f"{prefix}{name}", source)
    try:
        return cls(**kwargs)
    except FieldError as exc:
        raise ConfigError(f"{source}: {prefix}{exc.field}: {exc.message}") from None


def _coerce(value: Any, tp: Any, key: str, source: str) -> Any:
    origin, args = get_origin(tp), get_args(tp)

    def fail(expected: str) -> typing.NoReturn:
        raise ConfigError(f"{source}: {key}: expected {expected}, got {value!r}")

    if tp is Any:
        return value
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        for option in (a for a in args if a is not type(None)):
            try:
                return _coerce(value, option, key, source)
            except ConfigError:
                pass
        fail(" or ".join(_name(a) for a in args))
    if origin is Literal:
        if value not in args:
            fail("one of " + ", ".join(repr(a) for a in args))
        return value
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            fail(f"a list ({_name(tp)})")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_coerce(v, args[0], f"{key}[{i}]", source) for i, v in enumerate(value))
        if len(value) != len(args):
            fail(f"a list of {len(args)} items")
        return tuple(_coerce(v, a, f"{key}[{i}]", source) for i, (v, a) in enumerate(zip(value, args)))
    if dataclasses.is_dataclass(tp):
        return build(tp, value, key, source)
    if tp is bool:
        if not isinstance(value, bool):
            fail("true or false")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            fail("an integer")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            fail("a number")
        if not math.isfinite(value):  # YAML .nan / .inf: no setting means "not a number" or "no limit"
            fail("a finite number")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            fail("a string")
        return value
    raise TypeError(f"unsupported config type {tp!r} for {key}")


def _name(tp: Any) -> str:
    return getattr(tp, "__name__", str(tp))


def to_dict(config: Any) -> dict[str, Any]:
    """A JSON-ready dict of a config (used in fingerprints and provenance)."""
    return dataclasses.asdict(config)
