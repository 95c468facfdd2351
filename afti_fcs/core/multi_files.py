"""Cross-check of the MULTI data files (Tables C-13, C-16, C-17) against our models.

The files, transcribed with their OCR damage resolved (``config/multi/*.yaml``),
are compared entry by entry with the design plant built from the primed
tables; every entry that differs by more than the files' printing precision
is listed. The models are built from the primed tables, not from these files:
the primed tables are printed with more digits, agree with Appendix B
(:mod:`afti_fcs.core.derivatives`) and with the printed gains of Chapter V,
while the files carry single-digit slips (e.g. X'_theta -32.8627 for
-31.8627 = -g cos alpha_T) and the OCR damage of their transcription.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afti_fcs.core.data_files import config_dir, get_matrix, load_yaml
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import ModelKind
from afti_fcs.core.models import design_plant

MULTI_FILES = ("1.6M_failed", "0.3M_healthy", "0.3M_failed")
_SHAPES = {"A": (14, 14), "B": (14, 6), "C": (6, 14)}


TRUSTED: dict[tuple[str, str, int, int], str] = {
    ("C-13", "A", 7, 8): "primed table (L'_r = 0.160287, Table C-11; Appendix B agrees): the file drops a digit",
    ("C-16", "A", 2, 1): "primed table (X'_theta = -31.8627 = -g cos alpha_T, B-1): the file's -32.8627 is a slip",
    ("C-17", "A", 2, 1): "primed table (X'_theta = -31.8627 = -g cos alpha_T, B-1): the file's -32.8627 is a slip",
    ("C-16", "C", 2, 10): "model (A_n,df = 1.14554; C-17 prints half of it, .57277): the file lost a digit",
    ("C-13", "C", 4, 7): "model: A_y,p = (l_x N'_p + U (Y'_p - alpha_T))/g is a small difference of large "
    "numbers; the file's value follows from its 4-digit Y'_p",
    ("C-16", "C", 4, 7): "model: small difference of large numbers (see C-13), rounding in the file",
    ("C-17", "C", 4, 7): "model: small difference of large numbers (see C-13), rounding in the file",
}
"""Which source is trusted for each differing entry, and why."""


@dataclass(frozen=True)
class EntryDifference:
    """One entry of a MULTI file that differs from our model."""

    table: str
    matrix: str
    row: int
    col: int
    file_value: float
    model_value: float

    @property
    def trusted(self) -> str:
        """Which value is trusted and why (``unexplained`` if not reviewed)."""
        return TRUSTED.get((self.table, self.matrix, self.row, self.col), "unexplained")

    def __str__(self) -> str:
        return (
            f"Table {self.table} {self.matrix}({self.row},{self.col}): file {self.file_value:.6g}, "
            f"model {self.model_value:.6g} ({self.relative:.1%}); trusted: {self.trusted}"
        )

    @property
    def relative(self) -> float:
        """Relative difference, against the model value."""
        return abs(self.file_value - self.model_value) / max(abs(self.model_value), 1e-12)


def compare_multi_file(path: Path, *, rel_tol: float = 0.005, abs_tol: float = 2e-5) -> list[EntryDifference]:
    """Entries of one MULTI file differing from the model by more than the tolerances.

    The files print 4-6 significant digits, so 0.5% relative (and 2e-5
    absolute, for entries printed as e.g. -.000014) is rounding, not a difference.
    """
    data = load_yaml(path)
    fc = load_flight_condition(str(data["flight_condition"]))
    kind = ModelKind(data["model"])
    model = design_plant(fc, kind).model
    out = []
    for name, shape in _SHAPES.items():
        printed = np.array(get_matrix(data[name], f"{path}: {name}", shape))
        ours = getattr(model, name)
        bad = np.abs(printed - ours) > rel_tol * np.abs(ours) + abs_tol
        for i, j in zip(*np.nonzero(bad)):
            out.append(EntryDifference(str(data["table"]), name, i + 1, j + 1, printed[i, j], ours[i, j]))
    return out


def multi_file_differences(directory: Path | None = None) -> list[EntryDifference]:
    """Differences of all three MULTI files."""
    base = directory if directory is not None else config_dir()
    return [d for name in MULTI_FILES for d in compare_multi_file(base / "multi" / f"{name}.yaml")]
