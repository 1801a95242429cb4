"""ROS parameters of every rwbr node, derived from the core dataclasses (one source of defaults).

A node's parameters are a :class:`NodeSchema`: *groups* (a dataclass instance whose fields become
``prefix.field`` parameters with that instance's values as defaults, e.g. ``gains.alpha0`` from
``TsmcGains()``) and *scalars* (plain settings of the node such as ``control_hz``). Building a
configuration runs the dataclasses' own ``__post_init__`` validation, so a bad value is refused
with the core's ValueError text, at start and on ``set_parameters``.

This module is pure (rclpy is imported only by :func:`bind`), so the launch-file test, the YAML
generator (``python -m rwbr_tools.ros_params --write-config config``) and the docs use it too.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rwbr_control.modes import MODES
from rwbr_control.tsmc import KappaBounds, TsmcGains
from rwbr_learner.factory import LearnerConfig
from rwbr_sim.disturbance import Disturbance
from rwbr_sim.params import NOMINAL_PARAMS, TRUE_PARAMS
from rwbr_sim.plant import ActuatorLimits

Value = bool | int | float | str | tuple


@dataclass(frozen=True)
class Scalar:
    """A plain node setting; ``check(value)`` raises ValueError for a bad value."""

    default: Value
    description: str
    check: Callable[[Any], None] | None = None


@dataclass(frozen=True)
class NodeSchema:
    """Every parameter of one node: dataclass groups and scalars."""

    node: str
    groups: Mapping[str, Any]  # prefix -> dataclass instance giving the defaults
    scalars: Mapping[str, Scalar]
    skip: Mapping[str, tuple[str, ...]] = field(default_factory=dict)  # prefix -> fields skipped

    def group_fields(self, prefix: str) -> list[str]:
        """The representable fields of group ``prefix`` (init fields of plain types)."""
        inst = self.groups[prefix]
        out = []
        for f in dataclasses.fields(inst):
            if not f.init or f.name.startswith("_") or f.name in self.skip.get(prefix, ()):
                continue
            if _representable(getattr(inst, f.name)):
                out.append(f.name)
        return out

    def defaults(self) -> dict[str, Value]:
        """Flat ``{name: default}`` of every parameter."""
        out: dict[str, Value] = {}
        for prefix, inst in self.groups.items():
            for name in self.group_fields(prefix):
                out[f"{prefix}.{name}"] = getattr(inst, name)
        for name, sc in self.scalars.items():
            out[name] = sc.default
        return out

    def build(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """The node configuration for flat ``values`` (missing keys: defaults).

        Returns ``{prefix: dataclass instance, scalar: value}``; raises ValueError with the
        reason (the core dataclass's own message for group fields).
        """
        defaults = self.defaults()
        unknown = [k for k in values if k not in defaults]
        if unknown:
            raise ValueError(f"unknown parameter(s) {unknown} for node {self.node}")
        cfg: dict[str, Any] = {}
        for prefix, inst in self.groups.items():
            kw = {}
            for name in self.group_fields(prefix):
                key = f"{prefix}.{name}"
                if key in values:
                    kw[name] = coerce(key, values[key], getattr(inst, name))
            try:
                cfg[prefix] = dataclasses.replace(inst, **kw) if kw else inst
            except (TypeError, ValueError) as exc:
                raise ValueError(str(exc)) from None
        for name, sc in self.scalars.items():
            v = coerce(name, values.get(name, sc.default), sc.default)
            if sc.check is not None:
                sc.check(v)
            cfg[name] = v
        return cfg

    def yaml_dict(self) -> dict[str, Any]:
        """Standard ROS 2 params YAML content: ``{node: {ros__parameters: {...}}}``."""
        params: dict[str, Any] = {}
        for key, v in self.defaults().items():
            node = params
            *path, last = key.split(".")
            for p in path:
                node = node.setdefault(p, {})
            node[last] = _yaml_value(v)
        return {self.node: {"ros__parameters": params}}


def _representable(v: object) -> bool:
    if isinstance(v, bool | int | float | str):
        return True
    return (
        isinstance(v, tuple)
        and len(v) > 0
        and all(isinstance(x, int | float) and not isinstance(x, bool) for x in v)
    )


def _yaml_value(v: Value) -> Any:
    if isinstance(v, tuple):
        return [_yaml_value(x) for x in v]
    if isinstance(v, float) and math.isinf(v):
        return ".inf" if v > 0 else "-.inf"  # a string: rcl's YAML parser has no float inf
    return v


def _to_float(key: str, v: Any) -> float:
    if isinstance(v, str):
        s = v.strip().lower()
        table = {".inf": math.inf, "inf": math.inf, "-.inf": -math.inf, "-inf": -math.inf}
        if s in table:
            return table[s]
    if isinstance(v, bool):
        raise ValueError(f"parameter {key} must be a number, got {v!r}")
    try:
        return float(v)
    except (TypeError, ValueError):
        raise ValueError(f"parameter {key} must be a number, got {v!r}") from None


def coerce(key: str, v: Any, default: Value) -> Value:
    """``v`` converted to the type of ``default``; ValueError naming ``key`` otherwise."""
    if isinstance(default, bool):
        if isinstance(v, bool):
            return v
        if isinstance(v, str) and v.lower() in ("true", "false"):
            return v.lower() == "true"
        raise ValueError(f"parameter {key} must be a bool, got {v!r}")
    if isinstance(default, int):
        f = _to_float(key, v)
        if not (math.isfinite(f) and f == int(f)):
            raise ValueError(f"parameter {key} must be an integer, got {v!r}")
        return int(f)
    if isinstance(default, float):
        return _to_float(key, v)
    if isinstance(default, str):
        if not isinstance(v, str):
            raise ValueError(f"parameter {key} must be a string, got {v!r}")
        return v
    if isinstance(default, tuple):
        if isinstance(v, str | bytes) or not hasattr(v, "__len__"):
            raise ValueError(f"parameter {key} must be a list, got {v!r}")
        if len(v) != len(default) and key != "disturbance.freqs":
            raise ValueError(f"parameter {key} needs {len(default)} values, got {len(v)}")
        return tuple(coerce(f"{key}[{i}]", x, default[0]) for i, x in enumerate(v))
    raise ValueError(f"parameter {key} has an unsupported type")  # pragma: no cover


# --- checks of scalars ------------------------------------------------------------------------


def positive(name: str) -> Callable[[Any], None]:
    def check(v: Any) -> None:
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be finite and > 0, got {v!r}")

    return check


def positive_or_inf(name: str) -> Callable[[Any], None]:
    def check(v: Any) -> None:
        if not (v > 0):
            raise ValueError(f"{name} must be > 0 (inf: off), got {v!r}")

    return check


def non_negative(name: str) -> Callable[[Any], None]:
    def check(v: Any) -> None:
        if not (v >= 0):
            raise ValueError(f"{name} must be >= 0, got {v!r}")

    return check


def one_of(name: str, choices: tuple[str, ...]) -> Callable[[Any], None]:
    def check(v: Any) -> None:
        if v not in choices:
            raise ValueError(f"{name} must be one of {choices}, got {v!r}")

    return check


def _q_diag(v: Any) -> None:
    if not all(math.isfinite(x) and x >= 0 for x in v):
        raise ValueError(f"q_diag must be finite and >= 0, got {v!r}")


def _fall(v: Any) -> None:
    if not (0.0 < v <= math.pi):
        raise ValueError(f"fall_angle must be in (0, pi], got {v!r}")


EXECUTORS = ("events", "single")

_common = {
    "executor": Scalar(
        "events", "rclpy executor: events (EventsExecutor) or single", one_of("executor", EXECUTORS)
    ),
    "diagnostics_hz": Scalar(1.0, "rate of /diagnostics (wall clock)", positive("diagnostics_hz")),
    "rt_priority": Scalar(
        0,
        "SCHED_FIFO priority of the process, 1-99 (0: normal scheduling); needs CAP_SYS_NICE, "
        "falls back to normal scheduling with a warning",
        lambda v: _rt_priority(v),
    ),
}


def _rt_priority(v: Any) -> None:
    if not (0 <= int(v) <= 99):
        raise ValueError(f"rt_priority must be in 0..99, got {v!r}")


SIM_SCHEMA = NodeSchema(
    node="plant_sim",
    groups={"plant": TRUE_PARAMS, "disturbance": Disturbance(case=1), "limits": ActuatorLimits()},
    skip={"disturbance": ("pulses",)},
    scalars={
        "rate_hz": Scalar(
            200.0, "integration and publish rate of Imu/JointState", positive("rate_hz")
        ),
        "telemetry_hz": Scalar(50.0, "rate of the sim telemetry", positive("telemetry_hz")),
        "cmd_timeout": Scalar(
            0.1, "s: a command older than this is stale -> zero torque", positive("cmd_timeout")
        ),
        "max_abs_tau": Scalar(
            math.inf, "commands with |tau| above this are rejected", positive_or_inf("max_abs_tau")
        ),
        "phi0": Scalar(0.1, "initial roll angle, rad"),
        "phi_dot0": Scalar(0.0, "initial roll rate, rad/s"),
        "max_step": Scalar(1e-3, "s: RK4 step bound", positive("max_step")),
        "fall_angle": Scalar(math.pi / 3, "rad: |phi| above this is a fall", _fall),
        "q_diag": Scalar((1.0, 1.0), "Q = diag(q1, q2) of the ground-truth state cost", _q_diag),
        "duration": Scalar(
            0.0, "s of plant time, then the sim stops (0: run forever)", non_negative("duration")
        ),
        "loop": Scalar(
            "thread",
            "real-time stepping: thread (a deadline loop in its own thread) or timer (an rclpy "
            "timer on the executor)",
            one_of("loop", ("thread", "timer")),
        ),
        "wait_for_command": Scalar(
            True, "real time: hold the initial state until the first command arrives"
        ),
        "wait_subscribers": Scalar(
            1,
            "hold the initial state (publishing nothing) until the IMU has this many matched "
            "subscriptions (e.g. controller + recorder): no message is lost to a late DDS match",
            non_negative("wait_subscribers"),
        ),
        "wait_telemetry_subscribers": Scalar(
            0,
            "the same for the sim telemetry (e.g. a monitor + recorder)",
            non_negative("wait_telemetry_subscribers"),
        ),
        "publish_clock": Scalar(False, "run on sim time: publish /clock, stamp with sim time"),
        "speed": Scalar(
            1.0,
            "sim time / wall time when publish_clock (0: as fast as possible)",
            non_negative("speed"),
        ),
        "lockstep_period": Scalar(
            0.0,
            "s: control period to wait for a command at (0: off)",
            non_negative("lockstep_period"),
        ),
        "lockstep_learner_period": Scalar(
            0.0,
            "s: learner period to wait for kappa at (0: off)",
            non_negative("lockstep_learner_period"),
        ),
        "lockstep_timeout": Scalar(
            1.0,
            "wall s to wait for a command before advancing anyway",
            positive("lockstep_timeout"),
        ),
        "kappa_wait_timeout": Scalar(
            0.2, "wall s to wait for kappa before advancing anyway", positive("kappa_wait_timeout")
        ),
        "start_timeout": Scalar(
            30.0, "wall s to wait at t = 0 for the other nodes", positive("start_timeout")
        ),
        **_common,
    },
)

CONTROLLER_SCHEMA = NodeSchema(
    node="tsmc_controller",
    groups={"gains": TsmcGains(), "bounds": KappaBounds(), "nominal": NOMINAL_PARAMS},
    scalars={
        "mode": Scalar("rs-tsmc", "controller mode", one_of("mode", MODES)),
        "control_hz": Scalar(50.0, "control rate", positive("control_hz")),
        "grid_tolerance": Scalar(
            0.002,
            "s: a sample this early still triggers the step of the next control instant "
            "(keep it below half the sensor period)",
            positive("grid_tolerance"),
        ),
        "state_timeout": Scalar(
            0.05, "s: an IMU sample older than this is stale: no command", positive("state_timeout")
        ),
        "max_abs_phi": Scalar(
            math.pi, "rad: IMU roll beyond this is rejected", positive_or_inf("max_abs_phi")
        ),
        "q_diag": Scalar((1.0, 1.0), "Q = diag(q1, q2) of eq. 11", _q_diag),
        "r": Scalar(1.0, "R of eq. 11", positive("r")),
        **_common,
    },
)

LEARNER_SCHEMA = NodeSchema(
    node="radp_learner",
    groups={
        "learner": LearnerConfig(),
        "gains": TsmcGains(),
        "bounds": KappaBounds(),
        "nominal": NOMINAL_PARAMS,
    },
    scalars={
        "mode": Scalar("rs-tsmc", "controller mode the learner serves", one_of("mode", MODES)),
        "learner_hz": Scalar(25.0, "learner rate", positive("learner_hz")),
        "kappa_horizon": Scalar(
            0.1, "s: validity horizon z of each published kappa", positive("kappa_horizon")
        ),
        "trigger": Scalar(
            "samples",
            "samples: tick on the telemetry of each learner instant; "
            "timer: tick on a timer of the node clock",
            one_of("trigger", ("samples", "timer")),
        ),
        "q_diag": Scalar((1.0, 1.0), "Q = diag(q1, q2) of eq. 11", _q_diag),
        "r": Scalar(1.0, "R of eq. 11", positive("r")),
        "weights_file": Scalar("", "JSON weights: loaded at start if it exists, saved on exit"),
        "save_on_shutdown": Scalar(True, "save weights to weights_file on shutdown"),
        "reset_learner": Scalar(0, "change the value to reset the learner's weights"),
        **_common,
    },
)

HIL_SCHEMA = NodeSchema(
    node="hil_bridge",
    groups={},
    scalars={
        "robot_host": Scalar("127.0.0.1", "robot address for torque commands"),
        "robot_port": Scalar(47001, "robot UDP port for torque commands"),
        "listen_host": Scalar("127.0.0.1", "address to receive state packets on"),
        "listen_port": Scalar(47000, "UDP port to receive state packets on"),
        "state_timeout": Scalar(
            0.1,
            "s: a state packet older than this (robot clock) is stale",
            positive("state_timeout"),
        ),
        "cmd_timeout": Scalar(
            0.1, "s: commands older than this are not forwarded", positive("cmd_timeout")
        ),
        "poll_hz": Scalar(1000.0, "socket poll rate", positive("poll_hz")),
        **_common,
    },
)

SCHEMAS: dict[str, NodeSchema] = {
    s.node: s for s in (SIM_SCHEMA, CONTROLLER_SCHEMA, LEARNER_SCHEMA, HIL_SCHEMA)
}


# --- rclpy binding ----------------------------------------------------------------------------


class BoundParams:
    """A schema bound to a live node: declared parameters, the current config, the validator."""

    def __init__(
        self,
        node: Any,
        schema: NodeSchema,
        on_change: Callable[[dict[str, Any], set[str]], None] | None = None,
        frozen: tuple[str, ...] = (),
    ) -> None:
        from rcl_interfaces.msg import ParameterDescriptor

        self.node = node
        self.schema = schema
        self.on_change = on_change
        self.frozen = frozen
        self.values: dict[str, Any] = {}
        for key, default in schema.defaults().items():
            desc = ParameterDescriptor(dynamic_typing=True, description=self._doc(key))
            p = node.declare_parameter(key, _ros_value(default), desc)
            self.values[key] = p.value
        self.config = schema.build(self.values)  # ValueError: the node refuses to start
        node.add_on_set_parameters_callback(self._on_set)

    def _doc(self, key: str) -> str:
        sc = self.schema.scalars.get(key)
        return (
            sc.description
            if sc
            else f"field of {type(self.schema.groups[key.split('.')[0]]).__name__}"
        )

    def _on_set(self, params: list[Any]) -> Any:
        from rcl_interfaces.msg import SetParametersResult

        new = dict(self.values)
        changed = set()
        for p in params:
            if p.name in new:
                new[p.name] = p.value
                changed.add(p.name)
        if not changed:
            return SetParametersResult(successful=True)
        fixed = sorted(k for k in changed if k in self.frozen and new[k] != self.values[k])
        if fixed:
            return SetParametersResult(
                successful=False, reason=f"{fixed} are read at start only: restart the node"
            )
        try:
            cfg = self.schema.build(new)
        except ValueError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        self.values, self.config = new, cfg
        if self.on_change is not None:
            self.on_change(cfg, changed)
        return SetParametersResult(successful=True)


def _ros_value(v: Value) -> Any:
    if isinstance(v, tuple):
        return [float(x) if isinstance(x, float) else x for x in v]
    return v


def ros_args(values: Mapping[str, Any]) -> list[str]:
    """``-p key:=value`` arguments (without ``--ros-args``) for ``values``."""
    out: list[str] = []
    for k, v in values.items():
        if isinstance(v, bool):
            s = "true" if v else "false"
        elif isinstance(v, tuple | list):
            s = "[" + ",".join(repr(float(x)) for x in v) + "]"
        elif isinstance(v, float):
            s = repr(v) if math.isfinite(v) else (".inf" if v > 0 else "-.inf")
        else:
            s = str(v)
        out += ["-p", f"{k}:={s}"]
    return out


def write_config(directory: Path) -> list[Path]:
    """Write ``<node>.yaml`` with every default of every node into ``directory``."""
    import yaml

    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, schema in SCHEMAS.items():
        path = directory / f"{name}.yaml"
        head = f"# Defaults of {name} (generated by python -m rwbr_tools.ros_params).\n"
        path.write_text(head + yaml.safe_dump(schema.yaml_dict(), sort_keys=False))
        paths.append(path)
    return paths


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="rwbr node parameters")
    ap.add_argument("--write-config", type=Path, help="write <node>.yaml defaults into DIR")
    args = ap.parse_args(argv)
    if args.write_config:
        for p in write_config(args.write_config):
            print(p)
        return 0
    for schema in SCHEMAS.values():
        print(f"[{schema.node}]")
        for k, v in schema.defaults().items():
            print(f"  {k} = {v!r}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
