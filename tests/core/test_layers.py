"""The import direction of the packages (pyproject's [tool.importlinter] contracts), checked by
import-linter on the real import graph: msg_defs <- rwbr_common <- rwbr_sim <- rwbr_control <-
rwbr_learner <- rwbr_bag <- rwbr_tools, and no rclpy in the pure cores."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def test_import_contracts_are_kept():
    exe = Path(sys.executable).parent / "lint-imports"
    proc = subprocess.run(
        [str(exe), "--no-cache"], cwd=REPO, capture_output=True, text=True, timeout=120
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert "2 kept, 0 broken" in out
