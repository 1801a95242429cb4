"""The replay's C kernel (``replay_kernel.c``): :meth:`ReplayRun.advance
<rwbr_learner.rs_tsmc.replay.ReplayRun.advance>` for the standard model, equal to the numpy loop
to the last bit and several times faster (the numpy loop spends most of a step in the overhead
of its ~60 array operations; the kernel's time is its sin, cos and pow).

:func:`prepare` returns a :class:`NativeRun` for a model the kernel covers: the actor's
:class:`~rwbr_learner.rs_tsmc.actor.ScheduleOutputs`, the plant terms
:class:`~rwbr_learner.rs_tsmc.replay.InputGain`, ``GravityMismatch``, ``HoldDrift`` and the
``MotorEnvelope``, the shield's floor and headroom floor. Anything else (a term of a user's own),
no gcc, or ``RWBR_REPLAY_KERNEL=0`` in the environment: None, and the numpy loop runs. The
library is built once per source hash into ``~/.cache/rwbr/replay`` (rwbr_common.native).
Tests: tests/core/test_replay_kernel.py.
"""

from __future__ import annotations

import ctypes as ct
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rwbr_common.native import load_kernel
from rwbr_learner.rs_tsmc.actor import ScheduleOutputs

if TYPE_CHECKING:
    from rwbr_learner.rs_tsmc.replay import BuildMemo, ReplayModel, ReplayRun

SOURCE = Path(__file__).with_name("replay_kernel.c")


def _term_codes() -> dict[type, int]:
    """The kernel's code of each plant term it knows (replay_kernel.c's TERM_*); exact types, so
    a user's subclass runs in the numpy loop."""
    from rwbr_learner.rs_tsmc.replay import GravityMismatch, HoldDrift, InputGain, MotorEnvelope

    return {InputGain: 1, GravityMismatch: 2, HoldDrift: 3, MotorEnvelope: 4}


_D = ct.c_double
_P = ct.c_void_p  # a double * or int32_t * of the kernel, set from an array's address


class _Args(ct.Structure):
    _fields_ = [
        *((n, _D) for n in ("alpha0", "beta0", "alpha1", "beta1", "r0", "r1", "x1_floor")),
        *((n, _D) for n in ("q1w", "q2w", "r", "dt")),
        ("every", ct.c_int32),
        *((n, _P) for n in ("lo", "rise", "e0", "width")),
        ("env_alpha", _D),
        ("n_floor", ct.c_int32),
        *((n, _P) for n in ("floor_x", "floor_k", "shift")),
        ("has_headroom", ct.c_int32),
        *((n, _D) for n in ("band0", "band1", "k_lo", "k_hi")),
        ("d", _P),
        ("n_terms", ct.c_int32),
        ("terms", _P),
        *((n, _P) for n in ("beta", "u_rec", "gamma", "sin_rec")),
        ("hold_coef", _D),
        ("hold_rec", _P),
        *((n, _D) for n in ("m_torque", "m_speed", "mg", "jm", "inv_i2")),
        *((n, _P) for n in ("m_x1", "m_x2", "m_u", "m_w", "m_phi_d", "m_tau")),
    ]


class _State(ct.Structure):
    _fields_ = [
        *((n, _P) for n in ("x1", "x2", "env", "kap", "cost", "peak", "pending")),
        ("has_pending", _P),
        *((n, _P) for n in ("m_h", "m_w", "m_peak_w", "m_cuts")),
    ]


#: the motor term's per-step recorded columns, in the order of _Args's m_* fields
MOTOR_COLUMNS = ("x1", "x2", "u", "w", "phi_d", "tau")


@cache
def library() -> Any | None:
    """The kernel (built if needed), or None without gcc or with ``RWBR_REPLAY_KERNEL=0``."""
    lib = load_kernel(SOURCE, "replay", "RWBR_REPLAY_KERNEL")
    if lib is None:
        return None
    fn = lib.rwbr_replay_advance
    fn.argtypes = [ct.POINTER(_Args), ct.POINTER(_State), ct.c_int32, ct.c_int32, ct.c_int32]
    fn.restype = None
    return fn


def _arr(v: Any) -> np.ndarray:
    return np.ascontiguousarray(v, dtype=np.float64)


def _addr(a: np.ndarray | None) -> int | None:
    return None if a is None else int(a.ctypes.data)


def _column(v: Any, n: int) -> np.ndarray:
    """``v`` as n float64 values of the run's own (a scalar broadcast)."""
    a = np.asarray(v, dtype=np.float64)
    return a.copy() if a.shape == (n,) else np.broadcast_to(a, (n,)).copy()


class NativeRun:
    """The kernel's arguments for one replay, bound once; :meth:`advance` updates the run, and
    :meth:`rebind` points it at another model's per-step data (:meth:`ReplayRun.rebase`)."""

    def __init__(self, fn: Any, model: ReplayModel, run: ReplayRun, memo: BuildMemo) -> None:
        self.fn = fn
        self.run = run
        pol, loop, win, g = model.policies, model.loop, model.window, model.loop.gains
        sched = pol.kappa
        assert isinstance(sched, ScheduleOutputs)
        c = pol.count
        self.keep: list[np.ndarray] = []  # every per-column array the kernel points into

        def col(v: Any) -> int | None:
            a = _column(v, c)
            self.keep.append(a)
            return _addr(a)

        a = _Args()
        a.alpha0, a.beta0, a.alpha1, a.beta1 = g.alpha0, g.beta0, g.alpha1, g.beta1
        a.r0, a.r1, a.x1_floor = g.q0 / g.p0, g.q1 / g.p1, g.x1_floor
        a.q1w, a.q2w = loop.q_diag
        a.r, a.dt, a.every = loop.r, win.dt, win.every
        a.lo, a.rise, a.e0, a.width = (
            col(x) for x in (sched.lo, sched.rise, sched.e0, sched.width)
        )
        a.env_alpha = pol.env_alpha
        if pol.floor is not None:
            a.n_floor = len(pol.floor[0])
            fx, fk = _arr(pol.floor[0]), _arr(pol.floor[1])
            if fx.shape != fk.shape or fx.ndim != 1:
                raise ValueError(f"the floor's points do not pair: {fx.shape}, {fk.shape}")
            self.keep += [fx, fk]
            a.floor_x, a.floor_k = _addr(fx), _addr(fk)
        if pol.headroom is not None:
            (a.band0, a.band1), a.k_lo, a.k_hi = pol.headroom
            a.has_headroom = 1
        from rwbr_learner.rs_tsmc.replay import GravityMismatch, HoldDrift, InputGain

        terms = [*model.plant, *([model.motor] if model.motor is not None else [])]
        known = _term_codes()
        codes = np.array([known[type(t)] for t in terms], dtype=np.int32)
        self.codes = codes  # kept alive while the kernel points into it
        a.n_terms, a.terms = len(codes), _addr(codes)
        for t in model.plant:
            if isinstance(t, InputGain):
                a.beta = col(t.beta)
            elif isinstance(t, GravityMismatch):
                a.gamma = col(t.gamma)
            elif isinstance(t, HoldDrift):
                a.hold_coef = t.coefficient
        self.motor = model.motor
        if self.motor is not None:
            m = self.motor
            a.m_torque, a.m_speed = m.motor.max_torque, m.motor.max_wheel_speed
            a.mg, a.jm, a.inv_i2 = m.mg, m.jm, m.inv_i2
            for name in ("h", "w", "peak_w", "cuts"):  # the motor's state, one per column
                setattr(m, name, _column(getattr(m, name), c))
        self.args = a
        self.rebind(model, memo)
        self.has_pending = np.zeros(1, dtype=np.int32)
        self.pending = np.zeros(c)
        # the run's state, one float64 entry per column, which the kernel updates in place
        for name in ("x1", "x2", "env", "kap", "cost", "peak"):
            setattr(run, name, _column(getattr(run, name), c))
        st = _State()
        st.x1, st.x2, st.env, st.kap = (_addr(getattr(run, n)) for n in ("x1", "x2", "env", "kap"))
        st.cost, st.peak, st.pending = _addr(run.cost), _addr(run.peak), _addr(self.pending)
        st.has_pending = _addr(self.has_pending)
        self.state = st
        self._bind_motor_state()

    def _bind_motor_state(self) -> None:
        if self.motor is not None:
            m, st = self.motor, self.state
            st.m_h, st.m_w, st.m_peak_w, st.m_cuts = (
                _addr(m.h),
                _addr(m.w),
                _addr(m.peak_w),
                _addr(m.cuts),
            )

    def rebind(self, model: ReplayModel, memo: BuildMemo) -> None:
        """Point the kernel at ``model``'s per-step data (d*, the floor's shift, the terms'
        recorded columns), each at least one entry per step: a shorter one would be read past
        its end, so it is refused. The per-column values and the state stay."""
        steps = len(model.window.d_star)
        self.steps_data: list[np.ndarray] = []

        def per_step(v: Any) -> int | None:
            a = memo.as_array(v)  # shared by the runs of the window's models
            if a.ndim != 1 or len(a) < steps:
                raise ValueError(f"a per-step array of the replay has {a.shape}, needs {steps}")
            self.steps_data.append(a)
            return _addr(a)

        from rwbr_learner.rs_tsmc.replay import GravityMismatch, HoldDrift, InputGain

        a, pol = self.args, model.policies
        a.d = per_step(model.window.d_star)
        a.shift = (
            None if pol.floor is None or pol.floor_shift is None else per_step(pol.floor_shift)
        )
        for t in model.plant:
            if isinstance(t, InputGain):
                a.u_rec = per_step(t.u_rec)
            elif isinstance(t, GravityMismatch):
                a.sin_rec = per_step(t.sin_rec)
            elif isinstance(t, HoldDrift):
                a.hold_rec = per_step(t.rec)
        if model.motor is not None:
            a.m_x1, a.m_x2, a.m_u, a.m_w, a.m_phi_d, a.m_tau = (
                per_step(model.motor.rec[k]) for k in MOTOR_COLUMNS
            )
            if model.motor is not self.motor:  # it took the old term's state (same arrays)
                self.motor = model.motor
                self._bind_motor_state()

    def advance(self, k0: int, k1: int) -> None:
        """Replay steps ``k0 <= k < k1`` of the run's columns, in place."""
        run = self.run
        if run.pending is not None:
            self.pending[:] = run.pending
        self.has_pending[0] = run.pending is not None
        self.fn(ct.byref(self.args), ct.byref(self.state), len(run.x1), k0, k1)
        run.pending = self.pending.copy() if self.has_pending[0] else None
        if self.motor is not None:
            self.motor.steps += k1 - k0


def prepare(model: ReplayModel, run: ReplayRun, memo: BuildMemo) -> NativeRun | None:
    """The kernel bound to ``model`` if it covers it (module docstring), else None."""
    if not isinstance(model.policies.kappa, ScheduleOutputs):
        return None
    known = _term_codes()
    if any(known.get(type(t)) not in (1, 2, 3) for t in model.plant):
        return None
    if model.policies.floor is not None and len(model.policies.floor[0]) < 2:
        return None
    fn = library()
    return None if fn is None else NativeRun(fn, model, run, memo)
