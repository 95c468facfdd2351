"""The afti-fcs command line."""

from __future__ import annotations

import csv
import json

import numpy as np

from afti_fcs.cli.main import main

CASE = ["--flight-condition", "0.9M", "--maneuver", "g_command", "--model", "healthy"]


def test_design_json(capsys):
    assert main(["design", *CASE, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    k0 = np.array(out["K0"])
    assert k0.shape == (6, 6)
    np.testing.assert_allclose(k0[5][0], 1.039, rtol=0.02)  # Table 5-1 K0(6,1) = 0.1039E+01
    for key in ("alpha_bar", "epsilon", "sigma"):
        assert key in out
    assert out["closed_loop_spectral_radius"] < 1.0


def test_simulate_csv(tmp_path, capsys):
    path = tmp_path / "run.csv"
    assert main(["simulate", *CASE, "--csv", str(path)]) == 0
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    header, data = rows[0], rows[1:]
    assert header[0] == "t_s" and "y_A_np" in header
    assert len(data) > 300
    assert all(len(r) == len(header) for r in data)
    np.testing.assert_allclose(float(data[-1][header.index("y_A_np")]), 9.0, rtol=0.01)  # Table 5-1: 9 g


def test_unknown_maneuver(capsys):
    code = main(["design", "--flight-condition", "0.9M", "--maneuver", "loop"])
    err = capsys.readouterr().err
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("afti-fcs: error:")
    assert "Traceback" not in err


def _csv_columns(path, prefix: str) -> np.ndarray:
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    cols = [i for i, name in enumerate(rows[0]) if name.startswith(prefix)]
    return np.array([[float(r[i]) for i in cols] for r in rows[1:]])


def test_simulate_computation_delay_of_a_frame(tmp_path, capsys):
    """d = T (a frame-synchronous flight computer): the first command reaches the surfaces one sample later.

    0.6M longitudinal translation (Table D-5), the one thesis design stable with a whole frame of
    delay (critical delay 27.7 ms > T = 20 ms, README).
    """
    case = ["--flight-condition", "0.6M", "--maneuver", "longitudinal_translation", "--duration", "1.0"]
    paths = {}
    for delay in ("0", "0.02"):
        paths[delay] = tmp_path / f"d{delay}.csv"
        assert main(["simulate", *case, "--computation-delay", delay, "--csv", str(paths[delay])]) == 0
    first = {}
    for delay, path in paths.items():
        command, deflection = _csv_columns(path, "ctrl_"), _csv_columns(path, "deflection_")
        k_command = int(np.flatnonzero(np.abs(command).max(axis=1) > 0)[0])
        k_surface = int(np.flatnonzero(np.abs(deflection).max(axis=1) > 0)[0])
        first[delay] = (k_command, k_surface, deflection)
    (kc0, ks0, defl0), (kcT, ksT, deflT) = first["0"], first["0.02"]
    assert kc0 == kcT  # the same first command, computed at the same sample (the state is still at trim)
    assert ksT == ks0 + 1  # ... and on the surfaces one sample later
    # That command acted on the trim state for one period either way: the same first deflections.
    np.testing.assert_allclose(deflT[ksT], defl0[ks0], rtol=1e-12)


def test_simulate_a_stuck_surface(tmp_path, capsys):
    # --failure names any failure mode: the right tail jams at 1 s and stays where it was
    path = tmp_path / "stuck.csv"
    argv = ["simulate", *CASE, "--failure-time", "1.0", "--detection-delay", "0.1", "--failure", "right_tail_stuck"]
    assert main([*argv, "--csv", str(path)]) == 0
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    tail = [float(r["deflection_right_tail"]) for r in rows if float(r["t_s"]) >= 1.0 - 1e-9]
    assert abs(tail[0]) > 1.0 and tail == [tail[0]] * len(tail)


def test_design_for_another_failure(capsys):
    failed = ["--flight-condition", "0.9M", "--maneuver", "g_command", "--model", "failed"]
    assert main(["design", *failed, "--failure", "rudder_floating", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["failure"] == "rudder_floating" and out["closed_loop_spectral_radius"] < 1.0
    assert main(["design", *failed, "--failure", "thrust_stuck"]) == 2
    assert main(["design", *failed, "--failure", "wing_off"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "thrust" in err[0] and "unknown failure type 'wing_off'" in err[1]


def test_design_says_whether_the_thesis_design_survives_the_eq_2_38_actuators(capsys):
    # Issue 13 / the independent check: with Eq. 2-38's fourth-order actuators 44 of the 56 thesis designs are
    # unstable; 0.6M g_command survives, 0.9M g_command (Table 5-1) does not.
    verdicts = {}
    for fc in ("0.6M", "0.9M"):
        assert main(["design", "--flight-condition", fc, "--maneuver", "g_command", "--json"]) == 0
        out = json.loads(capsys.readouterr().out)
        verdicts[fc] = out["eq_2_38_stable"]
        assert out["eq_2_38_stable"] == (out["closed_loop_spectral_radius_eq_2_38"] < 1.0)
    assert verdicts == {"0.6M": True, "0.9M": False}
    assert main(["design", "--flight-condition", "0.9M", "--maneuver", "g_command"]) == 0
    text = capsys.readouterr().out
    assert "with Eq. 2-38 actuators 1.25" in text and "unstable: the thesis designs for the Eq. 2-39 actuators" in text


def test_huge_durations_and_gains_are_one_line(capsys):
    # The fuzz: simulate --duration 1e12 asked for petabytes, blended --k10 1e300 had no time grid.
    assert main(["simulate", "--flight-condition", "0.9M", "--maneuver", "g_command", "--duration", "1e12"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "duration must be > 0 s and <= 3600 s" in err[0]
    for k10 in ("1e300", "1e-300"):
        assert main(["blended", "--flight-condition", "1", "--k10", k10]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "K10 (1/s) must be in [0.001, 10000] (Table V flies 0.1..100)" in err[0]


def test_demo_surface_sensors_goes_with_detect(tmp_path, capsys):
    """Only the detection demo has a reader of the surface sensors: elsewhere the flag is one line, exit 2."""
    from afti_fcs.cli.main import main

    assert main(["demo", "--surface-sensors", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == (
        "afti-fcs: error: --surface-sensors goes with --detect (the detector reads them)"
    )
    assert not any(tmp_path.iterdir())  # nothing flown


def test_the_graph_modules_import_where_stderr_has_no_file_descriptor():
    """A notebook's sys.stderr has no fileno: importing the nodes (through afti_fcs.graph.demo) once raised
    io.UnsupportedOperation from faulthandler.register there (a subprocess: this one has imported them)."""
    import subprocess
    import sys

    code = "import io, sys; sys.stderr = io.StringIO(); import afti_fcs.graph.demo; print('imported')"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "imported"


def test_demo_scenarios_are_one_at_a_time(tmp_path, capsys):
    """--stick with --detect used to fly the stick demo and drop --detect without a word."""
    import pytest

    with pytest.raises(SystemExit) as exit_:
        main(["demo", "--detect", "--stick", "--out", str(tmp_path)])
    assert exit_.value.code == 2
    assert "argument --stick: not allowed with argument --detect" in capsys.readouterr().err
