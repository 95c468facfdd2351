"""The package's layers: no module imports from a layer above its own, and no two packages import each other.

Layers, bottom to top (README "Module map"): core (numpy/scipy only) < sweep (Dask) < wire (the
ROS boundary) < recording < nodes < reports < graph < cli. Read from the source
with ``ast``, so it holds for imports inside functions too.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "afti_fcs"

LAYERS = ("core", "sweep", "wire", "recording", "nodes", "reports", "graph", "cli")
"""Bottom to top."""


def _layer_of(module: str) -> str | None:
    parts = module.split(".")
    if parts[0] != "afti_fcs" or len(parts) < 2 or parts[1].startswith("__"):
        return None  # afti_fcs itself (its __version__) is below every layer
    return parts[1] if parts[1] in LAYERS else "?" + parts[1]


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            # "from afti_fcs.wire import topics" imports afti_fcs.wire.topics
            out += [f"{node.module}.{alias.name}" for alias in node.names]
    return [m for m in out if m.startswith("afti_fcs")]


MODULES = sorted(PACKAGE.rglob("*.py"))


def test_every_module_belongs_to_a_layer():
    strays = [str(p.relative_to(PACKAGE)) for p in MODULES if p.parent == PACKAGE and p.name != "__init__.py"]
    strays += [str(p.relative_to(PACKAGE)) for p in MODULES if (_layer_of(_module_name(p)) or "").startswith("?")]
    assert not strays, f"modules outside the layers {LAYERS}: {strays}"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_import_from_a_layer_above(path):
    own = _layer_of(_module_name(path))
    if own is None:
        return
    above = [m for m in _imports(path) if (layer := _layer_of(m)) and LAYERS.index(layer) > LAYERS.index(own)]
    assert not above, f"{path.relative_to(PACKAGE)} ({own}) imports from a layer above: {above}"


def test_no_two_packages_import_each_other():
    edges: set[tuple[str, str]] = set()
    for path in MODULES:
        src = _module_name(path).rsplit(".", 1)[0] if path.name != "__init__.py" else _module_name(path)
        for target in _imports(path):
            parts = target.split(".")
            # the package a target lives in: afti_fcs.x.y.z -> afti_fcs.x.y when y is a package
            for n in range(len(parts), 1, -1):
                candidate = PACKAGE.parent.joinpath(*parts[:n])
                if candidate.is_dir():
                    dst = ".".join(parts[:n])
                    break
            else:
                continue
            if dst != src:
                edges.add((src, dst))
    # A package's modules and its subpackage's modules count as the two packages (core and core.race too).
    cycles = sorted((a, b) for a, b in edges if (b, a) in edges and a < b)
    assert not cycles, f"packages that import each other: {cycles}"


def test_the_package_test_sees_a_cycle():
    # The check above must be able to fail: afti_fcs.recording imports afti_fcs.wire, so the reverse would be one.
    edges = {(_module_name(p).rsplit(".", 1)[0], t.rsplit(".", 1)[0]) for p in MODULES for t in _imports(p)}
    assert ("afti_fcs.recording", "afti_fcs.wire") in edges
