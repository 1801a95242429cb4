"""Benchmark of the bag integrity checks: how fast ``rwbr bag info`` (every chunk decompressed
and CRC-checked) and ``rwbr bag recover`` (a bag with one flipped chunk rewritten) run, compared
with reading the summary only. Prints figures; asserts nothing.

    .venv/bin/python benchmarks/bench_bag_integrity.py [--messages N] [--chunk-size BYTES]
"""

from __future__ import annotations

import argparse
import random
import tempfile
import time
from pathlib import Path

from mcap.reader import make_reader

from msg_defs import IMU, TOPICS
from msg_defs.qos import to_yaml_dict
from rwbr_bag.info import bag_info
from rwbr_bag.recover import recover_bag
from rwbr_bag.writer import DEFAULT_CHUNK_SIZE, BagWriter


def _payload(rng: random.Random, i: int) -> bytes:
    """An IMU-sized payload: a counter, 10 noisy float64 values, the rest constant (like the
    covariances and frame id of a real sensor_msgs/Imu)."""
    return i.to_bytes(8, "little") + rng.randbytes(80) + bytes(240)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--messages", type=int, default=200_000, help="messages (200000)")
    ap.add_argument("--chunk-size", type=int, default=DEFAULT_CHUNK_SIZE, help="bytes per chunk")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / "bench"
        w = BagWriter(bag, chunk_size=args.chunk_size, flush_period_s=0)
        for t in TOPICS:
            w.add_topic(t.name, t.type, [to_yaml_dict(t.qos)])
        rng = random.Random(1)
        t0 = time.perf_counter()
        for i in range(args.messages):
            ns = 10**9 + i * 1_000_000
            w.write(IMU.name, _payload(rng, i), ns)
        w.close()
        write_s = time.perf_counter() - t0
        (path,) = bag.glob("*.mcap")
        size = path.stat().st_size
        raw = w.bytes_written

        t0 = time.perf_counter()
        with open(path, "rb") as f:
            summary = make_reader(f).get_summary()
        summary_s = time.perf_counter() - t0
        assert summary is not None
        chunks = summary.chunk_indexes

        t0 = time.perf_counter()
        info = bag_info(bag)
        info_s = time.perf_counter() - t0

        c = chunks[len(chunks) // 2]
        data = bytearray(path.read_bytes())
        data[c.chunk_start_offset + c.chunk_length // 2] ^= 0xFF
        path.write_bytes(bytes(data))
        t0 = time.perf_counter()
        report = recover_bag(bag)
        recover_s = time.perf_counter() - t0

    mb = size / 1e6
    print(
        f"{args.messages} messages, {raw / 1e6:.1f} MB payload, file {mb:.1f} MB in "
        f"{len(chunks)} chunks of {args.chunk_size} B (zstd); written in {write_s:.2f} s"
    )
    print(f"summary only (no check):     {summary_s * 1e3:8.1f} ms")
    print(
        f"bag info (all CRCs checked): {info_s * 1e3:8.1f} ms  ({mb / info_s:.0f} MB/s of file, "
        f"{raw / 1e6 / info_s:.0f} MB/s of payload, {info.message_count} messages)"
    )
    print(
        f"recover (1 bad chunk):       {recover_s * 1e3:8.1f} ms  (kept {report.messages_kept}, "
        f"dropped {args.messages - report.messages_kept})"
    )


if __name__ == "__main__":
    main()
