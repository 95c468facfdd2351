"""The ``ros2msg`` definition of a message type, as rosbag2 stores it in MCAP schemas.

rosbag2 (``rosbag2_cpp::LocalMessageDefinitionSource``) reads ``<share>/<pkg>/msg/<Type>.msg``
and appends every dependency once, depth first, each package's dependencies in
sorted order, each preceded by a line of 80 ``=`` and ``MSG: pkg/Type`` (the name
as written in the field). The type hash (RIHS01) comes from the ``.json`` type
description installed next to the ``.msg``.
"""

from __future__ import annotations

import json
import os
import re
import sys
from functools import cache
from pathlib import Path

from afti_fcs.core.errors import ConfigError

DELIMITER = "=" * 80
"""Line between two definitions of a ``ros2msg`` schema."""

# The field-type pattern of rosbag2's parse_msg_dependencies (local_message_definition_source.cpp).
_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_PRIMITIVES = frozenset(
    {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32",
     "int64", "uint64", "string"}
)  # fmt: skip


def split_type(type_name: str) -> tuple[str, str, str]:
    """``pkg/msg/Type`` or ``pkg/Type`` -> (pkg, "msg", Type).

    Raises
    ------
    ConfigError
        Not a ROS interface name.
    """
    parts = type_name.split("/")
    if len(parts) == 2:
        return parts[0], "msg", parts[1]
    if len(parts) == 3:
        return parts[0], parts[1], parts[2]
    raise ConfigError(f"expected a ROS type name like 'sensor_msgs/msg/JointState', found '{type_name}'")


def _share_dirs(package: str) -> list[Path]:
    """Where ``package``'s share directory may be: the ament index, then this prefix."""
    dirs = []
    for prefix in filter(None, os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep)):
        dirs.append(Path(prefix) / "share" / package)
    # The PyPI wheels install share/ into the venv without setting AMENT_PREFIX_PATH.
    dirs.append(Path(sys.prefix) / "share" / package)
    return dirs


def interface_file(type_name: str, suffix: str) -> Path:
    """The installed ``.msg`` (or ``.json``) file of ``type_name``.

    Raises
    ------
    ConfigError
        No such file under the ament prefixes or this Python prefix.
    """
    package, namespace, name = split_type(type_name)
    candidates = [d / namespace / f"{name}{suffix}" for d in _share_dirs(package)]
    for path in candidates:
        if path.is_file():
            return path
    raise ConfigError(f"no {suffix} definition of {type_name}; looked in {', '.join(str(p) for p in candidates)}")


def dependencies(text: str, package: str) -> list[str]:
    """Field types of a ``.msg`` text that are messages, sorted (rosbag2's std::set order)."""
    found = set()
    for match in _FIELD_TYPE.finditer(text):
        field_type = match.group(1)
        if field_type in _PRIMITIVES:
            continue
        found.add(field_type if "/" in field_type else f"{package}/{field_type}")
    return sorted(found)


@cache
def message_definition(type_name: str) -> str:
    """Full ``ros2msg`` text of ``type_name`` (e.g. ``sensor_msgs/msg/JointState``).

    Raises
    ------
    ConfigError
        The type or one of its dependencies has no installed ``.msg`` file.
    """
    seen: set[str] = set()

    def append(name: str, depth: int) -> str:
        if depth <= 0:
            raise ConfigError(f"message definition of {type_name} nests too deeply")
        text = interface_file(name, ".msg").read_text(encoding="utf-8")
        result = text
        for dep in dependencies(text, split_type(name)[0]):
            if dep not in seen:
                seen.add(dep)
                result += f"\n{DELIMITER}\nMSG: {dep}\n" + append(dep, depth - 1)
        return result

    return append(type_name, 50)


@cache
def type_hash(type_name: str) -> str:
    """RIHS01 hash of ``type_name`` from its installed type description ('' if none)."""
    try:
        path = interface_file(type_name, ".json")
        data = json.loads(path.read_text(encoding="utf-8"))
    except (ConfigError, OSError, ValueError):
        return ""
    full = "/".join(split_type(type_name))
    for entry in data.get("type_hashes", []):
        if entry.get("type_name") == full:
            return str(entry.get("hash_string", ""))
    return ""
