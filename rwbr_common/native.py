"""C sources built with gcc into a shared library, cached by a hash of the sources and flags, and
loaded with ctypes: the board's firmware (``rwbr_hw.firmware``), the learner's replay kernel
(``rwbr_learner.rs_tsmc.replay_native``) and the plant's RK4 (``rwbr_sim.rk4_native``).
Parallel builders never load a half-written file (the library is written under a temporary name
and renamed). Tests: tests/core/test_replay_kernel.py, tests/core/test_rk4_kernel.py,
tests/core/test_hw_firmware.py."""

from __future__ import annotations

import ctypes as ct
import hashlib
import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path

#: the kernels' flags: C99, warnings as errors, and no fused multiply-add, so that a kernel's
#: arithmetic rounds as its Python or numpy reference does
KERNEL_CFLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off", "-fPIC")


def cache_dir(kind: str) -> Path:
    """``$XDG_CACHE_HOME/rwbr/<kind>`` (``~/.cache`` without it)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "rwbr" / kind


def source_hash(files: Sequence[Path], root: Path, flags: Sequence[str]) -> str:
    """16 hex digits of the files' names (relative to ``root``), contents and the flags."""
    h = hashlib.sha256()
    for p in sorted(files):
        h.update(str(p.relative_to(root)).encode())
        h.update(p.read_bytes())
    h.update(" ".join(flags).encode())
    return h.hexdigest()[:16]


def build_shared(
    sources: Sequence[Path],
    flags: Sequence[str],
    lib: Path,
    include: Path | None = None,
    rebuild: bool = False,
) -> Path:
    """Compile ``sources`` with gcc into the shared library ``lib`` (kept if it exists, unless
    ``rebuild``); FileNotFoundError without gcc, RuntimeError with gcc's message if it fails."""
    if lib.exists() and not rebuild:
        return lib
    if shutil.which("gcc") is None:
        raise FileNotFoundError(f"gcc is needed to build {lib.name}")
    lib.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile(dir=lib.parent, suffix=".so", delete=False) as tmp:
        tmp_path = Path(tmp.name)
    cmd = ["gcc", *flags, "-shared", "-o", str(tmp_path)]
    if include is not None:
        cmd.append(f"-I{include}")
    cmd += [str(s) for s in sources] + ["-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        tmp_path.unlink(missing_ok=True)
        raise RuntimeError(f"gcc failed:\n{res.stderr}")
    os.replace(tmp_path, lib)  # atomic: parallel builders never load a half-written file
    return lib


def load_kernel(source: Path, kind: str, switch: str) -> ct.CDLL | None:
    """The kernel built from the one C file ``source`` (into ``cache_dir(kind)``, once per
    source hash) and loaded; None if the environment variable ``switch`` is ``0``, without gcc,
    or if it does not build or load (its Python loop runs then)."""
    if os.environ.get(switch, "1") == "0":
        return None
    digest = source_hash([source], source.parent, KERNEL_CFLAGS)
    lib = cache_dir(kind) / f"librwbr_{kind}-{digest}.so"
    try:
        return ct.CDLL(str(build_shared([source], KERNEL_CFLAGS, lib)))
    except (FileNotFoundError, RuntimeError, OSError):
        return None
