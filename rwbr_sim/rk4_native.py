"""The plant's RK4 in C (``rk4_kernel.c``): :func:`rwbr_sim.plant.rk4_hold` for one plant's
floats (``rwbr_rk4_hold_1``, RwbrPlant and plant_sim) and for arrays (``rwbr_rk4_hold``,
BatchPlant), equal to its Python loop to the last bit. The loop spends a period's 20 RK4 steps
in the overhead of ~40 operations each: a TSMC episode takes 0.23 s instead of 0.38 s, a sizing
batch of 18 plants 0.94 s instead of 5.5 s.

:func:`rk4_hold_native` returns None where the kernel is not at hand (no gcc, or
``RWBR_RK4_KERNEL=0`` in the environment), and the Python loop runs. The library is built once
per source hash into ``~/.cache/rwbr/rk4`` (rwbr_common.native). Tests:
tests/core/test_rk4_kernel.py.
"""

from __future__ import annotations

import ctypes as ct
from collections.abc import Sequence
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from rwbr_common.native import load_kernel
from rwbr_sim.actuator import ActuatorLimits

SOURCE = Path(__file__).with_name("rk4_kernel.c")

_D = ct.c_double
_I = ct.c_int32
_PD = ct.POINTER(ct.c_double)
_PI = ct.POINTER(ct.c_int32)


class _Args(ct.Structure):
    _fields_ = [
        ("plants", _I),
        ("n", _I),
        ("h", _D),
        ("dd", _PD),
        ("dd_per_plant", _I),
        ("d2", _PD),
        *((n, _PD) for n in ("mg", "jm", "inv_i2")),
        *((n, _D) for n in ("q1", "q2", "fall_angle")),
        ("limited", _I),
        *((n, _D) for n in ("t_stall", "w0", "cc")),
    ]


class _State(ct.Structure):
    _fields_ = [
        *((n, _PD) for n in ("phi", "phid", "th", "thd", "tau_cmd", "peak_w")),
        ("fell", _PI),
        *((n, _PD) for n in ("tau", "cost", "energy", "tau_sq", "t_tlim", "t_wlim")),
    ]


@cache
def library() -> Any | None:
    """The kernel (built if needed), or None without gcc or with ``RWBR_RK4_KERNEL=0``."""
    lib = load_kernel(SOURCE, "rk4", "RWBR_RK4_KERNEL")
    if lib is None:
        return None
    fn = lib.rwbr_rk4_hold
    fn.argtypes = [ct.POINTER(_Args), ct.POINTER(_State)]
    fn.restype = None
    one = lib.rwbr_rk4_hold_1
    one.argtypes = [_PD, _D, _PD, _PD, _I, *[_D] * 7, _I, _D, _D, _D, _PD, _PI, _PD]
    one.restype = None
    return fn, one


def _col(v: Any, n: int) -> np.ndarray:
    return np.ascontiguousarray(np.broadcast_to(np.asarray(v, dtype=np.float64), (n,)))


def _p(a: np.ndarray) -> Any:
    return a.ctypes.data_as(_PD)


def _one(
    one: Any,
    state: Sequence[Any],
    tau_cmd: float,
    dd: Sequence[float],
    d2: Sequence[float],
    n: int,
    h: float,
    coeffs: Sequence[float],
    q_diag: tuple[float, float],
    fall_angle: float,
    limits: ActuatorLimits,
    peak_w: float,
    fell: bool,
) -> tuple[Any, ...]:
    """One plant's floats through ``rwbr_rk4_hold_1``: only the stage lists are converted."""
    stages = 2 * n + 1
    if len(dd) != stages or len(d2) != stages:
        raise ValueError(f"rk4: {stages} stages of d1 - d2 and d2 needed, got {len(dd)}, {len(d2)}")
    arr = ct.c_double * stages
    s = (ct.c_double * 4)(*state)
    pw, fl, out = ct.c_double(peak_w), ct.c_int32(int(fell)), (ct.c_double * 6)()
    mg, jm, inv_i2 = coeffs
    q1, q2 = q_diag
    one(s, tau_cmd, arr(*dd), arr(*d2), n, h, mg, jm, inv_i2, q1, q2, fall_angle,
        int(not limits.off), limits.max_torque, limits.max_wheel_speed, limits.copper_coeff,
        ct.byref(pw), ct.byref(fl), out)  # fmt: skip
    figs = [out[2], out[3], out[4], out[5]]
    return (s[0], s[1], s[2], s[3]), out[0], out[1], pw.value, bool(fl.value), figs


def rk4_hold_native(
    state: Sequence[Any],
    tau_cmd: Any,
    dd: Any,
    d2: Sequence[Any],
    n: int,
    h: float,
    coeffs: Sequence[Any],
    q_diag: tuple[float, float],
    fall_angle: float,
    limits: ActuatorLimits,
    peak_w: Any,
    fell: Any,
    scalar: bool,
) -> tuple[Any, ...] | None:
    """:func:`rwbr_sim.plant.rk4_hold`'s result from the kernel, as floats (``scalar``) or as
    arrays (one entry per plant); None without the kernel. The state and the per-stage inputs
    are checked for their sizes before the kernel reads them."""
    lib = library()
    if lib is None:
        return None
    fn, one = lib
    if scalar:
        return _one(
            one, state, tau_cmd, dd, d2, n, h, coeffs, q_diag, fall_angle, limits, peak_w, fell
        )
    size = int(np.size(tau_cmd))
    cols = [_col(v, size).copy() for v in state]
    ddv = np.ascontiguousarray(dd, dtype=np.float64)
    d2v = np.ascontiguousarray(d2, dtype=np.float64)
    stages = 2 * n + 1
    per_plant = ddv.ndim == 2
    if d2v.shape != (stages,) or ddv.shape not in ((stages,), (stages, size)):
        raise ValueError(
            f"rk4: {stages} stages of d1 - d2 and d2 needed, got {ddv.shape}, {d2v.shape}"
        )
    tau_c = _col(tau_cmd, size)
    mg, jm, inv_i2 = (_col(c, size) for c in coeffs)
    pw = _col(peak_w, size).copy()
    fl = np.ascontiguousarray(np.broadcast_to(np.asarray(fell, dtype=np.int32), (size,))).copy()
    out = [np.empty(size) for _ in range(6)]
    a = _Args(size, n, h, _p(ddv), int(per_plant), _p(d2v), _p(mg), _p(jm), _p(inv_i2))
    a.q1, a.q2 = q_diag
    a.fall_angle = fall_angle
    a.limited = int(not limits.off)
    a.t_stall, a.w0, a.cc = limits.max_torque, limits.max_wheel_speed, limits.copper_coeff
    st = _State(*(_p(c) for c in cols), _p(tau_c), _p(pw), fl.ctypes.data_as(_PI))
    st.tau, st.cost, st.energy, st.tau_sq, st.t_tlim, st.t_wlim = (_p(o) for o in out)
    fn(ct.byref(a), ct.byref(st))
    figs: list[Any] = out[2:]
    if limits.off:  # the loop leaves the limit times at the float 0.0 for the ideal motor
        figs[2:] = [0.0, 0.0]
    return (tuple(cols), out[0], out[1], pw, fl.astype(bool), figs)
