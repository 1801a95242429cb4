"""ROS parameters of ``plant_sim``: the plant core's dataclasses (true parameters of eq. 1,
disturbance of eqs. 27-28, actuator limits) and the node's own settings."""

from __future__ import annotations

import math

from rwbr_common.model import TRUE_PARAMS
from rwbr_common.ros_params import (
    COMMON_SCALARS,
    NodeSchema,
    Scalar,
    fall_angle_check,
    non_negative,
    one_of,
    positive,
    positive_or_inf,
    q_diag_check,
)
from rwbr_sim.disturbance import Disturbance
from rwbr_sim.plant import ActuatorLimits

SIM_SCHEMA = NodeSchema(
    node="plant_sim",
    groups={"plant": TRUE_PARAMS, "disturbance": Disturbance(case=1), "limits": ActuatorLimits()},
    skip={"disturbance": ("pulses",)},
    variable_length=("disturbance.freqs",),
    scalars={
        "rate_hz": Scalar(
            200.0, "integration and publish rate of Imu/JointState", positive("rate_hz")
        ),
        "telemetry_hz": Scalar(50.0, "rate of the sim telemetry", positive("telemetry_hz")),
        "cmd_timeout": Scalar(
            0.1, "s: a command older than this is stale -> zero torque", positive("cmd_timeout")
        ),
        "max_abs_tau": Scalar(
            math.inf, "commands with |tau| above this are rejected", positive_or_inf("max_abs_tau")
        ),
        "phi0": Scalar(0.1, "initial roll angle, rad"),
        "phi_dot0": Scalar(0.0, "initial roll rate, rad/s"),
        "max_step": Scalar(1e-3, "s: RK4 step bound", positive("max_step")),
        "fall_angle": Scalar(math.pi / 3, "rad: |phi| above this is a fall", fall_angle_check),
        "q_diag": Scalar(
            (1.0, 1.0), "Q = diag(q1, q2) of the ground-truth state cost", q_diag_check
        ),
        "duration": Scalar(
            0.0, "s of plant time, then the sim stops (0: run forever)", non_negative("duration")
        ),
        "loop": Scalar(
            "thread",
            "real-time stepping: thread (a deadline loop in its own thread) or timer (an rclpy "
            "timer on the executor)",
            one_of("loop", ("thread", "timer")),
        ),
        "wait_for_command": Scalar(
            True, "real time: hold the initial state until the first command arrives"
        ),
        "wait_subscribers": Scalar(
            1,
            "hold the initial state (publishing nothing) until the IMU has this many matched "
            "subscriptions (e.g. controller + recorder): no message is lost to a late DDS match",
            non_negative("wait_subscribers"),
        ),
        "wait_telemetry_subscribers": Scalar(
            0,
            "the same for the sim telemetry (e.g. a monitor + recorder)",
            non_negative("wait_telemetry_subscribers"),
        ),
        "start_settle": Scalar(
            0.5,
            "wall s: once those subscribers have matched, hold the initial state this much "
            "longer: a publisher can see a subscriber before the subscriber sees it, and a "
            "message sent in between is lost to that subscriber (0: start at once)",
            non_negative("start_settle"),
        ),
        "publish_clock": Scalar(False, "run on sim time: publish /clock, stamp with sim time"),
        "speed": Scalar(
            1.0,
            "sim time / wall time when publish_clock (0: as fast as possible)",
            non_negative("speed"),
        ),
        "lockstep_period": Scalar(
            0.0,
            "s: control period to wait for a command at (0: off)",
            non_negative("lockstep_period"),
        ),
        "lockstep_learner_period": Scalar(
            0.0,
            "s: learner period to wait for kappa at (0: off)",
            non_negative("lockstep_learner_period"),
        ),
        "lockstep_timeout": Scalar(
            1.0,
            "wall s to wait for a command before advancing anyway",
            positive("lockstep_timeout"),
        ),
        "kappa_wait_timeout": Scalar(
            0.2, "wall s to wait for kappa before advancing anyway", positive("kappa_wait_timeout")
        ),
        "start_timeout": Scalar(
            30.0, "wall s to wait at t = 0 for the other nodes", positive("start_timeout")
        ),
        **COMMON_SCALARS,
    },
)
