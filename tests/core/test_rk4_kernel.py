"""The plant's RK4 in C (rwbr_sim/rk4_kernel.c) gives rk4_hold's Python loop results to the last
bit: arrays (BatchPlant) and one plant's floats (RwbrPlant), the ideal motor and real ones at
their limits, shared and per-plant disturbances, and a fall within the interval."""

from __future__ import annotations

import numpy as np
import pytest
from kernel_helpers import library_is_off_with

from rwbr_sim.actuator import PROFILES, ActuatorLimits
from rwbr_sim.elementwise import ARRAY, SCALAR
from rwbr_sim.plant import rk4_hold
from rwbr_sim.rk4_native import library

MOTORS = [PROFILES["ideal"], PROFILES["prototype"], ActuatorLimits(0.3, 80.0), ActuatorLimits(0.5)]


def _inputs(rng: np.random.Generator, plants: int, n: int):
    state = [rng.normal(0, s, plants) for s in (0.3, 1.0, 50.0, 60.0)]
    tau = rng.normal(0, 0.8, plants)
    dd = rng.normal(0, 0.2, (2 * n + 1, plants))
    d2 = rng.normal(0, 0.05, 2 * n + 1)
    coeffs = (
        rng.uniform(2.5, 3.2, plants),
        rng.uniform(0.02, 0.03, plants),
        1.0 / rng.uniform(2e-3, 3e-3, plants),
    )
    return state, tau, dd, d2, coeffs


def _same(a, b) -> None:
    (sa, *ra), (sb, *rb) = a, b
    for x, y in zip(sa, sb, strict=True):
        assert np.array_equal(x, y)
    for x, y in zip(ra[:-1], rb[:-1], strict=True):
        assert np.array_equal(x, y)
    fa, fb = ra[-1], rb[-1]
    for name in ("energy", "tau_sq", "t_torque_limit", "t_speed_limit"):
        assert np.array_equal(getattr(fa, name), getattr(fb, name)), name


def test_the_kernel_is_built_here():
    assert library() is not None  # gcc is here (and in CI): the plants run the kernel


@pytest.mark.parametrize("motor", MOTORS, ids=["ideal", "prototype", "small", "torque_only"])
def test_kernel_equals_the_python_loop_bit_for_bit(motor):
    rng = np.random.default_rng(5)
    for n, h in ((20, 1e-3), (3, 4e-4), (1, 1e-3)):
        state, tau, dd, d2, coeffs = _inputs(rng, 64, n)
        args = (n, h, coeffs, (1.0, 1.0), 0.5, motor)
        for shared in (False, True):  # d1 - d2 per plant, or one list for all (no d1)
            ddx = (0.0 - d2).tolist() if shared else dd
            ref = rk4_hold(
                state, tau, ddx, d2.tolist(), *args, 0.0, np.zeros(64, bool), ARRAY, native=False
            )
            got = rk4_hold(state, tau, ddx, d2.tolist(), *args, 0.0, np.zeros(64, bool), ARRAY)
            _same(ref, got)
            assert got[4].any() and not got[4].all()  # some fall within the interval
        for i in range(8):  # one plant's floats, as RwbrPlant steps it
            s = [float(v[i]) for v in state]
            c = tuple(float(v[i]) for v in coeffs)
            one = (n, h, c, (1.0, 1.0), 0.5, motor, 0.0, False, SCALAR)
            stages = (float(tau[i]), dd[:, i].tolist(), d2.tolist())
            ref = rk4_hold(s, *stages, *one, native=False)
            got = rk4_hold(s, *stages, *one)
            _same(ref, got)
            assert isinstance(got[1], float) and isinstance(got[4], bool)
            assert all(isinstance(v, float) for v in got[0])


def test_the_kernel_refuses_stages_of_the_wrong_size():
    with pytest.raises(ValueError, match="stages"):
        rk4_hold([np.zeros(2)] * 4, np.zeros(2), [0.0] * 3, [0.0] * 5, 2, 1e-3, (2.9, 0.025, 400.0),
                 (1.0, 1.0), 0.5, PROFILES["ideal"], 0.0, np.zeros(2, bool), ARRAY)  # fmt: skip


def test_the_kernel_can_be_switched_off():
    assert library_is_off_with("rwbr_sim.rk4_native", "RWBR_RK4_KERNEL")
