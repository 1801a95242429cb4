"""The TSMC of eq. 5 for many plants at once (numpy arrays, one entry per plant).

:func:`compute_batch` runs a :class:`rwbr_control.tsmc.Tsmc`'s law,
:func:`rwbr_control.tsmc.tsmc_law`, on arrays, so each entry equals ``Tsmc.compute`` on that
plant to rounding. Unlike ``Tsmc.compute``, which clamps a kappa outside K and counts it, a batch
refuses one: its kappa is a setting (a constant correction, or zero for plain TSMC), never a
learner's message.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rwbr_control.tsmc import Tsmc, tsmc_law
from rwbr_sim.elementwise import ARRAY


@dataclass
class BatchControl:
    """The signals of eqs. 4, 5 and 9, one entry per plant."""

    x1: np.ndarray
    x2: np.ndarray
    s: np.ndarray
    zeta2: np.ndarray
    u_eq: np.ndarray
    u_tsmc: np.ndarray
    u_adp: np.ndarray
    u: np.ndarray
    tau: np.ndarray


def compute_batch(
    ctrl: Tsmc, phi: np.ndarray, phi_dot: np.ndarray, kappa: tuple[float, float] = (0.0, 0.0)
) -> BatchControl:
    """``ctrl``'s torques and signals for rolls ``phi``, rates ``phi_dot`` (one entry per plant)
    and the correction ``kappa`` shared by every plant."""
    if not ctrl.bounds.contains(kappa):
        raise ValueError(f"kappa {kappa} is outside K")
    out = tsmc_law(
        np.asarray(phi, dtype=float),
        np.asarray(phi_dot, dtype=float),
        kappa,
        ctrl.gains,
        ctrl.nominal,
        ARRAY,
    )
    return BatchControl(*out)
