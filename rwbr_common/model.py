"""Physical parameters of the RWBR (Table I / section 4.1 of the paper)."""

from __future__ import annotations

import math
from dataclasses import dataclass

G = 9.81  # m/s^2


@dataclass(frozen=True)
class RwbrParams:
    """Parameters of eq. 1: J = m1 l1^2 + m2 l2^2 + I1 + I2, M = m1 l1 + m2 l2 (kg m), I2."""

    J: float
    I2: float
    M: float
    g: float = G

    def __post_init__(self) -> None:
        for name in ("J", "I2", "M", "g"):
            v = getattr(self, name)
            if not math.isfinite(v) or v <= 0.0:
                raise ValueError(f"RWBR parameter {name} must be finite and > 0, got {v!r}")
        if self.J <= self.I2:
            raise ValueError(f"J ({self.J}) must exceed I2 ({self.I2}): J - I2 divides eq. 3")


def mismatch(true: RwbrParams, nominal: RwbrParams) -> tuple[float, float]:
    """How the lumped disturbance d* of eq. 4 follows the state and the input on a plant with
    parameters ``true`` whose controller models it as ``nominal``.

    The controller inverts eq. 3 with the nominal parameters, so on the true plant
    x2' = u + d* with d* = gamma sin(x1) + (b - 1) u + (the disturbances), where
    gamma = (M g - M_N g_N) / (J - I2) (1/s^2, the gravity mismatch; > 0: more gravity than
    the controller cancels) and b = (J_N - I2_N) / (J - I2) (the input gain). Returns
    (gamma, b - 1); (0, 0) for the nominal plant."""
    jm = true.J - true.I2
    gamma = (true.M * true.g - nominal.M * nominal.g) / jm
    return (gamma, (nominal.J - nominal.I2) / jm - 1.0)


#: True parameters used for simulation in section 4.1.
TRUE_PARAMS = RwbrParams(J=0.033, I2=0.0040, M=0.2742)
#: Nominal parameters the controller knows (section 4.1).
NOMINAL_PARAMS = RwbrParams(J=0.0368, I2=0.0035, M=0.2544)
