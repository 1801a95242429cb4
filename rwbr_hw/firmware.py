"""The board's C library (firmware/) built with gcc and loaded with ctypes (for ``rwbr board``
and the tests). ``build()`` compiles ``librwbr_board.so`` once per source hash into a cache
folder; :class:`BoardLib` wraps its functions; :class:`CBoard` is one board instance with its
four port functions given as Python callables.
"""

from __future__ import annotations

import ctypes as ct
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from rwbr_common import native
from rwbr_common.bounds import MAX_WHEEL_TORQUE
from rwbr_common.model import NOMINAL_PARAMS, RwbrParams
from rwbr_common.native import build_shared, source_hash
from rwbr_control.tsmc import KappaBounds, TsmcGains
from rwbr_control.wheel_loop import WheelLoopConfig, loop_gains
from rwbr_sim.actuator import ActuatorLimits


def _firmware_dir() -> Path:
    """firmware/ of the source tree, or share/rwbr/firmware of a colcon install."""
    here = Path(__file__).resolve().parents[1] / "firmware"
    if here.is_dir():
        return here
    try:
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory("rwbr")) / "firmware"
    except (ImportError, LookupError, ValueError):
        return here


FIRMWARE = _firmware_dir()
SOURCES = ("rwbr_board.c", "rwbr_tsmc.c")
CFLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off", "-fPIC")
COUNTERS = (
    "rx_frames",
    "rx_bad_crc",
    "rx_bad_signature",
    "rx_malformed",
    "rx_wrong_system",
    "cmd_accepted",
    "cmd_rejected",
    "kappa_accepted",
    "kappa_rejected",
    "watchdog_trips",
    "frames_sent",
    "tx_overflow",
    "control_steps",
    "kappa_valid_steps",
    "heartbeats_rx",
    "rx_unsigned",
    "rx_replay",
    "rx_future",
    "rx_old_stream",
    "streams_evicted",
)
VALUES = ("tau", "running", "watchdog", "V_c", "V_c_effort", "kappa_valid")


def _source_hash() -> str:
    files = [p for p in FIRMWARE.rglob("*") if p.is_file() and p.suffix in (".c", ".h")]
    return source_hash(files, FIRMWARE, CFLAGS)


def cache_dir() -> Path:
    return native.cache_dir("firmware")


def build(out: Path | None = None) -> Path:
    """Compile firmware/ into a shared library (cached by source hash); returns its path."""
    lib = out or cache_dir() / f"librwbr_board-{_source_hash()}.so"
    return build_shared([FIRMWARE / s for s in SOURCES], CFLAGS, lib, FIRMWARE, out is not None)


class TsmcConfig(ct.Structure):
    _fields_ = [
        ("alpha0", ct.c_double),
        ("beta0", ct.c_double),
        ("alpha1", ct.c_double),
        ("beta1", ct.c_double),
        ("q0", ct.c_int32),
        ("p0", ct.c_int32),
        ("q1", ct.c_int32),
        ("p1", ct.c_int32),
        ("x1_floor", ct.c_double),
        ("M", ct.c_double),
        ("g", ct.c_double),
        ("J", ct.c_double),
        ("I2", ct.c_double),
        ("k_min", ct.c_double * 2),
        ("k_max", ct.c_double * 2),
        ("max_torque", ct.c_double),
        ("max_wheel_speed", ct.c_double),
        ("loop_on", ct.c_int32),
        ("loop_k", ct.c_double),
        ("loop_wf", ct.c_double),
        ("loop_lean_max", ct.c_double),
        ("period_s", ct.c_double),
    ]


class TsmcOut(ct.Structure):
    _fields_ = [
        (n, ct.c_double)
        for n in ("x1", "x2", "s", "zeta1", "zeta2", "u_eq", "u_tsmc", "u_adp", "u", "tau")
    ] + [
        ("kappa", ct.c_double * 2),
        ("phi_d", ct.c_double),
        ("phi_d_dot", ct.c_double),
        ("phi_d_ddot", ct.c_double),
        ("tau_cmd", ct.c_double),
        ("saturated", ct.c_int32),
    ]


class Loop(ct.Structure):
    _fields_ = [("y", ct.c_double), ("v", ct.c_double)]


class Kappa(ct.Structure):
    _fields_ = [
        ("have", ct.c_int32),
        ("stamp_us", ct.c_uint64),
        ("k", ct.c_double * 2),
        ("horizon_s", ct.c_double),
    ]


class BoardConfig(ct.Structure):
    _fields_ = [
        ("split", ct.c_int32),
        ("use_learner", ct.c_int32),
        ("signed_link", ct.c_int32),
        ("boot_id", ct.c_uint32),
        ("key", ct.c_uint8 * 32),
        ("link_id", ct.c_uint8),
        ("system_id", ct.c_uint8),
        ("component_id", ct.c_uint8),
        ("peer_system_id", ct.c_uint8),
        ("peer_component_id", ct.c_uint8),
        ("sign_ts_boot", ct.c_uint64),
        ("max_sign_ahead_s", ct.c_double),
        ("max_kappa_horizon_s", ct.c_double),
        ("cmd_timeout_s", ct.c_double),
        ("control_hz", ct.c_double),
        ("heartbeat_s", ct.c_double),
        ("max_abs_tau", ct.c_double),
        ("q_diag", ct.c_double * 2),
        ("r", ct.c_double),
        ("tsmc", TsmcConfig),
    ]


IMU_FN = ct.CFUNCTYPE(ct.c_int, ct.c_void_p, ct.POINTER(ct.c_double), ct.POINTER(ct.c_double))
TORQUE_FN = ct.CFUNCTYPE(None, ct.c_void_p, ct.c_double)
CLOCK_FN = ct.CFUNCTYPE(ct.c_uint64, ct.c_void_p)


class Port(ct.Structure):
    _fields_ = [
        ("read_imu", IMU_FN),
        ("read_encoder", IMU_FN),
        ("set_torque", TORQUE_FN),
        ("clock_us", CLOCK_FN),
        ("ctx", ct.c_void_p),
    ]


def tsmc_config(
    gains: TsmcGains | None = None,
    bounds: KappaBounds | None = None,
    nominal: RwbrParams = NOMINAL_PARAMS,
    motor: ActuatorLimits | None = None,
    wheel_loop: WheelLoopConfig | None = None,
    period: float = 0.02,
) -> TsmcConfig:
    """The C TSMC configuration of the Python core's dataclasses (defaults: eq. 25, the ideal
    motor); the wheel-speed loop's gains are derived as the Python core derives them."""
    g = gains or TsmcGains()
    b = bounds or KappaBounds()
    m = motor or ActuatorLimits()
    lg = loop_gains(wheel_loop or WheelLoopConfig(), nominal, m)
    return TsmcConfig(
        g.alpha0,
        g.beta0,
        g.alpha1,
        g.beta1,
        g.q0,
        g.p0,
        g.q1,
        g.p1,
        g.x1_floor,
        nominal.M,
        nominal.g,
        nominal.J,
        nominal.I2,
        (ct.c_double * 2)(*b.k_min),
        (ct.c_double * 2)(*b.k_max),
        m.max_torque,
        m.max_wheel_speed,
        int(lg is not None),
        lg.k if lg else 0.0,
        lg.wf if lg else 0.0,
        lg.lean_max if lg else 0.0,
        period,
    )


def board_torque_bound(motor: ActuatorLimits) -> float:
    """The board's ``max_abs_tau``: the motor's stall torque (for the ideal motor, which has
    none, rwbr_common.bounds.MAX_WHEEL_TORQUE)."""
    return motor.max_torque if math.isfinite(motor.max_torque) else MAX_WHEEL_TORQUE


class BoardLib:
    """The loaded library with typed functions."""

    def __init__(self, path: Path | None = None) -> None:
        self.path = path or build()
        lib = self.lib = ct.CDLL(str(self.path))
        lib.rwbr_board_size.restype = ct.c_size_t
        lib.rwbr_board_init.argtypes = [ct.c_void_p, ct.POINTER(BoardConfig), ct.POINTER(Port)]
        lib.rwbr_board_init.restype = ct.c_int
        lib.rwbr_board_step.argtypes = [ct.c_void_p]
        lib.rwbr_board_receive.argtypes = [ct.c_void_p, ct.c_char_p, ct.c_size_t]
        lib.rwbr_board_receive.restype = ct.c_int
        lib.rwbr_board_next_frame.argtypes = [ct.c_void_p, ct.c_void_p, ct.c_size_t]
        lib.rwbr_board_next_frame.restype = ct.c_size_t
        lib.rwbr_board_counter.argtypes = [ct.c_void_p, ct.c_int]
        lib.rwbr_board_counter.restype = ct.c_uint32
        lib.rwbr_board_value.argtypes = [ct.c_void_p, ct.c_int]
        lib.rwbr_board_value.restype = ct.c_double
        lib.rwbr_tsmc_compute.argtypes = [
            ct.POINTER(TsmcConfig),
            ct.c_double,
            ct.c_double,
            ct.c_double * 2,
            ct.POINTER(TsmcOut),
        ]
        lib.rwbr_tsmc_compute.restype = ct.c_int
        lib.rwbr_kappa_at.argtypes = [
            ct.POINTER(Kappa),
            ct.POINTER(TsmcConfig),
            ct.c_int,
            ct.c_uint64,
            ct.c_double * 2,
        ]
        lib.rwbr_kappa_at.restype = ct.c_int
        lib.rwbr_tsmc_step.argtypes = [
            ct.POINTER(TsmcConfig),
            ct.POINTER(Loop),
            ct.c_double,
            ct.c_double,
            ct.c_double,
            ct.c_double * 2,
            ct.POINTER(TsmcOut),
        ]
        lib.rwbr_tsmc_step.restype = ct.c_int
        lib.rwbr_motor_apply.argtypes = [ct.c_double] * 4
        lib.rwbr_motor_apply.restype = ct.c_double

    def tsmc(
        self, cfg: TsmcConfig, phi: float, phi_dot: float, kappa: tuple[float, float]
    ) -> tuple[TsmcOut, bool]:
        out = TsmcOut()
        clamped = self.lib.rwbr_tsmc_compute(
            ct.byref(cfg), phi, phi_dot, (ct.c_double * 2)(*kappa), ct.byref(out)
        )
        return out, bool(clamped)

    def tsmc_step(
        self,
        cfg: TsmcConfig,
        loop: Loop,
        phi: float,
        phi_dot: float,
        theta_dot: float,
        kappa: tuple[float, float],
    ) -> tuple[TsmcOut, bool]:
        """One control step of the C core (the loop state ``loop`` advances)."""
        out = TsmcOut()
        clamped = self.lib.rwbr_tsmc_step(
            ct.byref(cfg),
            ct.byref(loop),
            phi,
            phi_dot,
            theta_dot,
            (ct.c_double * 2)(*kappa),
            ct.byref(out),
        )
        return out, bool(clamped)

    def motor_apply(self, motor: ActuatorLimits, tau: float, theta_dot: float) -> float:
        """The C board's :meth:`ActuatorLimits.apply`."""
        return float(
            self.lib.rwbr_motor_apply(motor.max_torque, motor.max_wheel_speed, tau, theta_dot)
        )

    def kappa_at(
        self, k: Kappa, cfg: TsmcConfig, use_learner: bool, now_us: int
    ) -> tuple[tuple[float, float], bool]:
        arr = (ct.c_double * 2)()
        valid = self.lib.rwbr_kappa_at(ct.byref(k), ct.byref(cfg), int(use_learner), now_us, arr)
        return (arr[0], arr[1]), bool(valid)


@dataclass
class BoardIO:
    """The four port functions of a board, as Python callables."""

    read_imu: Callable[[], tuple[float, float] | None]
    read_encoder: Callable[[], tuple[float, float] | None]
    set_torque: Callable[[float], None]
    clock_us: Callable[[], int]


class CBoard:
    """One rwbr_board_t of the C library driven from Python."""

    def __init__(self, lib: BoardLib, cfg: BoardConfig, io: BoardIO) -> None:
        self.lib = lib
        self.io = io
        self.mem = ct.create_string_buffer(lib.lib.rwbr_board_size())
        self.buf = ct.create_string_buffer(512)

        def imu(_ctx, a, b):
            v = io.read_imu()
            if v is None:
                return 1
            a[0], b[0] = v
            return 0

        def enc(_ctx, a, b):
            v = io.read_encoder()
            if v is None:
                return 1
            a[0], b[0] = v
            return 0

        # keep the callbacks alive as long as the board
        self._cbs = (
            IMU_FN(imu),
            IMU_FN(enc),
            TORQUE_FN(lambda _c, t: io.set_torque(t)),
            CLOCK_FN(lambda _c: io.clock_us()),
        )
        self.port = Port(*self._cbs, None)
        if lib.lib.rwbr_board_init(self.mem, ct.byref(cfg), ct.byref(self.port)) != 0:
            raise ValueError("rwbr_board_init refused the configuration")

    def step(self) -> list[bytes]:
        """One sensor-loop step; the frames it queued."""
        self.lib.lib.rwbr_board_step(self.mem)
        return self.frames()

    def frames(self) -> list[bytes]:
        out = []
        while True:
            n = self.lib.lib.rwbr_board_next_frame(self.mem, self.buf, len(self.buf))
            if n == 0:
                return out
            out.append(self.buf.raw[:n])

    def receive(self, data: bytes) -> int:
        return self.lib.lib.rwbr_board_receive(self.mem, data, len(data))

    def counters(self) -> dict[str, int]:
        f = self.lib.lib.rwbr_board_counter
        return {n: int(f(self.mem, i)) for i, n in enumerate(COUNTERS)}

    def value(self, name: str) -> float:
        v = self.lib.lib.rwbr_board_value(self.mem, VALUES.index(name))
        return float(v) if math.isfinite(v) else math.nan
