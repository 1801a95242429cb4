"""A "fake robot" for the HIL tests: the real RwbrPlant core in real time, speaking the UDP
protocol of rwbr_sim.hil_protocol. Usage: fake_robot.py STATE_PORT CMD_PORT DURATION OUT.json
(first sends a few bad packets: malformed, out-of-order, stale)."""

from __future__ import annotations

import json
import socket
import sys
import time

from rwbr_sim.disturbance import Disturbance
from rwbr_sim.hil_protocol import (
    STATE_FMT,
    BadPacket,
    Receiver,
    StatePacket,
    pack_state,
    unpack_command,
)
from rwbr_sim.plant import PlantState, RwbrPlant

RATE = 200.0


def main() -> int:
    state_port, cmd_port, duration, out = (
        int(sys.argv[1]),
        int(sys.argv[2]),
        float(sys.argv[3]),
        sys.argv[4],
    )
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", cmd_port))
    rx.setblocking(False)
    dest = ("127.0.0.1", state_port)
    plant = RwbrPlant(disturbance=Disturbance(case=1), state=PlantState(0.1, 0.0))
    dt = 1.0 / RATE
    seq = 0
    tau, last_cmd = 0.0, -1.0
    cmds = Receiver(timeout_ns=10**9)
    counts = {"cmd": 0, "cmd_rejected": 0}
    started = False
    max_phi = 0.0
    t0 = time.monotonic()
    k = 0
    injected = False
    while True:
        now = time.monotonic()
        while True:
            try:
                data = rx.recv(256)
            except BlockingIOError:
                break
            try:
                c = unpack_command(data)
                cmds.accept(c.seq, c.t_ns, time.monotonic_ns())
            except BadPacket:
                counts["cmd_rejected"] += 1
                continue
            tau, last_cmd, started = c.tau, now, True
            counts["cmd"] += 1
        if started:
            held = tau if now - last_cmd <= 0.1 else 0.0
            plant.step(held, dt)
            max_phi = max(max_phi, abs(plant.state.phi))
            if plant.fell or plant.t >= duration:
                break
        elif now - t0 > 30:
            break
        st = plant.state
        seq += 1
        pkt = StatePacket(seq, time.monotonic_ns(), st.phi, st.phi_dot, st.theta, st.theta_dot, tau)

        if started and not injected and counts["cmd"] >= 10:
            # bad packets, once the bridge is surely receiving (it answers): malformed, out of
            # order, stale
            injected = True
            tx.sendto(b"\x00" * 7, dest)
            tx.sendto(pack_state(StatePacket(seq - 5, pkt.t_ns, *[0.0] * 5)), dest)
            tx.sendto(pack_state(StatePacket(seq, pkt.t_ns - 10**9, 0.0, 0.0, 0.0, 0.0, 0.0)), dest)
            seq += 1
            pkt = StatePacket(seq, *list(vars(pkt).values())[1:])
        tx.sendto(pack_state(pkt), dest)
        k += 1
        time.sleep(max(0.0, t0 + k * dt - time.monotonic()))
    result = {
        "fell": plant.fell,
        "t": plant.t,
        "max_phi_late": max_phi,
        "final_phi": plant.state.phi,
        "sent": seq,
        **counts,
        "state_size": STATE_FMT.size,
    }
    with open(out, "w") as fh:
        json.dump(result, fh)
    return 0


if __name__ == "__main__":
    sys.exit(main())
