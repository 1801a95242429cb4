"""Recorder benchmark: sustained zero-loss throughput and bag bytes per minute of a standard run.

Starts the ``recorder`` and the test publisher (``tests/support/fixtures_publisher.py``: every
msg_defs topic except /diagnostics at its nominal rate times a scale) as separate processes
over DDS, on a private ROS domain, and compares what was published with what the bag holds.

    .venv/bin/python benchmarks/bench_recorder.py [--standard-s 10] [--scales 1 5 10 20 40]
    .venv/bin/python benchmarks/bench_recorder.py --rate 5000 --sustain-s 60   # the issue's goal

Prints figures; it is not a test. The publisher is a Python process too, so at high scales the
publisher's own rate (printed) may be the limit rather than the recorder.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPO), str(REPO / "tests" / "support")]

from fixtures_publisher import default_topics, rate_of  # noqa: E402
from ros_helpers import RosSession  # noqa: E402

from msg_defs import DIAGNOSTICS  # noqa: E402
from rwbr_bag.metadata import read_metadata  # noqa: E402
from rwbr_tools.up.processes import cpu_seconds  # noqa: E402

PUBLISHER = REPO / "tests" / "support" / "fixtures_publisher.py"


def run(tmp: Path, scale: float, duration: float) -> dict[str, float]:
    """One recording; returns published/recorded counts, rates and sizes."""
    with RosSession(tmp) as ros:
        bag = tmp / "bag"
        rec = ros.start_module("rwbr_bag.recorder_node", ["-o", str(bag)])
        manifest = tmp / "manifest.json"
        pub = ros.start_script(
            PUBLISHER,
            ["--duration", str(duration), "--rate-scale", str(scale), "--manifest", str(manifest),
             "--wait-subscribers", "20"],
        )  # fmt: skip
        cpu0, t0 = cpu_seconds(rec.pid), time.monotonic()
        if pub.wait(timeout=duration + 120) != 0:
            raise RuntimeError(pub.output())
        cpu = (cpu_seconds(rec.pid) - cpu0) / (time.monotonic() - t0)
        if rec.stop(timeout=30) not in (0, 1):
            raise RuntimeError(rec.output())
    man = json.loads(manifest.read_text())
    published = {t: len(v) for t, v in man["topics"].items()}
    meta = read_metadata(bag)
    recorded = {t.name: t.message_count for t in meta.topics if t.name != DIAGNOSTICS.name}
    size = sum((bag / f.path).stat().st_size for f in meta.files)
    n_pub = sum(published.values())
    n_rec = sum(recorded.get(t, 0) for t in published)
    elapsed = float(man["elapsed_s"])
    payload = size  # bytes on disk (zstd-compressed chunks)
    lost_by_topic = {
        t: n - recorded.get(t, 0) for t, n in published.items() if n != recorded.get(t)
    }
    return {
        "lost_by_topic": lost_by_topic,  # type: ignore[dict-item]
        "recorder_cpu_percent": 100.0 * cpu,
        "scale": scale,
        "published": n_pub,
        "recorded": n_rec,
        "lost": n_pub - n_rec,
        "elapsed_s": elapsed,
        "msgs_per_s": n_rec / elapsed,
        "bag_bytes": size,
        "disk_MB_per_s": payload / elapsed / 1e6,
        "bytes_per_min": size / max(meta.duration_ns * 1e-9, elapsed) * 60.0,
    }


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--standard-s", type=float, default=10.0, help="length of the standard run")
    p.add_argument("--scales", type=float, nargs="+", default=[5.0, 10.0, 20.0, 40.0])
    p.add_argument("--burst-s", type=float, default=3.0, help="length of each throughput run")
    p.add_argument(
        "--rate",
        type=float,
        default=None,
        help="instead: one run at this many msg/s in total (every topic scaled alike)",
    )
    p.add_argument("--sustain-s", type=float, default=60.0, help="length of the --rate run")
    args = p.parse_args()
    if args.rate is not None:
        nominal = sum(rate_of(t) for t in default_topics())
        with tempfile.TemporaryDirectory(prefix="bench_recorder_") as d:
            r = run(Path(d) / "rate", args.rate / nominal, args.sustain_s)
        print(
            f"{args.rate:.0f} msg/s asked for {args.sustain_s:.0f} s: published {r['published']} "
            f"in {r['elapsed_s']:.1f} s ({r['published'] / r['elapsed_s']:.0f} msg/s), recorded "
            f"{r['recorded']}, lost {r['lost']} {r['lost_by_topic'] or ''}, "
            f"{r['disk_MB_per_s']:.2f} MB/s to disk, recorder CPU {r['recorder_cpu_percent']:.0f} %"
        )
        return 0 if r["lost"] == 0 else 1
    with tempfile.TemporaryDirectory(prefix="bench_recorder_") as d:
        std = run(Path(d) / "standard", 1.0, args.standard_s)
        print(
            f"standard run ({args.standard_s:.0f} s at nominal rates, {std['msgs_per_s']:.0f} "
            f"msg/s): {std['recorded']}/{std['published']} recorded, "
            f"{std['bytes_per_min'] / 1e6:.2f} MB per minute of bag (zstd chunks)"
        )
        best = None
        for scale in args.scales:
            r = run(Path(d) / f"x{scale:g}", scale, args.burst_s)
            print(
                f"scale x{scale:g}: published {r['published']} in {r['elapsed_s']:.2f} s "
                f"({r['published'] / r['elapsed_s']:.0f} msg/s), recorded {r['recorded']}, "
                f"lost {r['lost']} {r['lost_by_topic'] or ''}, "
                f"{r['disk_MB_per_s']:.2f} MB/s to disk"
            )
            if r["lost"] == 0:
                best = r
            else:
                break
        if best:
            print(
                f"sustained with zero loss: {best['msgs_per_s']:.0f} msg/s, "
                f"{best['disk_MB_per_s']:.2f} MB/s compressed to disk (scale x{best['scale']:g})"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
