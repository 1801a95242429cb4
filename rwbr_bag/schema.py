"""Message schemas as rosbag2 writes them: ``ros2msg`` text with dependencies, RIHS01 hashes.

Everything is read from the interface files the message wheels install under
``<prefix>/share/<pkg>/msg/<Type>.msg`` (and ``.json`` next to it for the type hash). Prefixes are
taken from ``AMENT_PREFIX_PATH``, ``VIRTUAL_ENV`` and ``sys.prefix``, in that order.
"""

from __future__ import annotations

import functools
import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path

#: rosbag2's separator between a type's text and each dependency's text.
SEPARATOR = "=" * 80

PRIMITIVES = frozenset(
    {
        "bool",
        "byte",
        "char",
        "float32",
        "float64",
        "int8",
        "uint8",
        "int16",
        "uint16",
        "int32",
        "uint32",
        "int64",
        "uint64",
        "string",
        "wstring",
    }
)


class SchemaError(LookupError):
    """An interface file could not be found or parsed."""


@dataclass(frozen=True)
class TypeSchema:
    """What a bag stores about one message type."""

    name: str  # pkg/msg/Type
    encoding: str  # "ros2msg"
    text: str  # the full schema text with dependencies expanded
    type_hash: str  # "RIHS01_<hex>"


def normalize_type(type_name: str, package: str | None = None) -> str:
    """``pkg/Type``, ``pkg/msg/Type`` or (inside ``package``) ``Type`` to ``pkg/msg/Type``."""
    parts = type_name.split("/")
    if len(parts) == 3:
        return type_name
    if len(parts) == 2:
        return f"{parts[0]}/msg/{parts[1]}"
    if len(parts) == 1 and package:
        if type_name == "Header":
            return "std_msgs/msg/Header"
        return f"{package}/msg/{type_name}"
    raise SchemaError(f"cannot resolve message type {type_name!r}")


def share_dirs() -> list[Path]:
    """Candidate ``share`` directories, most specific first, without duplicates."""
    prefixes: list[str] = []
    prefixes += [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    if os.environ.get("VIRTUAL_ENV"):
        prefixes.append(os.environ["VIRTUAL_ENV"])
    prefixes.append(sys.prefix)
    out: list[Path] = []
    for p in prefixes:
        share = Path(p) / "share"
        if share.is_dir() and share not in out:
            out.append(share)
    return out


def interface_file(type_name: str, suffix: str) -> Path:
    """Path of ``<pkg>/msg/<Type><suffix>`` under the first share directory that has it."""
    pkg, kind, name = normalize_type(type_name).split("/")
    for share in share_dirs():
        path = share / pkg / kind / f"{name}{suffix}"
        if path.is_file():
            return path
    raise SchemaError(f"no {name}{suffix} for {type_name} under {[str(s) for s in share_dirs()]}")


@functools.cache
def msg_text(type_name: str) -> str:
    """The type's own ``.msg`` text, verbatim."""
    return interface_file(type_name, ".msg").read_text()


def field_types(type_name: str) -> list[str]:
    """The complex (non-primitive) field types of a ``.msg``, as ``pkg/msg/Type``, in order."""
    pkg = normalize_type(type_name).split("/")[0]
    out: list[str] = []
    for raw in msg_text(type_name).splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        tokens = line.split()
        if len(tokens) < 2:
            raise SchemaError(f"{type_name}: cannot parse line {raw!r}")
        if "=" in tokens[1] or (len(tokens) > 2 and tokens[2].startswith("=")):
            continue  # a constant: always of a primitive type
        base = tokens[0].split("[", 1)[0].split("<=", 1)[0]
        if base in PRIMITIVES:
            continue
        out.append(normalize_type(base, pkg))
    return out


def dependencies(type_name: str) -> list[str]:
    """All types the message depends on, depth-first in field order, each once."""
    seen: list[str] = []

    def visit(t: str) -> None:
        for dep in field_types(t):
            if dep not in seen:
                seen.append(dep)
                visit(dep)

    visit(normalize_type(type_name))
    return seen


@functools.cache
def ros2msg_schema(type_name: str) -> str:
    """rosbag2's ``ros2msg`` schema text: own text, then per dependency a separator block."""
    name = normalize_type(type_name)
    parts = [msg_text(name)]
    for dep in dependencies(name):
        parts.append(f"\n{SEPARATOR}\nMSG: {dep}\n{msg_text(dep)}")
    return "".join(parts)


@functools.cache
def type_hash(type_name: str) -> str:
    """The RIHS01 type hash from the ``.json`` type description next to the ``.msg``."""
    name = normalize_type(type_name)
    data = json.loads(interface_file(name, ".json").read_text())
    for entry in data.get("type_hashes", []):
        if entry.get("type_name") == name:
            return str(entry["hash_string"])
    raise SchemaError(f"no type hash for {name} in its .json")


def type_schema(type_name: str) -> TypeSchema:
    """Everything the bag writer needs about ``type_name``."""
    name = normalize_type(type_name)
    return TypeSchema(name, "ros2msg", ros2msg_schema(name), type_hash(name))
