"""Shared data of the recording tests: batch runs written as afti recordings."""

from __future__ import annotations

from pathlib import Path

from afti_fcs.core.cases import load_case
from afti_fcs.core.runs import simulate_case
from afti_fcs.core.simulation import SimulationOptions
from afti_fcs.recording.batch import write_batch_mcap


def batch_recording(directory: Path, kind: str, *, failure_time_s: float | None = None) -> tuple[Path, object]:
    """0.9M g_command (Table 5-1 / 5-2 case) simulated and written as an MCAP; (path, result)."""
    case = load_case("0.9M", "g_command", kind)
    options = None
    if failure_time_s is not None:
        options = SimulationOptions(duration_s=6.0, failure_time_s=failure_time_s, detection_delay_s=0.1)
    result = simulate_case(case, options)
    path = directory / f"{case.case_id}.mcap"
    description = {"flight_condition": "0.9M", "maneuver": "g_command", "case_id": case.case_id}
    write_batch_mcap(result, path, period_s=case.parameters.sampling_time_s, description=description)
    return path, result
