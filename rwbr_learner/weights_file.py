"""The learner's weights file (``weights_file`` of ``learner``): checked at start, loaded,
saved atomically. JSON ``{"mode": MODE, "state": Learner.state_dict()}``.

At start a weights file that exists must be a weights file (else the node refuses to start,
rather than overwrite it at shutdown); one that does not exist yet must be writable where it
is, so the weights are not lost at shutdown by a typo in the path.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from rwbr_common.paths import check_output_path, write_atomically


def read_weights(path: Path) -> dict[str, Any] | None:
    """The weights document at ``path``, or None if there is none yet (then ``path`` is
    checked writable). ValueError (one line) for anything that is not a weights file."""
    if not path.exists():
        check_output_path(path, "weights_file")
        return None
    if not path.is_file():
        raise ValueError(f"weights_file {path} is not a file")
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"weights_file {path} is not a weights file: {exc}") from None
    if not (
        isinstance(data, dict)
        and isinstance(data.get("mode"), str)
        and isinstance(data.get("state"), dict)
    ):
        raise ValueError(f"weights_file {path} is not a weights file (needs 'mode' and 'state')")
    return data


def write_weights(path: Path, mode: str, state: dict[str, Any]) -> None:
    """Save the weights of a learner of ``mode`` atomically."""
    write_atomically(path, json.dumps({"mode": mode, "state": state}))
