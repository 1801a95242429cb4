"""PNGs of a population sweep (matplotlib, Agg backend): the distribution of ``ratio`` per
controller and case, ``ratio`` against each parameter's deviation from nominal and against the
gravity mismatch, and where falls happen."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rwbr_tools.sweep import PARAMS, RunRecord, SweepSpec

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def plot_sweep(spec: SweepSpec, runs: Sequence[RunRecord], out: Path) -> list[Path]:
    """Write ``ratio_distribution.png``, ``ratio_vs_params.png`` and ``falls.png`` to ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    labels = spec.labels()
    others = [c for c in labels if c != "tsmc"] or labels
    colours = {c: f"C{i}" for i, c in enumerate(labels)}
    nominal = spec.base.nominal_params
    cases = list(spec.cases)

    def dev(r: RunRecord, name: str) -> float:  # percent from nominal
        return 100.0 * (getattr(r, name) / getattr(nominal, name) - 1.0)

    def sel(case: int, ctrl: str) -> list[RunRecord]:
        return [r for r in runs if r.case == case and r.controller == ctrl]

    written: list[Path] = []
    # 1. ratio distribution per controller and case
    fig, axes = plt.subplots(1, len(cases), figsize=(4.5 * len(cases), 4), squeeze=False)
    for ax, case in zip(axes[0], cases, strict=True):
        data = [[r.ratio for r in sel(case, c) if r.ratio is not None] for c in others]
        pos = [i for i, d in enumerate(data) if d]
        if pos:
            ax.boxplot([data[i] for i in pos], positions=pos, widths=0.5, showfliers=False)
        rng = np.random.default_rng(0)
        for i, d in enumerate(data):
            ax.plot(i + rng.uniform(-0.15, 0.15, len(d)), d, ".", color=colours[others[i]], ms=4)
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        ax.set_xticks(range(len(others)), others, rotation=20, fontsize=8)
        ax.set_title(f"case {case}")
        ax.set_ylabel("V_c / V_c(TSMC)")
    n_plants = len({r.plant for r in runs})
    fig.suptitle(f"ratio to TSMC over {n_plants} plants (falls left out)")
    written.append(_save(fig, out / "ratio_distribution.png"))
    # 2. ratio against each parameter's deviation, the gravity mismatch and |phi0|
    cols = [*PARAMS, "gravity", "phi0"]
    fig, axes = plt.subplots(len(cases), len(cols), figsize=(3.2 * len(cols), 3 * len(cases)))
    axes = np.atleast_2d(axes)
    for row, case in zip(axes, cases, strict=True):
        for ax, name in zip(row, cols, strict=True):
            for c in others:
                pts = [r for r in sel(case, c) if r.ratio is not None]
                x = [_coord(r, name, dev) for r in pts]
                ax.plot(x, [r.ratio for r in pts], ".", color=colours[c], ms=4, label=c)
            ax.axhline(1.0, color="k", lw=0.8, ls="--")
            ax.set_xlabel(AXIS.get(name, f"{name} - nominal (%)"))
            ax.set_title(f"case {case}", fontsize=9)
        row[0].set_ylabel("V_c / V_c(TSMC)")
    axes[0][0].legend(fontsize=7)
    written.append(_save(fig, out / "ratio_vs_params.png"))
    # 3. where falls happen: in parameter space, and when
    fig, axes = plt.subplots(len(cases), 3, figsize=(13, 3.6 * len(cases)))
    axes = np.atleast_2d(axes)
    markers = "xvs^dPo*"
    for row, case in zip(axes, cases, strict=True):
        plants = {r.plant: r for r in runs if r.case == case}.values()
        for ax, (a, b) in zip(row[:2], (("J", "M"), ("I2", "phi0")), strict=True):

            def coord(r: RunRecord, name: str) -> float:
                return abs(r.phi0) if name == "phi0" else dev(r, name)

            ax.plot([coord(r, a) for r in plants], [coord(r, b) for r in plants], ".", color="0.75")
            for i, c in enumerate(labels):
                fell = [r for r in sel(case, c) if r.fell]
                if fell:
                    ax.plot(
                        [coord(r, a) for r in fell],
                        [coord(r, b) for r in fell],
                        markers[i % len(markers)],
                        color=colours[c],
                        label=f"{c} ({len(fell)})",
                        mfc="none",
                    )
            ax.set_xlabel(f"{a} - nominal (%)")
            ax.set_ylabel("|phi0| (rad)" if b == "phi0" else f"{b} - nominal (%)")
            ax.set_title(f"case {case}: falls (grey: every plant)", fontsize=9)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7)
        times = {c: [r.fell_at for r in sel(case, c) if r.fell_at is not None] for c in labels}
        hist = [(c, t) for c, t in times.items() if t]
        if hist:
            row[2].hist(
                [t for _, t in hist],
                bins=25,
                range=(0, spec.base.duration),
                stacked=True,
                color=[colours[c] for c, _ in hist],
                label=[c for c, _ in hist],
            )
            row[2].legend(fontsize=7)
        else:
            row[2].text(0.5, 0.5, "no falls", ha="center", va="center", transform=row[2].transAxes)
        row[2].set_xlabel("fall time (s)")
        row[2].set_title(f"case {case}: when", fontsize=9)
    written.append(_save(fig, out / "falls.png"))
    return written


#: x-axis labels of the columns that are not a parameter's deviation
AXIS = {"phi0": "|phi0| (rad)", "gravity": "gravity mismatch gamma (1/s^2)"}


def _coord(r: RunRecord, name: str, dev: Callable[[RunRecord, str], float]) -> float:
    if name == "phi0":
        return abs(r.phi0)
    if name == "gravity":
        return r.gravity
    return dev(r, name)


def _save(fig: Figure, path: Path) -> Path:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
