"""Regenerate the code of the rwbr MAVLink dialect with pymavlink's mavgen (pinned 2.4.50).

    python -m rwbr_hw.mavlink.generate            # writes the two outputs below
    python -m rwbr_hw.mavlink.generate --out DIR  # writes them under DIR (the currency test)

Outputs: ``rwbr_hw/mavlink/rwbr_dialect.py`` (Python 3) and ``firmware/mavlink/`` (C headers:
``rwbr/mavlink.h`` plus the fixed protocol headers). ``rwbr.xml`` includes ``minimal.xml``, which
mavgen finds only beside it: the copy in this folder is pymavlink's own (a test checks that).
The C headers carry a ``MAVLINK_BUILD_DATE``, the only line that changes between runs.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
PY_OUT = Path("rwbr_hw/mavlink/rwbr_dialect.py")
C_OUT = Path("firmware/mavlink")


def generate(root: Path) -> tuple[Path, Path]:
    """Generate both outputs under ``root`` (the repository layout); returns their paths."""
    py_out, c_out = root / PY_OUT, root / C_OUT
    with tempfile.TemporaryDirectory() as tmp:
        t = Path(tmp)
        for xml in ("rwbr.xml", "minimal.xml"):
            shutil.copy(HERE / xml, t / xml)
        (t / "py").mkdir()
        for lang, out in (("Python3", "py/rwbr.py"), ("C", "c")):
            subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "pymavlink.tools.mavgen",
                    f"--lang={lang}",
                    "--wire-protocol=2.0",
                    f"--output={out}",
                    "rwbr.xml",
                ],
                cwd=t,
                check=True,
                capture_output=True,
            )
        py_out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(t / "py" / "rwbr.py", py_out)
        if c_out.exists():
            shutil.rmtree(c_out)
        shutil.copytree(t / "c", c_out)
    return py_out, c_out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=REPO, help="root to write under (default: repo)")
    args = ap.parse_args(argv)
    for p in generate(args.out):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
