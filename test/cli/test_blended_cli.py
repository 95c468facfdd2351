"""The blended and blended-report subcommands, through a parser like cli.py's."""

import argparse
import json
import sys

import pytest

from afti_fcs import blended_cli
from afti_fcs.core.errors import AftiError


def _run(argv, capsys):
    # the same dispatch as afti_fcs.cli.main (which the lead wires to add_parsers)
    parser = argparse.ArgumentParser(prog="afti-fcs")
    blended_cli.add_parsers(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    try:
        rc = args.func(args)
    except AftiError as exc:
        print(f"afti-fcs: error: {exc}", file=sys.stderr)
        rc = 2
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_blended_json(capsys):
    rc, out, _ = _run(["blended", "--flight-condition", "2", "--k10", "10", "--json"], capsys)
    assert rc == 0
    data = json.loads(out)
    assert {"settling_time_s", "peak_flap_deg", "poles", "zeros"} <= set(data)
    assert data["basic_settling_time_s"] < data["settling_time_s"] < 2 * data["basic_settling_time_s"]
    assert all(re < 0 for re, _ in data["poles"])
    assert data["peak_flap_command_deg"] == pytest.approx(6 * 15 / 7.25)


def test_blended_text(capsys):
    rc, out, _ = _run(["blended", "--flight-condition", "1", "--k10", "1"], capsys)
    assert rc == 0 and "settling time" in out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--flight-condition", "3", "--k10", "1"], "unknown flight condition '3'"),
        (["--flight-condition", "1", "--k10", "0"], "K10 (1/s) must be > 0"),
        (["--flight-condition", "1", "--k10", "-2"], "K10 (1/s) must be > 0"),
        (["--flight-condition", "1", "--k10", "nan"], "K10 (1/s) must be finite"),
        (["--flight-condition", "1", "--k10", "1", "--stick", "nan"], "--stick must be a finite"),
    ],
    ids=["fc3", "k10-zero", "k10-negative", "k10-nan", "stick-nan"],
)
def test_bad_input_is_one_line(argv, message, capsys):
    rc, out, err = _run(["blended", *argv], capsys)
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("afti-fcs: error: ") and message in err


def test_non_number_rejected_by_argparse(capsys):
    with pytest.raises(SystemExit) as exc:
        _run(["blended", "--flight-condition", "1", "--k10", "fast"], capsys)
    assert exc.value.code == 2


def test_root_locus_figure_written(tmp_path):
    from afti_fcs.blended_report import root_locus_figure
    from afti_fcs.core.yf16 import pitch_loops

    path = root_locus_figure(pitch_loops("1").alpha_open_loop(), "ANGLE OF ATTACK FEEDBACK LOOP", "Figure 13",
                             tmp_path / "figure_13.png")  # fmt: skip
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
