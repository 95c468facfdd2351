"""Finding and reading the YAML data files under ``config/``.

Every reader goes through :func:`load_yaml` and the ``get_*`` helpers so a
malformed or incomplete file always fails with one line naming the file and
the key, never with a ``KeyError`` traceback.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from afti_fcs.core.errors import ConfigError

CONFIG_ENV = "AFTI_FCS_CONFIG"


def config_dir() -> Path:
    """Return the directory holding ``aircraft/``, ``cases/`` and params files.

    Looked up, in order: ``$AFTI_FCS_CONFIG``; ``config/`` beside the package
    (a source checkout or editable install); ``share/afti_fcs/config`` under the
    Python prefix or a colcon install prefix (where ``setup.py`` installs it).
    """
    env = os.environ.get(CONFIG_ENV)
    if env:
        path = Path(env)
        if not (path / "aircraft").is_dir():
            raise ConfigError(f"{CONFIG_ENV}={env} has no aircraft/ directory")
        return path
    here = Path(__file__).resolve()
    candidates = [here.parents[2] / "config"]
    prefixes = [sys.prefix, *os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep)]
    candidates += [Path(p) / "share" / "afti_fcs" / "config" for p in prefixes if p]
    # A colcon install: <prefix>/lib/python3.X/site-packages/afti_fcs/core/data_files.py
    if len(here.parents) > 5:
        candidates.append(here.parents[5] / "share" / "afti_fcs" / "config")
    for path in candidates:
        if (path / "aircraft").is_dir():
            return path
    raise ConfigError(
        "cannot find the afti_fcs config directory; looked in "
        + ", ".join(str(p) for p in candidates)
        + f" (set {CONFIG_ENV})"
    )


def load_yaml(path: Path) -> dict[str, Any]:
    """Read a YAML file whose top level must be a mapping."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark is not None else ""
        raise ConfigError(f"{path}:{where} is not valid YAML") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level, found {type(data).__name__}")
    return data


def get_section(data: Mapping[str, Any], key: str, where: str) -> Mapping[str, Any]:
    """Return ``data[key]``, which must be a mapping."""
    if key not in data:
        raise ConfigError(f"{where}: missing key '{key}'")
    value = data[key]
    if not isinstance(value, Mapping):
        raise ConfigError(f"{where}: '{key}' must be a mapping, found {type(value).__name__}")
    return value


def get_float(data: Mapping[str, Any], key: str, where: str, *, positive: bool = False) -> float:
    """Return ``data[key]`` as a finite float (bools and strings are rejected)."""
    if key not in data:
        raise ConfigError(f"{where}: missing key '{key}'")
    return as_float(data[key], f"{where}: '{key}'", positive=positive)


def as_float(value: Any, what: str, *, positive: bool = False) -> float:
    """Check that ``value`` is a finite real number and return it as float."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{what} must be a number, found {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise ConfigError(f"{what} must be finite, found {value!r}")
    if positive and number <= 0.0:
        raise ConfigError(f"{what} must be > 0, found {value!r}")
    return number


def get_matrix(value: Any, what: str, shape: tuple[int, int]) -> list[list[float]]:
    """Check a nested list of numbers of the given shape."""
    rows, cols = shape
    if not isinstance(value, list) or len(value) != rows:
        found = len(value) if isinstance(value, list) else type(value).__name__
        raise ConfigError(f"{what} must have {rows} rows, found {found}")
    out = []
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) != cols:
            found = len(row) if isinstance(row, list) else type(row).__name__
            raise ConfigError(f"{what} row {i + 1} must have {cols} entries, found {found}")
        out.append([as_float(v, f"{what}[{i + 1}][{j + 1}]") for j, v in enumerate(row)])
    return out
