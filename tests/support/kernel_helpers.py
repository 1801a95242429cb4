"""Shared checks of the C kernels (rwbr_common.native): whether a kernel's switch works."""

from __future__ import annotations

import subprocess
import sys


def library_is_off_with(module: str, switch: str) -> bool:
    """True if ``module.library()`` is None in a fresh interpreter with ``switch=0``."""
    code = f"from {module} import library; print(library() is None)"
    out = subprocess.run(
        [sys.executable, "-c", code],
        env={switch: "0", "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        check=True,
    )
    return out.stdout.strip() == "True"
