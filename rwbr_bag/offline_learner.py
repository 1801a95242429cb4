"""``rwbr replay BAG --offline-learner``: rerun the learner core on a bag, no ROS.

Feeds every recorded controller telemetry sample (``/rwbr/control/telemetry``, fields of
``msg_defs.fields.CONTROL_FIELDS``) to a learner core built by ``rwbr_learner.factory``
(``observe`` each sample, ``tick`` on the learner grid of period ``1/learner_hz`` of the
telemetry time ``t``, as ``learner`` does with ``trigger: samples``), and compares the gain
corrections it returns with the ones recorded on ``/rwbr/learner/kappa``, matched by stamp (a
kappa is stamped with the stamp of the telemetry it was computed from).
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from msg_defs import CONTROL_TELEMETRY, DEFAULT_NAMESPACE, GAIN_CORRECTION
from rwbr_bag.reader import Decoder, iter_messages
from rwbr_learner.base import ControlSample
from rwbr_learner.factory import learner_from_settings
from rwbr_learner.learner_params import LEARNER_SCHEMA
from rwbr_learner.tick_grid import DUPLICATE, OUT_OF_ORDER, LearnerClock


@dataclass
class KappaRecord:
    """One gain correction with the stamp of the telemetry it answers."""

    stamp_ns: int
    d_alpha1: float
    d_beta1: float


@dataclass
class OfflineResult:
    """Outcome of one offline run."""

    samples: int = 0
    produced: list[KappaRecord] = field(default_factory=list)
    recorded: list[KappaRecord] = field(default_factory=list)
    matched: int = 0
    max_abs_diff: float = 0.0
    missing: int = 0  # recorded stamps the offline learner produced nothing for
    tolerance: float = 1e-6

    @property
    def reproduced(self) -> bool:
        return bool(self.recorded) and self.missing == 0 and self.max_abs_diff <= self.tolerance

    def summary(self) -> str:
        verdict = "REPRODUCED" if self.reproduced else "NOT reproduced"
        return (
            f"offline learner: {self.samples} telemetry samples, {len(self.produced)} corrections "
            f"computed, {len(self.recorded)} recorded; {self.matched} matched by stamp, "
            f"{self.missing} recorded without an offline counterpart, max |diff| "
            f"{self.max_abs_diff:.3g} (tolerance {self.tolerance:g}): {verdict}"
        )


def _flatten(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flatten(v, key + "."))
        else:
            out[key] = v
    return out


def learner_config(params_file: Path | None, overrides: dict[str, Any]) -> dict[str, Any]:
    """The learner configuration: defaults, then the node's YAML file, then overrides."""
    values: dict[str, Any] = {}
    if params_file is not None:
        import yaml

        doc = yaml.safe_load(params_file.read_text()) or {}
        # the node's section: ``learner``, ``/**/learner`` or ``/ns/learner``
        keys = [k for k in doc if str(k).rsplit("/", 1)[-1] == LEARNER_SCHEMA.node]
        node = doc[keys[0]] if keys else doc
        values.update(_flatten(node.get("ros__parameters", node)))
    values.update(overrides)
    known = LEARNER_SCHEMA.defaults()
    return LEARNER_SCHEMA.build({k: v for k, v in values.items() if k in known})


def run_offline(
    bag: str | Path,
    params_file: Path | None = None,
    overrides: dict[str, Any] | None = None,
    tolerance: float = 1e-6,
    namespace: str = DEFAULT_NAMESPACE,
) -> OfflineResult:
    """Replay the telemetry of graph ``namespace`` in the bag through a fresh learner core;
    compare with the recorded kappa."""
    telemetry, corrections = (
        CONTROL_TELEMETRY.in_namespace(namespace),
        GAIN_CORRECTION.in_namespace(namespace),
    )

    cfg = learner_config(params_file, overrides or {})
    learner = learner_from_settings(cfg)
    clock = LearnerClock(1.0 / cfg["learner_hz"])
    bounds = cfg["bounds"]
    dec = Decoder(bag)
    res = OfflineResult(tolerance=tolerance)
    for m in iter_messages(bag, [telemetry, corrections]):
        msg = dec.decode(m)
        stamp = int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec)
        if m.topic == corrections:
            res.recorded.append(KappaRecord(stamp, float(msg.vector.x), float(msg.vector.y)))
            continue
        v = {str(n): float(x) for n, x in zip(msg.name, msg.position, strict=False)}
        try:
            sample = ControlSample.from_values(v)
        except KeyError:
            continue
        if clock.admit(sample.t) in (DUPLICATE, OUT_OF_ORDER):
            continue  # re-sent or out of order: the node ignores it too
        learner.observe(sample)
        res.samples += 1
        if clock.due(sample.t):
            out = learner.tick(sample.t)
            kappa = (float(out.kappa[0]), float(out.kappa[1]))
            if bounds.contains(kappa):
                res.produced.append(KappaRecord(stamp, *kappa))
    produced = {k.stamp_ns: k for k in res.produced}
    for rec in res.recorded:
        mine = produced.get(rec.stamp_ns)
        if mine is None:
            res.missing += 1
            continue
        res.matched += 1
        diff = max(abs(mine.d_alpha1 - rec.d_alpha1), abs(mine.d_beta1 - rec.d_beta1))
        res.max_abs_diff = max(res.max_abs_diff, diff)
    return res


def main_offline(args: argparse.Namespace) -> int:
    """CLI entry: print the comparison; exit 0 if the recorded corrections are reproduced."""
    overrides: dict[str, Any] = {}
    if getattr(args, "mode", None):
        overrides["mode"] = args.mode
    if getattr(args, "learner_hz", None):
        overrides["learner_hz"] = args.learner_hz
    namespace = getattr(args, "namespace", None) or DEFAULT_NAMESPACE
    res = run_offline(
        args.bag,
        getattr(args, "learner_params", None),
        overrides,
        getattr(args, "tolerance", 1e-6),
        namespace,
    )
    print(res.summary())
    if not res.recorded:
        print(f"no {GAIN_CORRECTION.in_namespace(namespace)} in the bag: nothing to compare")
        return 2
    return 0 if res.reproduced else 1
