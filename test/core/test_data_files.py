"""Malformed data files fail with one ConfigError naming the file and the key."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
import yaml

from afti_fcs.core import cases
from afti_fcs.core.cases import load_case, read_cases
from afti_fcs.core.data_files import config_dir
from afti_fcs.core.errors import ConfigError, UnknownNameError
from afti_fcs.core.flight_conditions import load_common, load_flight_condition, read_flight_condition

CONFIG = Path(__file__).resolve().parents[2] / "config"


def _clear():
    load_flight_condition.cache_clear()
    load_common.cache_clear()
    cases._cases_of.cache_clear()


@pytest.fixture(autouse=True)
def clean_caches():
    _clear()
    yield
    _clear()


def _aircraft(tmp_path: Path, edit) -> Path:
    data = yaml.safe_load((CONFIG / "aircraft" / "0.9M.yaml").read_text())
    edit(data)
    path = tmp_path / "0.9M.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _cases(tmp_path: Path, edit) -> Path:
    data = yaml.safe_load((CONFIG / "cases" / "0.9M.yaml").read_text())
    edit(data)
    path = tmp_path / "cases_0.9M.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _names(path: Path, key: str) -> str:
    return rf"{re.escape(str(path))}.*{re.escape(key)}"


def test_aircraft_missing_key(tmp_path):
    path = _aircraft(tmp_path, lambda d: d["trim"].pop("vt_fps"))
    with pytest.raises(ConfigError, match=_names(path, "missing key 'vt_fps'")):
        read_flight_condition(path, load_common())


def test_aircraft_string_for_number(tmp_path):
    path = _aircraft(tmp_path, lambda d: d["primed_derivatives"].__setitem__("X_u", "fast"))
    with pytest.raises(ConfigError, match=_names(path, "'X_u' must be a number")):
        read_flight_condition(path, load_common())


def test_aircraft_nan(tmp_path):
    path = _aircraft(tmp_path, lambda d: d["trim"].__setitem__("qbar_psf", float("nan")))
    assert ".nan" in path.read_text()
    with pytest.raises(ConfigError, match=_names(path, "'qbar_psf' must be finite")):
        read_flight_condition(path, load_common())


def test_aircraft_invalid_yaml(tmp_path):
    path = tmp_path / "0.9M.yaml"
    path.write_text("flight_condition: '0.9M'\ntrim: [1, 2\n")
    with pytest.raises(ConfigError, match=rf"{re.escape(str(path))}.*not valid YAML"):
        read_flight_condition(path, load_common())


def test_aircraft_top_level_list(tmp_path):
    path = tmp_path / "0.9M.yaml"
    path.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match=rf"{re.escape(str(path))}.*expected a mapping.*list"):
        read_flight_condition(path, load_common())


def test_cases_missing_key(tmp_path):
    path = _cases(tmp_path, lambda d: d["cases"]["roll"]["failed"].pop("alpha_bar"))
    with pytest.raises(ConfigError, match=_names(path, "cases.roll.failed: missing key 'alpha_bar'")):
        read_cases(path)


def test_cases_string_for_number(tmp_path):
    path = _cases(tmp_path, lambda d: d["cases"]["g_command"]["healthy"].__setitem__("epsilon", "one"))
    with pytest.raises(ConfigError, match=_names(path, "'epsilon' must be a number")):
        read_cases(path)


def test_cases_nan(tmp_path):
    path = _cases(tmp_path, lambda d: d["cases"]["g_command"]["healthy"]["command"].__setitem__("A_np", float("nan")))
    with pytest.raises(ConfigError, match=_names(path, "'A_np' must be finite")):
        read_cases(path)


def test_cases_invalid_yaml(tmp_path):
    path = tmp_path / "cases.yaml"
    path.write_text("cases: {g_command: [\n")
    with pytest.raises(ConfigError, match=rf"{re.escape(str(path))}.*not valid YAML"):
        read_cases(path)


def test_cases_top_level_list(tmp_path):
    path = tmp_path / "cases.yaml"
    path.write_text("- g_command\n")
    with pytest.raises(ConfigError, match=rf"{re.escape(str(path))}.*expected a mapping"):
        read_cases(path)


def test_unknown_flight_condition():
    with pytest.raises(UnknownNameError, match="unknown flight condition '0.8M'.*0.9M, 0.6M, 1.6M, 0.3M"):
        load_case("0.8M", "g_command", "healthy")


def test_unknown_maneuver():
    with pytest.raises(
        UnknownNameError, match="unknown maneuver 'loop'.*g_command, pitch_pointing.*lateral_translation"
    ):
        load_case("0.9M", "loop", "healthy")


def test_unknown_model():
    with pytest.raises(UnknownNameError, match="unknown model 'broken'.*healthy or failed"):
        load_case("0.9M", "g_command", "broken")


def test_environment_config_dir(tmp_path, monkeypatch):
    copy = tmp_path / "config"
    shutil.copytree(CONFIG, copy)
    path = copy / "aircraft" / "0.9M.yaml"
    data = yaml.safe_load(path.read_text())
    data["trim"].pop("alpha_t_rad")
    path.write_text(yaml.safe_dump(data))
    monkeypatch.setenv("AFTI_FCS_CONFIG", str(copy))
    assert config_dir() == copy
    with pytest.raises(ConfigError, match=_names(path, "missing key 'alpha_t_rad'")):
        load_flight_condition("0.9M")
    assert load_flight_condition("0.6M").source == copy / "aircraft" / "0.6M.yaml"


def test_environment_config_dir_without_aircraft(tmp_path, monkeypatch):
    monkeypatch.setenv("AFTI_FCS_CONFIG", str(tmp_path))
    with pytest.raises(ConfigError, match="AFTI_FCS_CONFIG.*no aircraft/ directory"):
        load_flight_condition("0.9M")
