"""Roll dynamics of the RWBR (eq. 1), integrated with RK4.

    J phi'' + I2 theta'' - M g sin(phi) = d1
    I2 phi'' + I2 theta'' = tau + d2

Solved for the accelerations (subtracting the two rows gives eq. 3 with true parameters):

    phi''   = (M g sin(phi) - tau + d1 - d2) / (J - I2)
    theta'' = (tau + d2) / I2 - phi''

The torque command is held between control samples (zero-order hold) and integrated with a
fixed RK4 step of at most ``max_step`` (1 ms by default). The wheel motor
(:class:`rwbr_sim.actuator.ActuatorLimits`) delivers at each RK4 step what its torque-speed envelope
allows at the wheel speed of that step's start; the ``ideal`` motor of the paper's study delivers
every command. Each interval also reports the motor's figures (:class:`MotorFigures`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rwbr_common.model import TRUE_PARAMS, RwbrParams
from rwbr_common.run_settings import COST, FALL_ANGLE
from rwbr_sim.actuator import ActuatorLimits
from rwbr_sim.disturbance import Disturbance
from rwbr_sim.elementwise import SCALAR, Num, Ops
from rwbr_sim.rk4_native import library as rk4_library
from rwbr_sim.rk4_native import rk4_hold_native


@dataclass(frozen=True)
class PlantState:
    """Roll angle phi (rad), roll rate (rad/s), wheel angle theta (rad), wheel speed (rad/s)."""

    phi: float
    phi_dot: float
    theta: float = 0.0
    theta_dot: float = 0.0


@dataclass
class MotorFigures:
    """What the motor did over a run (or an interval): integrals over the RK4 steps.

    ``energy`` (J): integral of max(P, 0), P = the motor's electrical power
    (:meth:`ActuatorLimits.power`); ``tau_sq`` (N^2 m^2 s): integral of tau^2 (RMS torque =
    sqrt(tau_sq / t)); ``t_torque_limit`` (s): time the command asked for more than the stall
    torque; ``t_speed_limit`` (s): time the back-EMF cut the torque below what was asked (and the
    stall torque allowed)."""

    energy: Any = 0.0  # float, or an array with an entry per plant (BatchPlant)
    tau_sq: Any = 0.0
    t_torque_limit: Any = 0.0
    t_speed_limit: Any = 0.0

    def add(self, other: MotorFigures) -> None:
        """Accumulate ``other`` into this."""
        self.energy = self.energy + other.energy
        self.tau_sq = self.tau_sq + other.tau_sq
        self.t_torque_limit = self.t_torque_limit + other.t_torque_limit
        self.t_speed_limit = self.t_speed_limit + other.t_speed_limit


@dataclass
class StepResult:
    """What one held-command interval produced."""

    state: PlantState
    t: float
    tau_applied: float
    x_cost: float  # integral of X^T Q X over the interval with Q = diag(q1, q2), trapezoid rule
    fell: bool
    motor: MotorFigures


class RwbrPlant:
    """The RWBR roll plant of eq. 1 with true parameters, disturbances and fall detection."""

    def __init__(
        self,
        params: RwbrParams = TRUE_PARAMS,
        disturbance: Disturbance | None = None,
        state: PlantState | None = None,
        limits: ActuatorLimits | None = None,
        max_step: float = 1e-3,
        fall_angle: float = FALL_ANGLE,
        q_diag: tuple[float, float] = COST.q_diag,
    ) -> None:
        if not (max_step > 0.0 and math.isfinite(max_step)):
            raise ValueError(f"max_step must be > 0, got {max_step!r}")
        if not (0.0 < fall_angle <= math.pi):
            raise ValueError(f"fall_angle must be in (0, pi], got {fall_angle!r}")
        self.params = params
        self.disturbance = disturbance if disturbance is not None else Disturbance(case=0)
        self.limits = limits if limits is not None else ActuatorLimits()
        self.max_step = max_step
        self.fall_angle = fall_angle
        self.q_diag = q_diag
        rk4_library()  # the RK4 kernel built (once, cached) now, not in plant_sim's first step
        self.t = 0.0
        self._s = list(astuple_state(state if state is not None else PlantState(0.1, 0.0)))
        self.fell = False
        self.peak_tau = 0.0
        self.peak_wheel_speed = 0.0
        self.motor = MotorFigures()

    @property
    def state(self) -> PlantState:
        """Current state."""
        return PlantState(*self._s)

    def reset(self, state: PlantState, t: float = 0.0) -> None:
        """Put the plant back to ``state`` at time ``t`` and clear the fall flag and peaks."""
        self._s = list(astuple_state(state))
        self.t = t
        self.fell = False
        self.peak_tau = 0.0
        self.peak_wheel_speed = 0.0
        self.motor = MotorFigures()

    def step_after(self, prev_tau: float, tau_cmd: float, dt: float, lead: float) -> StepResult:
        """An interval of ``dt`` s in which ``tau_cmd`` arrives ``lead`` s in: ``prev_tau``
        until then (none of it past a fall). The result is the last part's, with ``x_cost``
        over the whole interval; ``lead`` 0 is :meth:`step` itself."""
        if lead <= 0.0:
            return self.step(tau_cmd, dt)
        first = self.step(prev_tau, min(lead, dt))
        if first.fell or lead >= dt:
            return first
        last = self.step(tau_cmd, dt - lead)
        return replace(last, x_cost=first.x_cost + last.x_cost)

    def step(self, tau_cmd: float, dt: float) -> StepResult:
        """Hold ``tau_cmd`` for ``dt`` seconds; RK4 steps of at most ``max_step``."""
        if not math.isfinite(tau_cmd):
            raise ValueError(f"torque command must be finite, got {tau_cmd!r}")
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0, got {dt!r}")
        n, h = substeps(dt, self.max_step)
        t0 = self.t
        # Disturbances at every RK4 stage time (t, t + h/2, t + h), vectorised once per interval.
        ts = stage_times(t0, n, h)
        dist = self.disturbance
        d2_arr = dist.d2(ts)
        dd = (dist.d1(ts) - d2_arr).tolist()
        p = self.params
        coeffs = (p.M * p.g, p.J - p.I2, 1.0 / p.I2)
        s, tau, cost, peak_w, fell, motor = rk4_hold(
            self._s,
            tau_cmd,
            dd,
            d2_arr.tolist(),
            n,
            h,
            coeffs,
            self.q_diag,
            self.fall_angle,
            self.limits,
            self.peak_wheel_speed,
            self.fell,
            SCALAR,
        )
        self._s = list(s)
        self.fell = fell
        self.t = t0 + dt
        self.peak_wheel_speed = peak_w
        self.peak_tau = max(self.peak_tau, abs(tau))
        self.motor.add(motor)
        return StepResult(self.state, self.t, tau, cost, self.fell, motor)


def astuple_state(s: PlantState) -> tuple[float, float, float, float]:
    """The state as a plain tuple (phi, phi_dot, theta, theta_dot), validated finite."""
    vals = (float(s.phi), float(s.phi_dot), float(s.theta), float(s.theta_dot))
    if not all(math.isfinite(v) for v in vals):
        raise ValueError(f"plant state must be finite, got {vals}")
    return vals


def substeps(dt: float, max_step: float) -> tuple[int, float]:
    """Number and length of the RK4 steps that cover a held interval ``dt``."""
    n = max(1, math.ceil(dt / max_step - 1e-9))
    return n, dt / n


def stage_times(t0: float, n: int, h: float) -> np.ndarray:
    """The 2n + 1 RK4 stage times t0 + i h/2 of one held interval (where d1, d2 are sampled)."""
    return t0 + 0.5 * h * np.arange(2 * n + 1)


def rk4_hold(
    state: Sequence[Num],
    tau_cmd: Num,
    dd: Sequence[Num] | NDArray[np.float64],
    d2: Sequence[Num],
    n: int,
    h: float,
    coeffs: Sequence[Num],
    q_diag: tuple[float, float],
    fall_angle: float,
    limits: ActuatorLimits,
    peak_w: Num,
    fell: Any,
    ops: Ops,
    native: bool = True,
) -> tuple[tuple[Num, Num, Num, Num], Num, Num, Num, Any, MotorFigures]:
    """Eq. 1 under a torque command held for ``n`` RK4 steps of ``h`` (the zero-order hold).

    The one implementation of the plant's integration: :class:`RwbrPlant` calls it with floats
    and ``ops=SCALAR``, :class:`rwbr_sim.batch_plant.BatchPlant` with arrays (one entry per plant)
    and ``ops=ARRAY``. ``state`` is (phi, phi_dot, theta, theta_dot); ``dd[i]`` = d1 - d2 and
    ``d2[i]`` at the stage time t0 + i h/2, i = 0..2n; ``coeffs`` = (M g, J - I2, 1 / I2) of the
    true plant. Returns the new state, the last applied torque, the integral of X^T Q X over the
    interval (trapezoid on the RK4 steps), the running peak |theta_dot|, the fall flag (set
    once |phi| passes ``fall_angle`` at any step; the interval is still completed) and the motor's
    figures over the interval (each RK4 step holds the torque the motor delivers at the wheel
    speed of the step's start).

    ``native``: run the C kernel of :mod:`rwbr_sim.rk4_native` where it is at hand (the same
    results to the last bit, tests/core/test_rk4_kernel.py); the loop below is the reference.
    """
    if native:
        fast = rk4_hold_native(
            state, tau_cmd, dd, d2, n, h, coeffs, q_diag, fall_angle, limits, peak_w, fell,
            ops is SCALAR,
        )  # fmt: skip
        if fast is not None:
            s, tau_f, cost_f, peak_f, fell_f, figs = fast
            return s, tau_f, cost_f, peak_f, fell_f, MotorFigures(*figs)
    mg, jm, inv_i2 = coeffs
    q1, q2 = q_diag
    sin, maximum = ops.sin, ops.maximum
    phi, phid, th, thd = state
    # the accumulators start as floats and take the kind of Num at the first step (n >= 1)
    cost: Any = 0.0
    prev_c = q1 * phi * phi + q2 * phid * phid
    tau = tau_cmd
    limited = not limits.off
    t_stall = limits.max_torque
    cc = limits.copper_coeff
    energy: Any = 0.0
    tau_sq: Any = 0.0
    t_tlim: Any = 0.0
    t_wlim: Any = 0.0
    for k in range(n):
        if limited:
            tau = limits.apply(tau_cmd, thd, ops)
            asked = abs(tau_cmd)
            t_tlim = t_tlim + h * (asked > t_stall)
            t_wlim = t_wlim + h * (abs(tau) < ops.minimum(asked, t_stall))
        t2 = tau * tau
        energy = energy + h * maximum(tau * thd + cc * t2, 0.0)
        tau_sq = tau_sq + h * t2
        da, db, dc = dd[2 * k], dd[2 * k + 1], dd[2 * k + 2]
        ea, eb, ec = d2[2 * k], d2[2 * k + 1], d2[2 * k + 2]
        # stage 1
        a1 = (mg * sin(phi) - tau + da) / jm
        w1 = (tau + ea) * inv_i2 - a1
        # stage 2
        p2 = phi + 0.5 * h * phid
        v2 = phid + 0.5 * h * a1
        a2 = (mg * sin(p2) - tau + db) / jm
        w2 = (tau + eb) * inv_i2 - a2
        # stage 3
        p3 = phi + 0.5 * h * v2
        v3 = phid + 0.5 * h * a2
        a3 = (mg * sin(p3) - tau + db) / jm
        w3 = (tau + eb) * inv_i2 - a3
        # stage 4
        p4 = phi + h * v3
        v4 = phid + h * a3
        a4 = (mg * sin(p4) - tau + dc) / jm
        w4 = (tau + ec) * inv_i2 - a4
        phi = phi + h / 6.0 * (phid + 2.0 * v2 + 2.0 * v3 + v4)
        phid = phid + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        th = th + (
            h
            / 6.0
            * (thd + 2.0 * (thd + 0.5 * h * w1) + 2.0 * (thd + 0.5 * h * w2) + (thd + h * w3))
        )
        thd = thd + h / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4)
        c = q1 * phi * phi + q2 * phid * phid
        cost = cost + 0.5 * h * (prev_c + c)
        prev_c = c
        peak_w = maximum(peak_w, abs(thd))
        fell = fell | (abs(phi) > fall_angle)
    motor = MotorFigures(energy, tau_sq, t_tlim, t_wlim)
    return (phi, phid, th, thd), tau, cost, peak_w, fell, motor
