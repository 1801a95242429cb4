"""The one error of the bag readers: :class:`BagError`, a bag that cannot be read as asked.

Every reader of ``rwbr_bag`` (file discovery, the MCAP scan, the streaming reader) raises it for
a missing path, an empty or non-MCAP file, a directory without ``.mcap`` files, a truncated file
or a chunk that fails its CRC, with a one-line message that names the file. It is a
``ValueError``, which the ``rwbr`` command turns into that line on stderr and exit code 2 (one
``except`` in ``rwbr_tools.cli.main``, not one per command).
"""

from __future__ import annotations

import struct
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from mcap.exceptions import McapError

RECOVER_HINT = "`rwbr bag recover` keeps the good chunks"


class BagError(ValueError):
    """A bag, or one file of it, that cannot be read; the message is one line."""

    def __init__(self, message: str) -> None:
        super().__init__(" ".join(message.split()))


def _errors() -> tuple[type[BaseException], ...]:
    """What the mcap library and its decompressors raise on damaged input."""
    out: list[type[BaseException]] = [McapError, ValueError, struct.error, EOFError, OSError]
    try:
        import zstandard

        out.append(zstandard.ZstdError)
    except ImportError:  # pragma: no cover - mcap then cannot read zstd chunks at all
        pass
    out.append(RuntimeError)  # lz4.frame reports corrupt frames as RuntimeError
    return tuple(out)


READ_ERRORS = _errors()


def describe(exc: BaseException) -> str:
    """A short reason for a library error (its message, or its type when it has none)."""
    text = str(exc).strip()
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


@contextmanager
def reading(path: str | Path, what: str = "cannot read") -> Iterator[None]:
    """Turn the library errors raised while reading ``path`` into a :class:`BagError`."""
    try:
        yield
    except BagError:
        raise
    except READ_ERRORS as exc:
        raise BagError(f"{path}: {what}: {describe(exc)}; {RECOVER_HINT}") from exc
