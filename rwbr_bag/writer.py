"""rosbag2-compatible MCAP bag writer on top of :class:`mcap.writer.Writer`.

A bag is a directory holding ``<dir-name>_<i>.mcap`` files and ``metadata.yaml``, as rosbag2's
MCAP storage writes it: profile ``ros2``, one ``ros2msg`` schema per type with its dependencies
expanded, ``cdr`` channels with ``offered_qos_profiles`` and ``topic_type_hash`` metadata, zstd
chunk compression, a ``rosbag2`` metadata record (``serialized_metadata``) before the summary.
Every chunk carries the CRC-32 of its uncompressed records, the DataEnd record the CRC-32 of the
data section and the footer that of the summary, so that :mod:`rwbr_bag.integrity` can tell
damaged bytes anywhere in the file.

Crash safety: chunks are small (``chunk_size``) and the open chunk is also closed and flushed to
the OS every ``flush_period_s``, so a hard kill loses at most the last chunk or period; the
complete chunks already written are kept by :mod:`rwbr_bag.recover`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from mcap.writer import CompressionType, Writer

from rwbr_bag.metadata import BagMetadata, FileRecord, TopicRecord, qos_yaml, write_metadata
from rwbr_bag.schema import type_schema

PROFILE = "ros2"
LIBRARY = "rwbr_bag (mcap python writer)"
DEFAULT_CHUNK_SIZE = 256 * 1024
DEFAULT_FLUSH_PERIOD_S = 1.0


COMPRESSION = {
    "zstd": CompressionType.ZSTD,
    "lz4": CompressionType.LZ4,
    "none": CompressionType.NONE,
}


def mcap_writer(
    stream: IO[bytes], chunk_size: int = DEFAULT_CHUNK_SIZE, compression: str = "zstd"
) -> Writer:
    """An mcap Writer with chunk, data-section and summary CRCs (the bag files' settings)."""
    return Writer(
        stream,
        chunk_size=chunk_size,
        compression=COMPRESSION[compression],
        enable_crcs=True,
        enable_data_crcs=True,
    )


def mcap_file_name(bag_dir: Path, index: int) -> str:
    """rosbag2's file name for the ``index``-th file of a bag."""
    return f"{bag_dir.name}_{index}.mcap"


@dataclass
class _OpenFile:
    """The storage file being written and what it holds so far."""

    path: Path
    stream: IO[bytes]
    writer: Writer
    channel_ids: dict[str, int] = field(default_factory=dict)
    schema_ids: dict[str, int] = field(default_factory=dict)
    message_count: int = 0
    start_ns: int | None = None
    end_ns: int | None = None
    opened_mono: float = 0.0

    def record(self, rel: str) -> FileRecord:
        start = self.start_ns or 0
        return FileRecord(rel, start, (self.end_ns or start) - start, self.message_count)


class BagWriter:
    """Write serialized messages into a rosbag2-style MCAP bag directory.

    ``max_file_bytes`` / ``max_file_duration_s`` (0 = no limit) split the bag into several files;
    the size check uses the bytes already written, so a file ends up at most one chunk over.
    """

    def __init__(
        self,
        bag_dir: str | Path,
        *,
        max_file_bytes: int = 0,
        max_file_duration_s: float = 0.0,
        chunk_size: int = DEFAULT_CHUNK_SIZE,
        flush_period_s: float = DEFAULT_FLUSH_PERIOD_S,
        compression: str = "zstd",
        custom_data: dict[str, str] | None = None,
    ) -> None:
        self.bag_dir = Path(bag_dir)
        if self.bag_dir.exists() and any(self.bag_dir.iterdir()):
            raise FileExistsError(f"bag directory {self.bag_dir} exists and is not empty")
        self.bag_dir.mkdir(parents=True, exist_ok=True)
        self.max_file_bytes = int(max_file_bytes)
        self.max_file_duration_ns = int(max_file_duration_s * 1e9)
        self.chunk_size = int(chunk_size)
        self.flush_period_s = float(flush_period_s)
        if compression not in COMPRESSION:
            raise ValueError(f"compression must be one of {sorted(COMPRESSION)}: {compression!r}")
        self.compression = compression
        self._topics: dict[str, TopicRecord] = {}
        self._files: list[FileRecord] = []
        self._custom_data = custom_data
        self._file: _OpenFile | None = None
        self._last_flush = time.monotonic()
        self.bytes_written = 0  # payload bytes of all messages written
        self.closed = False
        self._open_next()

    # --- topics -------------------------------------------------------------------------------

    def add_topic(
        self, name: str, type_name: str, offered_qos_profiles: list[dict[str, Any]]
    ) -> None:
        """Declare a topic (once); it is listed in the metadata even if no message arrives."""
        if name in self._topics:
            return
        schema = type_schema(type_name)
        self._topics[name] = TopicRecord(
            name=name,
            type=schema.name,
            offered_qos_profiles=list(offered_qos_profiles),
            type_description_hash=schema.type_hash,
        )
        assert self._file is not None
        self._register(self._file, name)

    def _register(self, f: _OpenFile, topic: str) -> int:
        rec = self._topics[topic]
        if rec.type not in f.schema_ids:
            s = type_schema(rec.type)
            f.schema_ids[rec.type] = f.writer.register_schema(
                s.name, s.encoding, s.text.encode("utf-8")
            )
        cid = f.writer.register_channel(
            topic,
            "cdr",
            f.schema_ids[rec.type],
            metadata={
                "offered_qos_profiles": qos_yaml(rec.offered_qos_profiles),
                "topic_type_hash": rec.type_description_hash,
            },
        )
        f.channel_ids[topic] = cid
        return cid

    @property
    def topics(self) -> list[TopicRecord]:
        """The declared topics with the counts written so far."""
        return list(self._topics.values())

    @property
    def message_count(self) -> int:
        """Messages written so far, all files."""
        return sum(t.message_count for t in self._topics.values())

    @property
    def current_path(self) -> Path | None:
        """The file being written."""
        return self._file.path if self._file else None

    # --- writing ------------------------------------------------------------------------------

    def write(
        self,
        topic: str,
        data: bytes,
        log_time_ns: int,
        publish_time_ns: int | None = None,
        sequence: int = 0,
    ) -> None:
        """Append one serialized message; ``topic`` must have been added."""
        f = self._file
        if f is None:
            raise RuntimeError("bag writer is closed")
        if self._needs_split(f, log_time_ns):
            self.split()
            f = self._file
            assert f is not None
        cid = f.channel_ids[topic]
        f.writer.add_message(
            cid,
            log_time_ns,
            data,
            log_time_ns if publish_time_ns is None else publish_time_ns,
            sequence & 0xFFFFFFFF,
        )
        f.message_count += 1
        f.start_ns = log_time_ns if f.start_ns is None else min(f.start_ns, log_time_ns)
        f.end_ns = log_time_ns if f.end_ns is None else max(f.end_ns, log_time_ns)
        self._topics[topic].message_count += 1
        self.bytes_written += len(data)
        self.flush_if_due()

    def _needs_split(self, f: _OpenFile, log_time_ns: int) -> bool:
        if not f.message_count:
            return False
        if self.max_file_bytes and f.stream.tell() >= self.max_file_bytes:
            return True
        return bool(
            self.max_file_duration_ns
            and f.start_ns is not None
            and log_time_ns - f.start_ns >= self.max_file_duration_ns
        )

    def flush_if_due(self, now_mono: float | None = None) -> bool:
        """Close the open chunk and flush to the OS if ``flush_period_s`` has passed."""
        now = time.monotonic() if now_mono is None else now_mono
        if self.flush_period_s > 0 and now - self._last_flush >= self.flush_period_s:
            self.flush()
            return True
        return False

    def flush(self) -> None:
        """Close the open chunk (if it holds messages) and flush the file to the OS."""
        if self._file is not None:
            self._file.writer.flush()
        self._last_flush = time.monotonic()

    # --- files --------------------------------------------------------------------------------

    def _open_next(self) -> None:
        rel = mcap_file_name(self.bag_dir, len(self._files))
        path = self.bag_dir / rel
        stream = open(path, "wb")  # noqa: SIM115 - closed in _close_current
        writer = mcap_writer(stream, self.chunk_size, self.compression)
        writer.start(profile=PROFILE, library=LIBRARY)
        self._file = _OpenFile(path, stream, writer, opened_mono=time.monotonic())
        for topic in self._topics:
            self._register(self._file, topic)
        self._file.writer.flush()  # header on disk at once: a killed bag is recognisable

    def _close_current(self) -> None:
        f = self._file
        if f is None:
            return
        self._files.append(f.record(f.path.name))
        self._file = None
        meta = self.metadata()
        f.writer.add_metadata("rosbag2", {"serialized_metadata": meta.to_yaml()})
        f.writer.finish()
        f.stream.close()
        write_metadata(self.bag_dir, meta)

    def split(self) -> None:
        """Finish the current file and continue in a new one."""
        self._close_current()
        self._open_next()

    def metadata(self) -> BagMetadata:
        """The bag metadata for the files closed so far (plus the open one, if any)."""
        files = list(self._files)
        if self._file is not None and self._file.message_count:
            files.append(self._file.record(self._file.path.name))
        return BagMetadata(
            topics=[TopicRecord(**vars(t)) for t in self._topics.values()],
            files=files,
            custom_data=self._custom_data,
        )

    def close(self) -> BagMetadata:
        """Finish the last file and write ``metadata.yaml``; returns the final metadata."""
        if not self.closed:
            self._close_current()
            self.closed = True
        return self.metadata()

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
