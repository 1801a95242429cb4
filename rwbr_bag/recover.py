"""Recover a bag left by a hard kill (SIGKILL, power cut of the process): ``rwbr bag recover``.

A killed recorder leaves its last ``.mcap`` file without summary and footer, possibly ending in a
half-written chunk, and maybe no ``metadata.yaml``. Recovery reads each such file record by
record, keeps every schema, channel and message up to the last chunk that is complete and passes
its CRC, and rewrites the file as a complete MCAP (summary, indexes, ``rosbag2`` metadata
record). Complete files are left alone. ``metadata.yaml`` is then rebuilt from all files.
"""

from __future__ import annotations

import os
import struct
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Header, Message, Schema
from mcap.stream_reader import MAGIC_SIZE, breakup_chunk
from mcap.writer import CompressionType, Writer

from rwbr_bag.metadata import BagMetadata, FileRecord, TopicRecord, write_metadata
from rwbr_bag.reader import bag_files
from rwbr_bag.writer import DEFAULT_CHUNK_SIZE, LIBRARY, PROFILE

MAGIC = b"\x89MCAP0\r\n"


@dataclass
class Salvage:
    """What could be read from one (possibly truncated) MCAP file."""

    profile: str = PROFILE
    library: str = LIBRARY
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    chunks: int = 0
    good_bytes: int = 0  # bytes up to the end of the last record kept
    total_bytes: int = 0
    complete: bool = False  # reached the footer
    stop_reason: str = ""


@dataclass
class FileRecovery:
    """What recovery did with one file."""

    path: str
    was_complete: bool
    messages_kept: int
    chunks_kept: int
    bytes_dropped: int
    stop_reason: str = ""


@dataclass
class RecoveryReport:
    """The outcome of :func:`recover_bag`."""

    bag_dir: Path
    files: list[FileRecovery]
    metadata: BagMetadata

    @property
    def messages_kept(self) -> int:
        return self.metadata.message_count

    def summary(self) -> str:
        """Human-readable lines."""
        lines = []
        for f in self.files:
            if f.was_complete:
                lines.append(f"{f.path}: complete, {f.messages_kept} messages, left as is")
            else:
                lines.append(
                    f"{f.path}: recovered {f.messages_kept} messages in {f.chunks_kept} complete "
                    f"chunks, dropped {f.bytes_dropped} trailing bytes ({f.stop_reason})"
                )
        lines.append(
            f"kept {self.messages_kept} messages on {len(self.metadata.topics)} topics; "
            f"wrote {self.bag_dir / 'metadata.yaml'}"
        )
        return "\n".join(lines)


def salvage(path: str | Path) -> Salvage:
    """Read a file record by record, stopping at the first truncated or corrupt record."""
    data = Path(path).read_bytes()
    out = Salvage(total_bytes=len(data))
    if data[:MAGIC_SIZE] != MAGIC:
        out.stop_reason = "not an MCAP file"
        return out
    pos = out.good_bytes = MAGIC_SIZE
    while True:
        if pos + 9 > len(data):
            out.stop_reason = "end of file" if pos == len(data) else "truncated record header"
            break
        opcode = data[pos]
        (length,) = struct.unpack_from("<Q", data, pos + 1)
        end = pos + 9 + length
        if end > len(data):
            out.stop_reason = f"truncated record (opcode {opcode:#x})"
            break
        body = ReadDataStream(BytesIO(data[pos + 9 : end]))
        try:
            if opcode == Opcode.HEADER:
                h = Header.read(body)
                out.profile, out.library = h.profile, h.library
            elif opcode == Opcode.SCHEMA:
                s = Schema.read(body)
                out.schemas[s.id] = s
            elif opcode == Opcode.CHANNEL:
                c = Channel.read(body)
                out.channels[c.id] = c
            elif opcode == Opcode.MESSAGE:
                out.messages.append(Message.read(body, length))
            elif opcode == Opcode.CHUNK:
                records = breakup_chunk(Chunk.read(body), validate_crc=True)
                for r in records:
                    if isinstance(r, Schema):
                        out.schemas[r.id] = r
                    elif isinstance(r, Channel):
                        out.channels[r.id] = r
                    elif isinstance(r, Message):
                        out.messages.append(r)
                out.chunks += 1
            elif opcode in (Opcode.DATA_END, Opcode.FOOTER):
                out.complete = opcode == Opcode.FOOTER
                out.good_bytes = end
                out.stop_reason = "end of data section"
                break
        except Exception as exc:  # any parse failure ends the readable part
            out.stop_reason = f"corrupt record (opcode {opcode:#x}): {type(exc).__name__}"
            break
        pos = out.good_bytes = end
    return out


def is_complete(path: str | Path) -> bool:
    """True if the file has a readable summary and footer."""
    try:
        with open(path, "rb") as f:
            return make_reader(f).get_summary() is not None
    except Exception:
        return False


def _stats(messages: list[Message]) -> tuple[int, int]:
    if not messages:
        return 0, 0
    start = min(m.log_time for m in messages)
    return start, max(m.log_time for m in messages) - start


def _topics_from_channels(
    channels: dict[int, Channel], schemas: dict[int, Schema], counts: dict[int, int]
) -> list[TopicRecord]:
    import yaml

    out = []
    for cid, ch in sorted(channels.items()):
        schema = schemas.get(ch.schema_id)
        qos = yaml.safe_load(ch.metadata.get("offered_qos_profiles", "") or "[]") or []
        out.append(
            TopicRecord(
                name=ch.topic,
                type=schema.name if schema else "",
                offered_qos_profiles=list(qos),
                type_description_hash=ch.metadata.get("topic_type_hash", ""),
                message_count=counts.get(cid, 0),
                serialization_format=ch.message_encoding,
            )
        )
    return out


def scan_complete(path: Path) -> tuple[FileRecord, list[TopicRecord]]:
    """File record and per-topic counts of a complete file, from its summary."""
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    st = summary.statistics
    counts = dict(st.channel_message_counts) if st else {}
    n = st.message_count if st else 0
    start = st.message_start_time if st and n else 0
    dur = st.message_end_time - st.message_start_time if st and n else 0
    topics = _topics_from_channels(summary.channels, summary.schemas, counts)
    return FileRecord(path.name, start, dur, n), topics


def _merge(into: dict[str, TopicRecord], topics: list[TopicRecord]) -> None:
    for t in topics:
        if t.name in into:
            into[t.name].message_count += t.message_count
        else:
            into[t.name] = t


def _rewrite(path: Path, s: Salvage, meta: BagMetadata, keep_original: bool) -> None:
    tmp = path.with_name(path.name + ".recovering")
    with open(tmp, "wb") as f:
        w = Writer(f, chunk_size=DEFAULT_CHUNK_SIZE, compression=CompressionType.ZSTD)
        w.start(profile=s.profile, library=s.library)
        schema_ids = {
            sid: w.register_schema(sc.name, sc.encoding, sc.data)
            for sid, sc in sorted(s.schemas.items())
        }
        channel_ids = {
            cid: w.register_channel(
                ch.topic, ch.message_encoding, schema_ids.get(ch.schema_id, 0), dict(ch.metadata)
            )
            for cid, ch in sorted(s.channels.items())
        }
        for m in s.messages:
            w.add_message(channel_ids[m.channel_id], m.log_time, m.data, m.publish_time, m.sequence)
        w.add_metadata("rosbag2", {"serialized_metadata": meta.to_yaml()})
        w.finish()
    if keep_original:
        os.replace(path, path.with_name(path.name + ".orig"))
    os.replace(tmp, path)


def recover_bag(bag_dir: str | Path, keep_original: bool = False) -> RecoveryReport:
    """Make every file of ``bag_dir`` complete and write ``metadata.yaml``."""
    bag_dir = Path(bag_dir)
    files = bag_files(bag_dir)
    records: list[FileRecord] = []
    topics: dict[str, TopicRecord] = {}
    reports: list[FileRecovery] = []
    pending: list[tuple[Path, Salvage]] = []
    for path in files:
        if is_complete(path):
            rec, file_topics = scan_complete(path)
            records.append(rec)
            _merge(topics, file_topics)
            reports.append(FileRecovery(path.name, True, rec.message_count, 0, 0))
            continue
        s = salvage(path)
        # messages whose channel was lost with a corrupt chunk cannot be kept
        s.messages = [m for m in s.messages if m.channel_id in s.channels]
        counts: dict[int, int] = {}
        for m in s.messages:
            counts[m.channel_id] = counts.get(m.channel_id, 0) + 1
        start, dur = _stats(s.messages)
        records.append(FileRecord(path.name, start, dur, len(s.messages)))
        _merge(topics, _topics_from_channels(s.channels, s.schemas, counts))
        reports.append(
            FileRecovery(
                path.name,
                False,
                len(s.messages),
                s.chunks,
                s.total_bytes - s.good_bytes,
                s.stop_reason,
            )
        )
        pending.append((path, s))
    meta = BagMetadata(topics=list(topics.values()), files=records)
    for path, s in pending:
        _rewrite(path, s, meta, keep_original)
    write_metadata(bag_dir, meta)
    return RecoveryReport(bag_dir, reports, meta)
