"""The numerical core must not depend on ROS."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

CORE = Path(__file__).resolve().parents[2] / "afti_fcs" / "core"
ROOT = CORE.parents[1]


def test_core_imports_without_rclpy():
    modules = sorted(p.stem for p in CORE.glob("*.py") if p.stem != "__init__")
    assert "models" in modules and "simulation" in modules
    code = (
        "import importlib, sys\n"
        f"for m in {modules!r}:\n"
        "    importlib.import_module('afti_fcs.core.' + m)\n"
        "assert 'rclpy' not in sys.modules, 'rclpy imported'\n"
        "print('ok')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60,
                         env={"PYTHONPATH": str(ROOT), "PATH": ""})  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_core_source_has_no_rclpy_import():
    pattern = re.compile(r"^\s*(import\s+rclpy|from\s+rclpy)", re.MULTILINE)
    offenders = [p.name for p in CORE.glob("*.py") if pattern.search(p.read_text(encoding="utf-8"))]
    assert not offenders
