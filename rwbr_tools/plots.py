"""Fig. 5-8 style PNGs from batch results (matplotlib, Agg backend)."""

from __future__ import annotations

from pathlib import Path

from rwbr_tools.episode import EpisodeResult


def plot_results(results: list[EpisodeResult], out: Path) -> list[Path]:
    """Per case: weight norms of the learners (Fig. 5/7) and x1, x2, tau, V_c (Fig. 6/8)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    for case in sorted({r.config.case for r in results}):
        runs = [r for r in results if r.config.case == case]
        learners = [r for r in runs if r.config.controller != "tsmc" and r.learner_series]
        if learners:
            fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
            for r in learners:
                ls = r.learner_series
                axes[0].plot(ls["t"], ls.get("Wc_norm", ls["t"] * 0), label=_label(r))
                axes[1].plot(ls["t"], ls.get("Wa_norm", ls["t"] * 0), label=_label(r))
            for ax in axes:  # the learners' norms differ by orders of magnitude
                ax.set_yscale("symlog", linthresh=1.0)
            axes[0].set_ylabel("||W_c||")
            axes[1].set_ylabel("||W_a|| (rs-tsmc: ||theta||)")
            axes[1].set_xlabel("t (s)")
            axes[0].legend(fontsize=8)
            axes[0].set_title(f"Weight norms, case {case} (cf. Fig. {5 if case == 1 else 7})")
            path = out / f"case{case}_weights.png"
            fig.tight_layout()
            fig.savefig(path, dpi=110)
            plt.close(fig)
            written.append(path)
        fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
        for r in runs:
            s = r.series
            for ax, key in zip(axes, ("x1", "x2", "tau", "V_c"), strict=True):
                ax.plot(s["t"], s[key], label=_label(r), linewidth=0.9)
        for ax, lab in zip(axes, ("x1 (rad)", "x2 (rad/s)", "tau (N m)", "V_c"), strict=True):
            ax.set_ylabel(lab)
        axes[-1].set_xlabel("t (s)")
        axes[0].legend(fontsize=8, ncol=3)
        axes[0].set_title(f"States, torque and V_c, case {case} (cf. Fig. {6 if case == 1 else 8})")
        path = out / f"case{case}_states.png"
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


def _label(r: EpisodeResult) -> str:
    if r.config.const_kappa is not None:
        return f"const kappa {r.config.const_kappa[0]:+.1f},{r.config.const_kappa[1]:+.1f}"
    return r.config.controller
