"""Settings from YAML into the core dataclasses, validated, with clear errors.

The YAML mirrors :class:`rwbr_tools.episode.EpisodeConfig`: top-level scalars (case, duration,
...) and one mapping per nested dataclass (gains, bounds, learner, true_params, nominal_params,
limits). Every default is the dataclass default, i.e. the paper's value where it gives one.
Unknown keys and bad values raise ValueError naming the key.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from pathlib import Path
from typing import Any

import yaml

from rwbr_tools.episode import EpisodeConfig


def _coerce(value: Any, hint: Any, key: str) -> Any:
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if dataclasses.is_dataclass(hint):
        if not isinstance(value, dict):
            raise ValueError(f"{key}: expected a mapping, got {value!r}")
        return build_dataclass(hint, value, prefix=f"{key}.")
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        if value is None and type(None) in args:
            return None
        inner = [a for a in args if a is not type(None)]
        return _coerce(value, inner[0], key)
    if origin is tuple:
        if not isinstance(value, list | tuple) or len(value) != len(args):
            raise ValueError(f"{key}: expected a list of {len(args)} values, got {value!r}")
        return tuple(
            _coerce(v, a, f"{key}[{i}]") for i, (v, a) in enumerate(zip(value, args, strict=True))
        )
    if hint is float:
        if isinstance(value, str) and value.strip().lower() in ("inf", ".inf", "infinity"):
            return math.inf
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ValueError(f"{key}: expected a number, got {value!r}")
        return float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"{key}: expected an integer, got {value!r}")
        return value
    if hint is bool:
        if not isinstance(value, bool):
            raise ValueError(f"{key}: expected true or false, got {value!r}")
        return value
    if hint is str:
        if not isinstance(value, str):
            raise ValueError(f"{key}: expected a string, got {value!r}")
        return value
    return value


def build_dataclass(cls: type, values: dict[str, Any], prefix: str = "", base: Any = None) -> Any:
    """``cls`` from ``values`` (unknown keys rejected), other fields from ``base`` or defaults."""
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(values) - names)
    if unknown:
        raise ValueError(
            f"unknown setting(s) {', '.join(prefix + u for u in unknown)}; "
            f"known: {', '.join(sorted(names))}"
        )
    kwargs = {}
    for name, value in values.items():
        hint = hints[name]
        if base is not None and dataclasses.is_dataclass(hint) and isinstance(value, dict):
            kwargs[name] = build_dataclass(hint, value, f"{prefix}{name}.", getattr(base, name))
        else:
            kwargs[name] = _coerce(value, hint, prefix + name)
    try:
        if base is not None:
            return dataclasses.replace(base, **kwargs)
        return cls(**kwargs)
    except ValueError as exc:
        raise ValueError(f"{prefix.rstrip('.') or cls.__name__}: {exc}") from exc


def read_settings(path: Path | str) -> dict[str, Any]:
    """The top-level mapping of a YAML (or JSON) settings file."""
    text = Path(path).read_text()
    try:
        data = yaml.safe_load(text) or {}
    except yaml.YAMLError as exc:
        raise ValueError(f"{path}: not valid YAML: {exc}") from exc
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping of settings at the top level")
    return data


def load_episode_config(
    path: Path | str | None,
    overrides: dict[str, Any] | None = None,
    base: EpisodeConfig | None = None,
) -> EpisodeConfig:
    """EpisodeConfig from a YAML file (or none) and then ``overrides`` (CLI flags)."""
    cfg = base if base is not None else EpisodeConfig()
    if path is not None:
        cfg = build_dataclass(EpisodeConfig, read_settings(path), base=cfg)
    if overrides:
        cfg = build_dataclass(EpisodeConfig, overrides, base=cfg)
    return cfg
