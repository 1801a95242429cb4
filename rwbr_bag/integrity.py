"""Check an MCAP file record by record and keep what is good (``rwbr bag info`` and ``recover``).

What is checked, per the MCAP specification:

- each Chunk's ``uncompressed_crc``: CRC-32 of the chunk's records after decompression (zstd,
  lz4 or none); 0 means the writer computed none (counted as unchecked);
- DataEnd's ``data_section_crc``: CRC-32 of every byte from the start of the file up to the
  DataEnd record (0 = none; this writer computes it, see :mod:`rwbr_bag.writer`);
- Footer's ``summary_crc``: CRC-32 of the summary section and the footer up to that field; a
  summary that fails it is not used;
- that the file was finished (footer and closing magic) and ends where its last record ends.

Records are parsed by the mcap library itself (``mcap.records.*.read`` on a
``mcap.data_stream.ReadDataStream``; ``mcap.stream_reader.breakup_chunk`` decompresses a chunk
and checks its CRC). What the library does not do is go on after damage: its ``StreamReader``
stops at the first bad record. So the walk over the records (opcode, 8-byte length) is done
here: a bad chunk is dropped, counted and described, and the walk continues after it. When a
record header itself is damaged (unknown opcode, a length that does not fit), the chunk index of
an intact summary gives the chunk's extent; without one, the walk resyncs at the next offset
that holds a self-consistent record: a Chunk whose length field equals the sum of its inner
lengths with a known compression, a DataEnd followed by a summary record or the footer, or the
footer itself.
"""

from __future__ import annotations

import re
import struct
import zlib
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, ChunkIndex, Footer, Header, Message, MessageIndex, Schema
from mcap.stream_reader import CRCValidationError, breakup_chunk
from mcap.summary import Summary

from rwbr_bag.errors import READ_ERRORS, RECOVER_HINT, BagError, describe

MAGIC = b"\x89MCAP0\r\n"
RECORD_HEADER = 9  # opcode (1) + length (8)
FOOTER_RECORD = RECORD_HEADER + 20  # summary_start (8), summary_offset_start (8), summary_crc (4)
CHUNK_FIXED = 40  # Chunk fields besides the compression string and the data bytes
COMPRESSIONS = (b"", b"zstd", b"lz4")
MAX_UNCOMPRESSED = 1 << 32  # a larger uncompressed_size is taken for damage
_OPCODES = {int(o) for o in Opcode}
_SUMMARY_OPCODES = {
    Opcode.SCHEMA,
    Opcode.CHANNEL,
    Opcode.CHUNK_INDEX,
    Opcode.ATTACHMENT_INDEX,
    Opcode.METADATA_INDEX,
    Opcode.STATISTICS,
    Opcode.SUMMARY_OFFSET,
    Opcode.FOOTER,
}
_RESYNC = re.compile(b"[\x06\x0f\x02]")  # Chunk, DataEnd, Footer


@dataclass
class BadChunk:
    """A chunk that was dropped, and what is known of it."""

    index: int  # position among the file's chunks (from the summary when it is intact)
    offset: int  # byte offset of the chunk record
    length: int  # bytes dropped with it
    reason: str
    start_ns: int | None = None  # log time range of its messages
    end_ns: int | None = None
    topics: list[str] = field(default_factory=list)
    messages: int | None = None  # from its message indexes; None if unknown
    channel_ids: set[int] = field(default_factory=set, repr=False)

    def describe(self) -> str:
        """One line: index, offset, reason, time range, message count, topics."""
        parts = [f"chunk {self.index} at offset {self.offset} ({self.length} B): {self.reason}"]
        if self.start_ns is not None and self.end_ns is not None:
            parts.append(f"log time {self.start_ns * 1e-9:.6f} to {self.end_ns * 1e-9:.6f} s")
        if self.messages is not None:
            parts.append(f"{self.messages} messages")
        if self.topics:
            parts.append("on " + ", ".join(self.topics))
        return "; ".join(parts)


@dataclass
class ChannelStats:
    """Messages kept on one channel: count and first/last log time."""

    count: int = 0
    first: int | None = None
    last: int | None = None

    def add(self, log_time: int) -> None:
        self.merge(ChannelStats(1, log_time, log_time))

    def merge(self, other: ChannelStats) -> None:
        self.count += other.count
        if other.first is not None:
            self.first = other.first if self.first is None else min(self.first, other.first)
        if other.last is not None:
            self.last = other.last if self.last is None else max(self.last, other.last)


@dataclass
class FileScan:
    """What a scan found in one MCAP file and what of it can be kept."""

    path: Path
    size: int
    profile: str = ""
    library: str = ""
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    stats: dict[int, ChannelStats] = field(default_factory=dict)  # kept messages per channel
    messages: list[Message] = field(default_factory=list)  # kept, in file order (if asked)
    chunks: int = 0  # chunk records found, good and bad
    unchecked_chunks: int = 0  # good chunks without a CRC to check
    bad_chunks: list[BadChunk] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)  # damage outside chunks
    finished: bool = False  # footer and closing magic present
    dropped_bytes: int = 0  # in bad chunks, unreadable stretches and a truncated tail

    @property
    def intact(self) -> bool:
        """Finished, every CRC good, nothing dropped."""
        return self.finished and not self.bad_chunks and not self.problems

    @property
    def message_count(self) -> int:
        return sum(s.count for s in self.stats.values())

    @property
    def start_ns(self) -> int:
        """First log time kept (0 if none)."""
        return min((s.first for s in self.stats.values() if s.first is not None), default=0)

    @property
    def end_ns(self) -> int:
        """Last log time kept (0 if none)."""
        return max((s.last for s in self.stats.values() if s.last is not None), default=0)

    def damage(self) -> list[str]:
        """One line per problem, then per bad chunk."""
        return self.problems + [b.describe() for b in self.bad_chunks]


def _stream(data: bytes | memoryview) -> ReadDataStream:
    return ReadDataStream(BytesIO(data))


def _u64(data: bytes, pos: int) -> int:
    return struct.unpack_from("<Q", data, pos)[0]


def _chunk_end(data: bytes, pos: int, limit: int) -> int | None:
    """End of a self-consistent Chunk record at ``pos``, or None."""
    body = pos + RECORD_HEADER
    if body + CHUNK_FIXED > limit:
        return None
    length = _u64(data, pos + 1)
    start, end, usize, _crc, clen = struct.unpack_from("<QQQII", data, body)
    if clen > 8 or body + 32 + clen + 8 > limit:
        return None
    if bytes(data[body + 32 : body + 32 + clen]) not in COMPRESSIONS:
        return None
    dlen = _u64(data, body + 32 + clen)
    stop = body + length
    if length != CHUNK_FIXED + clen + dlen or stop > limit:
        return None
    if start > end or usize > MAX_UNCOMPRESSED:
        return None
    return stop


def _lengths_agree(data: bytes, pos: int, end: int) -> bool:
    """False for a Message Index whose record length disagrees with its entries' length (a
    damaged length would otherwise make the walk jump over good chunks)."""
    if data[pos] != Opcode.MESSAGE_INDEX:
        return True
    length = end - pos - RECORD_HEADER
    return length >= 6 and length == 6 + struct.unpack_from("<I", data, pos + 11)[0]


def read_mcap_bytes(path: Path) -> bytes:
    """The bytes of ``path``; :class:`BagError` unless it starts like an MCAP file."""
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise BagError(f"{path}: no such file or directory") from None
    except IsADirectoryError:
        raise BagError(f"{path}: is a directory, not an .mcap file") from None
    except OSError as exc:
        raise BagError(f"{path}: cannot read: {exc.strerror}") from None
    if not data:
        raise BagError(f"{path}: empty file (0 bytes), not an MCAP file")
    if data[: len(MAGIC)] != MAGIC:
        raise BagError(f"{path}: not an MCAP file (no MCAP magic at the start)")
    return data


class _Scan:
    def __init__(self, path: Path, data: bytes, keep_messages: bool) -> None:
        self.data = data
        self.keep_messages = keep_messages
        self.out = FileScan(path, len(data))
        self.limit = len(data)  # end of the data section
        self.index_of: dict[int, tuple[int, ChunkIndex]] = {}
        self.visited: set[int] = set()
        self.kept: list[tuple[int, list[Message]]] = []
        self.last_bad: BadChunk | None = None

    # --- summary ------------------------------------------------------------------------------

    def summary(self) -> Summary | None:
        data, out = self.data, self.out
        fpos = len(data) - len(MAGIC) - FOOTER_RECORD
        if (
            fpos < len(MAGIC)
            or data[-len(MAGIC) :] != MAGIC
            or data[fpos] != Opcode.FOOTER
            or _u64(data, fpos + 1) != FOOTER_RECORD - RECORD_HEADER
        ):
            return None
        footer = Footer.read(_stream(data[fpos + RECORD_HEADER : fpos + FOOTER_RECORD]))
        out.finished = True
        self.limit = fpos
        start = footer.summary_start
        if start == 0:
            return None
        if not len(MAGIC) <= start <= fpos:
            out.problems.append(f"footer points outside the file (summary at {start})")
            return None
        crc = zlib.crc32(memoryview(data)[start : fpos + FOOTER_RECORD - 4])
        if footer.summary_crc and crc != footer.summary_crc:
            out.problems.append(
                f"summary CRC mismatch (stored {footer.summary_crc:#010x}, computed {crc:#010x}):"
                " summary not used"
            )
            return None
        try:
            summary = make_reader(BytesIO(data)).get_summary()
        except READ_ERRORS as exc:
            out.problems.append(f"damaged summary: {describe(exc)}")
            return None
        self.limit = start
        return summary

    # --- chunks -------------------------------------------------------------------------------

    def chunk_index(self, pos: int) -> int:
        known = self.index_of.get(pos)
        return known[0] if known else self.out.chunks

    def bad(self, pos: int, end: int, reason: str, chunk: Chunk | None = None) -> BadChunk:
        b = BadChunk(self.chunk_index(pos), pos, end - pos, reason)
        self.visited.add(pos)
        self.out.chunks += 1
        self.out.dropped_bytes += end - pos
        known = self.index_of.get(pos)
        if known:  # an intact summary knows what the chunk held
            ci = known[1]
            b.start_ns, b.end_ns = ci.message_start_time, ci.message_end_time
            b.channel_ids = set(ci.message_index_offsets)
            b.messages = self.index_messages(ci)
        elif chunk is not None:
            b.start_ns, b.end_ns = chunk.message_start_time, chunk.message_end_time
        self.out.bad_chunks.append(b)
        return b

    def index_messages(self, ci: ChunkIndex) -> int | None:
        n = 0
        try:
            for offset in ci.message_index_offsets.values():
                if self.data[offset] != Opcode.MESSAGE_INDEX:
                    return None
                end = offset + RECORD_HEADER + _u64(self.data, offset + 1)
                n += len(
                    MessageIndex.read(_stream(self.data[offset + RECORD_HEADER : end])).records
                )
        except (*READ_ERRORS, IndexError):
            return None
        return n

    def chunk(self, pos: int, end: int) -> BadChunk | None:
        """Read the chunk record ``data[pos:end]``: keep its records, or describe why not."""
        chunk = None
        try:
            chunk = Chunk.read(_stream(self.data[pos + RECORD_HEADER : end]))
            records = breakup_chunk(chunk, validate_crc=True)
        except CRCValidationError as exc:
            return self.bad(
                pos,
                end,
                f"CRC mismatch (stored {exc.expected:#010x}, computed {exc.actual:#010x})",
                chunk,
            )
        except (*READ_ERRORS, MemoryError) as exc:
            return self.bad(pos, end, f"cannot decompress or parse: {describe(exc)}", chunk)
        self.visited.add(pos)
        self.out.chunks += 1
        if chunk.uncompressed_crc == 0:
            self.out.unchecked_chunks += 1
        self.keep(pos, records)
        return None

    def keep(self, pos: int, records: list) -> None:
        messages = []
        for r in records:
            if isinstance(r, Schema):
                self.out.schemas.setdefault(r.id, r)
            elif isinstance(r, Channel):
                self.out.channels.setdefault(r.id, r)
            elif isinstance(r, Message):
                messages.append(r)
        self.kept.append((pos, messages))

    # --- the walk -----------------------------------------------------------------------------

    def plausible(self, p: int, limit: int) -> bool:
        data = self.data
        if data[p] == Opcode.CHUNK:
            return _chunk_end(data, p, limit) is not None
        if data[p] == Opcode.DATA_END:
            nxt = p + RECORD_HEADER + 4
            return (
                nxt <= len(data)
                and _u64(data, p + 1) == 4
                and (nxt == len(data) or data[nxt] in _SUMMARY_OPCODES)
            )
        return p == len(data) - len(MAGIC) - FOOTER_RECORD and data[-len(MAGIC) :] == MAGIC

    def resync(self, start: int, limit: int) -> int | None:
        """The next offset at or after ``start`` holding a self-consistent record."""
        known = min((o for o in self.index_of if o >= start), default=None)
        for m in _RESYNC.finditer(self.data, start, limit):
            p = m.start()
            if known is not None and p >= known:
                return known
            if p + RECORD_HEADER <= limit and self.plausible(p, limit):
                return p
        return known

    def skip(self, pos: int, what: str) -> int | None:
        """Go past damage at ``pos``; None if nothing readable follows."""
        nxt = self.resync(pos + 1, self.limit)
        if nxt is None:
            self.out.problems.append(
                f"{what} at offset {pos}: the last {self.limit - pos} B cannot be read"
            )
            self.out.dropped_bytes += self.limit - pos
            return None
        if self.data[pos] == Opcode.CHUNK or pos in self.index_of:
            self.bad(pos, nxt, f"{what} (resynced at offset {nxt})")
        else:
            self.out.problems.append(f"{what} at offset {pos}: {nxt - pos} B skipped")
            self.out.dropped_bytes += nxt - pos
        return nxt

    def walk(self) -> None:
        """Walk the data section record by record, from the header to DataEnd (or the end)."""
        pos: int | None = len(MAGIC)
        self.last_bad = None  # the message indexes right after a bad chunk belong to it
        while pos is not None and pos < self.limit:
            if pos + RECORD_HEADER > self.limit:
                self.out.problems.append(f"file ends inside a record header at offset {pos}")
                self.out.dropped_bytes += self.limit - pos
                return
            if self.data[pos] == Opcode.CHUNK or pos in self.index_of:
                pos = self.at_chunk(pos)
            else:
                pos = self.at_record(pos)

    def at_chunk(self, pos: int) -> int | None:
        """Read the chunk at ``pos``, or get past it; the next offset (None: stop)."""
        data, out = self.data, self.out
        stop = _chunk_end(data, pos, self.limit) if data[pos] == Opcode.CHUNK else None
        if stop is not None:
            self.last_bad = self.chunk(pos, stop)
            return stop
        known = self.index_of.get(pos)
        if known and pos + known[1].chunk_length <= self.limit:  # the summary knows its extent
            self.last_bad = self.bad(pos, pos + known[1].chunk_length, "damaged chunk header")
            return pos + known[1].chunk_length
        end = pos + RECORD_HEADER + _u64(data, pos + 1)
        if end > self.limit and self.resync(pos + 1, self.limit) is None:
            out.problems.append(
                f"file ends inside chunk {self.chunk_index(pos)} at offset {pos}: "
                f"{self.limit - pos} B dropped"
            )
            out.dropped_bytes += self.limit - pos
            return None
        nxt = self.skip(pos, "damaged chunk header")
        self.last_bad = out.bad_chunks[-1] if nxt is not None else None
        return nxt

    def at_record(self, pos: int) -> int | None:
        """Read the (non-chunk) record at ``pos``; the next offset (None: end of data)."""
        data, out = self.data, self.out
        opcode, length = data[pos], _u64(data, pos + 1)
        end = pos + RECORD_HEADER + length
        if opcode not in _OPCODES or end > self.limit or not _lengths_agree(data, pos, end):
            self.last_bad = None
            return self.skip(pos, f"unreadable record (opcode {opcode:#04x})")
        body = _stream(data[pos + RECORD_HEADER : end])
        try:
            if opcode == Opcode.MESSAGE_INDEX:
                bad = self.last_bad
                if bad is not None:  # the index of a dropped chunk tells what it held
                    mi = MessageIndex.read(body)
                    bad.channel_ids.add(mi.channel_id)
                    if bad.offset not in self.index_of:
                        bad.messages = (bad.messages or 0) + len(mi.records)
                return end
            self.last_bad = None
            if opcode == Opcode.HEADER:
                h = Header.read(body)
                out.profile, out.library = h.profile, h.library
            elif opcode in (Opcode.SCHEMA, Opcode.CHANNEL):
                self.keep(pos, [(Schema if opcode == Opcode.SCHEMA else Channel).read(body)])
            elif opcode == Opcode.MESSAGE:
                self.keep(pos, [Message.read(body, length)])
            elif opcode == Opcode.DATA_END:
                stored = struct.unpack_from("<I", data, pos + RECORD_HEADER)[0]
                crc = zlib.crc32(memoryview(data)[:pos])
                if stored and crc != stored and not out.bad_chunks and not out.problems:
                    out.problems.append(
                        f"data section CRC mismatch (stored {stored:#010x}, computed "
                        f"{crc:#010x}): damage outside the chunks (message indexes?)"
                    )
                return None
            elif opcode == Opcode.FOOTER:
                return None
        except READ_ERRORS as exc:
            out.problems.append(
                f"damaged {Opcode(opcode).name} record at offset {pos}: {describe(exc)}"
            )
        return end

    def run(self) -> FileScan:
        out = self.out
        summary = self.summary()
        if summary is not None:
            out.schemas.update(summary.schemas)
            out.channels.update(summary.channels)
            self.index_of = {
                ci.chunk_start_offset: (i, ci) for i, ci in enumerate(summary.chunk_indexes)
            }
        self.walk()
        for offset, (_i, ci) in sorted(self.index_of.items()):  # chunks the walk skipped over
            if offset not in self.visited and offset + ci.chunk_length <= self.limit:
                stop = _chunk_end(self.data, offset, self.limit)
                if stop == offset + ci.chunk_length:
                    self.chunk(offset, stop)
        if not out.finished:
            out.problems.insert(
                0, "incomplete: no footer (the writer did not finish; recorder killed?)"
            )
        out.bad_chunks.sort(key=lambda b: b.offset)
        orphans = 0
        for _pos, messages in sorted(self.kept, key=lambda k: k[0]):
            for m in messages:
                if m.channel_id not in out.channels:
                    orphans += 1
                    continue
                out.stats.setdefault(m.channel_id, ChannelStats()).add(m.log_time)
                if self.keep_messages:
                    out.messages.append(m)
        if orphans:
            out.problems.append(f"{orphans} messages dropped: their channel definition was lost")
        for b in out.bad_chunks:
            b.topics = sorted({out.channels[c].topic for c in b.channel_ids if c in out.channels})
        return out


def scan_file(path: str | Path, keep_messages: bool = False) -> FileScan:
    """Check ``path`` (see the module docstring); keep its good messages if asked.

    :class:`BagError` if the file is missing, empty or not MCAP at all; any other damage is
    reported in the result.
    """
    path = Path(path)
    return _Scan(path, read_mcap_bytes(path), keep_messages).run()


def damage_error(
    path: str | Path, scan: FileScan | None = None, cause: BaseException | None = None
) -> BagError:
    """A one-line :class:`BagError` listing (the first few of) the damage found in ``path``;
    ``cause`` is the library error that made a reader give up, named if the scan finds nothing."""
    scan = scan or scan_file(path)
    items = scan.damage()
    more = f" and {len(items) - 3} more" if len(items) > 3 else ""
    what = "; ".join(items[:3]) or "cannot be read" + (f": {describe(cause)}" if cause else "")
    return BagError(f"{scan.path}: {what}{more}; {RECOVER_HINT}")


def require_intact(files: list[Path]) -> None:
    """:class:`BagError` for the first of ``files`` that is not intact."""
    for path in files:
        scan = scan_file(path)
        if not scan.intact:
            raise damage_error(path, scan)
