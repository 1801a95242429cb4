"""Neural-network bases of eq. 26 and the mapping between u_adp and kappa (eq. 9)."""

from __future__ import annotations

import math

import numpy as np


def critic_basis(x1: float, x2: float) -> np.ndarray:
    """phi(X) of eq. 26 (6 terms): [x1^2, x2^2, x1 x2, x1^4, x2^4, x1^2 x2^2]."""
    a, b = x1 * x1, x2 * x2
    return np.array([a, b, x1 * x2, a * a, b * b, a * b])


def actor_basis(x1: float, x2: float) -> np.ndarray:
    """varphi(X) of eq. 26 (8 terms): [x1, x2, x1^2, x2^2, x1 x2, x1^4, x2^4, x1^2 x2^2].

    Eq. 26 prints both bases with the same symbol; eqs. 21, 22 and 29 mean this one where they
    print phi in the actor's slots (erratum, see docs/errata.md).
    """
    a, b = x1 * x1, x2 * x2
    return np.array([x1, x2, a, b, x1 * x2, a * a, b * b, a * b])


def u_adp_interval(
    zeta1: float, zeta2: float, k_min: tuple[float, float], k_max: tuple[float, float]
) -> tuple[float, float]:
    """The set of u_adp = -(kappa . zeta) reachable with kappa in K (eq. 9 read as a box)."""
    lo = hi = 0.0
    for z, kl, kh in ((zeta1, k_min[0], k_max[0]), (zeta2, k_min[1], k_max[1])):
        a, b = -kl * z, -kh * z
        lo += min(a, b)
        hi += max(a, b)
    return lo, hi


def kappa_from_u_adp(
    u_adp: float,
    zeta1: float,
    zeta2: float,
    k_min: tuple[float, float],
    k_max: tuple[float, float],
    eps: float = 1e-9,
) -> tuple[float, float]:
    """A kappa in K with -(kappa . zeta) as close to ``u_adp`` as K allows.

    Both gains get the same relative correction k = -u_adp / (zeta1 + zeta2) (zeta1 and zeta2
    share the sign of s), clipped into K: one documented choice among the many kappa that give
    the same u_adp at this instant; it keeps alpha1 and beta1 in their paper ratio when corrected.
    At s = 0 every kappa gives u_adp = 0 and we return 0 (plain TSMC).
    """
    den = zeta1 + zeta2
    if not math.isfinite(u_adp) or abs(den) < eps:
        return (0.0, 0.0)
    k = -u_adp / den
    return (min(k_max[0], max(k_min[0], k)), min(k_max[1], max(k_min[1], k)))
