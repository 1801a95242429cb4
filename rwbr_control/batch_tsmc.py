"""The TSMC of eq. 5 for many plants at once (numpy arrays, one entry per plant).

The law is :func:`rwbr_control.tsmc.tsmc_law`, the scalar controller's own code run on arrays,
so each entry equals :meth:`rwbr_control.tsmc.Tsmc.compute` on that plant to rounding. Unlike the
scalar controller, which clamps a kappa outside K and counts it, a batch refuses one: its kappa
is a setting (a constant correction, or zero for plain TSMC), never a learner's message.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rwbr_control.tsmc import KappaBounds, TsmcGains, tsmc_law
from rwbr_sim.elementwise import ARRAY
from rwbr_sim.params import NOMINAL_PARAMS, RwbrParams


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


class BatchTsmc:
    """TSMC of eq. 5 with one gain correction kappa in K shared by every plant."""

    def __init__(
        self,
        gains: TsmcGains | None = None,
        nominal: RwbrParams = NOMINAL_PARAMS,
        bounds: KappaBounds | None = None,
    ) -> None:
        self.gains = gains if gains is not None else TsmcGains()
        self.nominal = nominal
        self.bounds = bounds if bounds is not None else KappaBounds()

    def compute(
        self, phi: np.ndarray, phi_dot: np.ndarray, kappa: tuple[float, float] = (0.0, 0.0)
    ) -> BatchControl:
        """Torques and signals for rolls ``phi``, rates ``phi_dot`` and the correction ``kappa``."""
        if not self.bounds.contains(kappa):
            raise ValueError(f"kappa {kappa} is outside K")
        out = tsmc_law(
            np.asarray(phi, dtype=float),
            np.asarray(phi_dot, dtype=float),
            kappa,
            self.gains,
            self.nominal,
            ARRAY,
        )
        return BatchControl(*out)
