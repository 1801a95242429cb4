"""``rwbr bag info``: topics, types, counts, rates, duration and size of a bag (no ROS needed)."""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass, field
from pathlib import Path

from mcap.reader import make_reader

from rwbr_bag.metadata import METADATA_FILE, read_metadata
from rwbr_bag.reader import bag_files
from rwbr_bag.recover import is_complete, salvage


@dataclass
class TopicInfo:
    """One topic of a bag."""

    name: str
    type: str
    count: int
    rate_hz: float  # (count - 1) over the topic's own first-to-last span
    serialization_format: str = "cdr"


@dataclass
class FileInfo:
    """One storage file."""

    name: str
    size: int
    complete: bool
    message_count: int


@dataclass
class BagInfo:
    """What ``rwbr bag info`` prints."""

    path: Path
    files: list[FileInfo] = field(default_factory=list)
    topics: list[TopicInfo] = field(default_factory=list)
    start_ns: int = 0
    end_ns: int = 0
    message_count: int = 0
    storage_identifier: str = "mcap"
    ros_distro: str = ""
    has_metadata: bool = False

    @property
    def size(self) -> int:
        return sum(f.size for f in self.files)

    @property
    def duration_s(self) -> float:
        return (self.end_ns - self.start_ns) * 1e-9

    @property
    def complete(self) -> bool:
        return self.has_metadata and all(f.complete for f in self.files)


def _index_times(path: Path) -> dict[int, tuple[int, int]]:
    """Per channel id: first and last log time, from the message indexes (no decompression)."""
    from mcap.data_stream import ReadDataStream
    from mcap.records import MessageIndex

    out: dict[int, tuple[int, int]] = {}
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
        if summary is None:
            return out
        for ci in summary.chunk_indexes:
            for cid, offset in ci.message_index_offsets.items():
                f.seek(offset + 9)  # opcode (1) + record length (8)
                mi = MessageIndex.read(ReadDataStream(f))
                if not mi.records:
                    continue
                times = [t for t, _ in mi.records]
                lo, hi = min(times), max(times)
                if cid in out:
                    lo, hi = min(lo, out[cid][0]), max(hi, out[cid][1])
                out[cid] = (lo, hi)
    return out


@dataclass
class _Acc:
    type: str
    fmt: str
    count: int = 0
    first: int | None = None
    last: int | None = None

    def add(self, count: int, first: int | None, last: int | None) -> None:
        self.count += count
        if first is not None:
            self.first = first if self.first is None else min(self.first, first)
        if last is not None:
            self.last = last if self.last is None else max(self.last, last)


def bag_info(bag: str | Path) -> BagInfo:
    """Collect :class:`BagInfo` from the files' summaries (counting what a killed file holds)."""
    bag = Path(bag)
    info = BagInfo(bag, has_metadata=(bag / METADATA_FILE).is_file())
    if info.has_metadata:
        info.ros_distro = read_metadata(bag).ros_distro
    acc: dict[str, _Acc] = {}
    for path in bag_files(bag):
        complete = is_complete(path)
        if complete:
            with open(path, "rb") as f:
                summary = make_reader(f).get_summary()
            assert summary is not None
            counts = dict(summary.statistics.channel_message_counts) if summary.statistics else {}
            times = _index_times(path)
            channels, schemas = summary.channels, summary.schemas
        else:
            s = salvage(path)
            counts, times = {}, {}
            for m in s.messages:
                counts[m.channel_id] = counts.get(m.channel_id, 0) + 1
                lo, hi = times.get(m.channel_id, (m.log_time, m.log_time))
                times[m.channel_id] = (min(lo, m.log_time), max(hi, m.log_time))
            channels, schemas = s.channels, s.schemas
        for cid, ch in channels.items():
            typ = schemas[ch.schema_id].name if ch.schema_id in schemas else ""
            a = acc.setdefault(ch.topic, _Acc(typ, ch.message_encoding))
            first, last = times.get(cid, (None, None))
            a.add(counts.get(cid, 0), first, last)
        info.files.append(FileInfo(path.name, path.stat().st_size, complete, sum(counts.values())))
    firsts = [a.first for a in acc.values() if a.first is not None]
    lasts = [a.last for a in acc.values() if a.last is not None]
    info.start_ns = min(firsts, default=0)
    info.end_ns = max(lasts, default=0)
    info.message_count = sum(f.message_count for f in info.files)
    for name, a in acc.items():
        span = (a.last - a.first) * 1e-9 if a.first is not None and a.last is not None else 0.0
        rate = (a.count - 1) / span if a.count > 1 and span > 0 else 0.0
        info.topics.append(TopicInfo(name, a.type, a.count, rate, a.fmt))
    return info


def _human(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    return f"{n:.1f} GiB"


def _stamp(ns: int) -> str:
    t = dt.datetime.fromtimestamp(ns * 1e-9, tz=dt.UTC)
    return f"{t:%Y-%m-%d %H:%M:%S.%f} UTC ({ns * 1e-9:.9f})"


def format_info(info: BagInfo) -> str:
    """Text like ``ros2 bag info``."""
    lines = [
        f"Files:             {', '.join(f.name for f in info.files)}",
        f"Bag size:          {_human(info.size)}",
        f"Storage id:        {info.storage_identifier}",
        f"ROS Distro:        {info.ros_distro or 'unknown'}",
        f"Duration:          {info.duration_s:.3f}s",
        f"Start:             {_stamp(info.start_ns)}",
        f"End:               {_stamp(info.end_ns)}",
        f"Messages:          {info.message_count}",
    ]
    width = max((len(t.name) for t in info.topics), default=0)
    twidth = max((len(t.type) for t in info.topics), default=0)
    for i, t in enumerate(info.topics):
        head = "Topic information: " if i == 0 else " " * 19
        lines.append(
            f"{head}Topic: {t.name:<{width}} | Type: {t.type:<{twidth}} | Count: {t.count:>7} | "
            f"Rate: {t.rate_hz:8.2f} Hz | Serialization Format: {t.serialization_format}"
        )
    if not info.complete:
        bad = [f.name for f in info.files if not f.complete]
        what = f"incomplete files {bad}" if bad else "no metadata.yaml"
        lines.append(
            f"WARNING: {what} (recorder killed?); counts above are what "
            f"`rwbr bag recover {info.path}` would keep"
        )
    return "\n".join(lines)
