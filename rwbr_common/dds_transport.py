"""The DDS transport of a graph on one machine: UDPv4 on 127.0.0.1, no shared memory.

Measured here (docs/nodes.md, "DDS transport"): with Fast DDS's shared-memory transport, which
rmw_fastrtps uses between processes of one machine and always adds under
``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, a process's publishing thread sleeps about 0.33 s
in ``clock_nanosleep`` while holding a DDS lock (its receive and event threads wait on it) when
another participant joins the domain, for example a learner restarted after a crash. A real-time
loop then publishes nothing for 0.33 s, the plant applies zero torque on the stale command, and
the robot swings (0.24 rad in the learner-kill test). Over UDP on the loopback the same starts
never stalled (0 stalls in 24 learner starts, against a stall in most runs of 4 starts).

:func:`localhost_udp` gives a process environment the Fast DDS profile
``fastdds_localhost_udp.xml`` with the discovery range SUBNET, so that rmw_fastrtps takes the
profile as it is. The profile is what rmw_fastrtps builds for LOCALHOST minus shared memory:
UDPv4 whitelisted to 127.0.0.1 (builtin transports off), unicast discovery to the participant
ports of 127.0.0.1, no multicast; so the traffic stays on 127.0.0.1, as LOCALHOST kept it. It
also has 4 MiB socket buffers and announces a participant for 2 s after start and every second
after, which a recorder of a 9-participant fleet needed over UDP (docs/nodes.md). An environment
that already chooses a transport or a profile, or a discovery range other than LOCALHOST (a
robot and a PC on a network), is left as it is.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

#: the Fast DDS XML profile (package data of rwbr_common)
PROFILE = Path(__file__).resolve().with_name("fastdds_localhost_udp.xml")

#: variables by which a user chooses the transport; any of them set: the environment is theirs
USER_TRANSPORT_KEYS = (
    "FASTRTPS_DEFAULT_PROFILES_FILE",
    "FASTDDS_DEFAULT_PROFILES_FILE",
    "FASTDDS_BUILTIN_TRANSPORTS",
    "ROS_STATIC_PEERS",
)

#: what :func:`localhost_udp` may set: copy these into ``os.environ`` for a participant created
#: in this process
KEYS = ("ROS_AUTOMATIC_DISCOVERY_RANGE", "FASTRTPS_DEFAULT_PROFILES_FILE")


def localhost_udp(env: Mapping[str, str]) -> dict[str, str]:
    """A copy of ``env`` whose DDS traffic is UDPv4 on 127.0.0.1 (see the module docstring).

    Applied only where ``env`` asks for a graph on this machine (discovery range LOCALHOST, or
    unset) and chooses no transport of its own (none of ``USER_TRANSPORT_KEYS``)."""
    out = dict(env)
    if any(out.get(k) for k in USER_TRANSPORT_KEYS):
        return out
    if out.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST") != "LOCALHOST":
        return out
    # LOCALHOST would make rmw_fastrtps add its own transports (shared memory among them); with
    # SUBNET it uses the profile's, whose whitelist keeps every packet on the loopback
    out["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SUBNET"
    out["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(PROFILE)
    return out
