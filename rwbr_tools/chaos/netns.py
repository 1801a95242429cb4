"""Two hosts on one machine: two network namespaces joined by a veth pair (needs root).

"robot" (plant_sim or the bridge, tsmc_controller, recorder) and "pc" (learner) each get
their own network stack; the only path between them is the veth pair, so DDS traffic between
the robot and the PC crosses a link that iptables can degrade or cut:

- names are unique per run: ``rwbr_robot_<pid>`` / ``rwbr_pc_<pid>``, addresses
  ``10.203.<k>.1`` (robot) and ``10.203.<k>.2`` (pc) on a /30, ``k`` from the pid;
- :meth:`TwoHosts.env` is the DDS environment of a process on one side: UDPv4 only
  (``FASTDDS_BUILTIN_TRANSPORTS=UDPv4``: Fast DDS would otherwise use shared memory between
  processes of one machine and bypass the veth), ``ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET`` and
  ``ROS_STATIC_PEERS`` = the other side's address;
- faults: :meth:`TwoHosts.set_loss` (iptables ``statistic --mode random`` DROP on the veth, in
  both namespaces, so both directions lose packets; ``tc netem`` is not available here) and
  :meth:`TwoHosts.cut` (DROP everything on the veth); :meth:`TwoHosts.heal` removes both;
- :meth:`TwoHosts.close` (also on error / SIGINT through the context manager) deletes both
  namespaces, which removes the veth pair, after ending any process still inside them.

``python -m rwbr_tools.chaos.netns`` (``scripts/two_hosts.sh``) makes the pair, checks the link
both ways and removes it again; with ``--keep`` it prints the names and leaves it up until
Ctrl-C.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from typing import Any

#: commands the harness needs (Debian packages iproute2 and iptables)
TOOLS = ("ip", "iptables")


class HostSetupError(RuntimeError):
    """The two hosts cannot be made here (not root, a tool missing, a command refused)."""


def check_privileges() -> None:
    """Raise :class:`HostSetupError` (one line) unless this process is root with ip and iptables."""
    if os.geteuid() != 0:
        raise HostSetupError("needs root (network namespaces and iptables)")
    missing = [t for t in TOOLS if shutil.which(t) is None]
    if missing:
        raise HostSetupError(f"missing {' and '.join(missing)} (apt-get install iproute2 iptables)")


def _run(argv: list[str]) -> str:
    res = subprocess.run(argv, capture_output=True, text=True, timeout=30)
    if res.returncode != 0:
        raise HostSetupError(f"`{' '.join(argv)}` failed: {res.stderr.strip() or res.returncode}")
    return res.stdout


@dataclass(frozen=True)
class Host:
    """One side of the link: its namespace, veth end and address."""

    netns: str
    veth: str
    address: str


@dataclass
class TwoHosts:
    """The robot and PC namespaces of one run (see the module docstring)."""

    robot: Host
    pc: Host
    up: bool = False

    @classmethod
    def for_pid(cls, pid: int | None = None) -> TwoHosts:
        """Names and addresses of run ``pid`` (default: this process)."""
        pid = os.getpid() if pid is None else pid
        k = pid % 254 + 1
        return cls(
            Host(f"rwbr_robot_{pid}", f"rwr{pid}", f"10.203.{k}.1"),
            Host(f"rwbr_pc_{pid}", f"rwp{pid}", f"10.203.{k}.2"),
        )

    def host(self, side: str) -> Host:
        """``robot`` or ``pc``."""
        if side not in ("robot", "pc"):
            raise ValueError(f"side must be robot or pc, got {side!r}")
        return self.robot if side == "robot" else self.pc

    def peer(self, side: str) -> Host:
        return self.pc if side == "robot" else self.robot

    # --- life cycle -----------------------------------------------------------------------------

    def create(self) -> None:
        """Make both namespaces, the veth pair between them, addresses, links up."""
        check_privileges()
        self.up = True  # from here on, close() cleans up whatever exists
        r, p = self.robot, self.pc
        _run(["ip", "netns", "add", r.netns])
        _run(["ip", "netns", "add", p.netns])
        _run(["ip", "link", "add", r.veth, "netns", r.netns, "type", "veth",
              "peer", "name", p.veth, "netns", p.netns])  # fmt: skip
        for h in (r, p):
            _run(["ip", "-n", h.netns, "addr", "add", f"{h.address}/30", "dev", h.veth])
            _run(["ip", "-n", h.netns, "link", "set", "lo", "up"])
            _run(["ip", "-n", h.netns, "link", "set", h.veth, "up"])
            _run(["ip", "-n", h.netns, "link", "set", h.veth, "multicast", "on"])

    def close(self) -> None:
        """End every process still in the namespaces, then delete them (and the veth pair)."""
        if not self.up:
            return
        for h in (self.robot, self.pc):
            res = subprocess.run(["ip", "netns", "pids", h.netns], capture_output=True, text=True)
            for pid in res.stdout.split():
                with contextlib.suppress(ProcessLookupError, ValueError):
                    os.kill(int(pid), signal.SIGKILL)
            subprocess.run(["ip", "netns", "del", h.netns], capture_output=True)
        self.up = False

    def __enter__(self) -> TwoHosts:
        try:
            self.create()
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    # --- processes ------------------------------------------------------------------------------

    def exec_prefix(self, side: str) -> list[str]:
        """``ip netns exec NS``: prepend to a command to run it on ``side``."""
        return ["ip", "netns", "exec", self.host(side).netns]

    def env(self, side: str, base: dict[str, str] | None = None) -> dict[str, str]:
        """The environment of a DDS process on ``side``: UDPv4 over the veth only."""
        env = dict(os.environ if base is None else base)
        env["FASTDDS_BUILTIN_TRANSPORTS"] = "UDPv4"
        env.pop("FASTRTPS_DEFAULT_PROFILES_FILE", None)  # its whitelist is the loopback only
        env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SUBNET"
        env["ROS_STATIC_PEERS"] = self.peer(side).address
        env.pop("ROS_LOCALHOST_ONLY", None)
        return env

    # --- faults on the link ---------------------------------------------------------------------

    def _iptables(self, side: str, *rule: str) -> None:
        _run([*self.exec_prefix(side), "iptables", *rule])

    def set_loss(self, probability: float) -> None:
        """Drop each packet arriving over the veth with ``probability``, on both sides."""
        if not 0.0 < probability < 1.0:
            raise ValueError(f"loss probability must be in (0, 1), got {probability!r}")
        for side in ("robot", "pc"):
            match = ["-m", "statistic", "--mode", "random", "--probability", f"{probability:g}"]
            self._iptables(side, "-A", "INPUT", "-i", self.host(side).veth, *match, "-j", "DROP")

    def cut(self) -> None:
        """Drop every packet arriving over the veth, on both sides (the link is cut)."""
        for side in ("robot", "pc"):
            self._iptables(side, "-A", "INPUT", "-i", self.host(side).veth, "-j", "DROP")

    def heal(self) -> None:
        """Remove every loss or cut rule: the link is whole again."""
        for side in ("robot", "pc"):
            self._iptables(side, "-F", "INPUT")

    def ping(self, side: str, count: int = 3) -> int:
        """Packets of ``count`` pings from ``side`` to the other side that came back."""
        res = subprocess.run(
            [*self.exec_prefix(side), "ping", "-c", str(count), "-i", "0.2", "-W", "1",
             self.peer(side).address],
            capture_output=True, text=True,
        )  # fmt: skip
        for line in res.stdout.splitlines():
            if "received" in line:
                return int(line.split(",")[1].split()[0])
        return 0


def main(argv: list[str] | None = None) -> int:
    """Make the pair, check the link both ways, remove it (``--keep``: until Ctrl-C)."""
    p = argparse.ArgumentParser(prog="two_hosts", description=__doc__.split("\n")[0])
    p.add_argument("--keep", action="store_true", help="leave the pair up until Ctrl-C")
    args = p.parse_args(argv)
    hosts = TwoHosts.for_pid()
    try:
        with hosts:
            for side in ("robot", "pc"):
                h = hosts.host(side)
                print(f"{side}: netns {h.netns}, {h.veth} {h.address}")
            if shutil.which("ping"):
                got = hosts.ping("robot")
                print(f"link robot -> pc: {got}/3 pings answered")
            hosts.set_loss(0.5)
            hosts.heal()
            print("iptables in both namespaces: ok")
            if args.keep:
                print(f"run a process on a side: {' '.join(hosts.exec_prefix('pc'))} CMD")
                print("Ctrl-C removes both namespaces")
                while True:
                    time.sleep(1.0)
    except HostSetupError as exc:
        print(f"two_hosts: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        pass
    print("removed both namespaces")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
