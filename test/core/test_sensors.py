"""Sensor noise on y and x1_dot: statistics, quantisation, reproducibility, the off profile."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import yaml

from afti_fcs.core.data_files import config_dir
from afti_fcs.core.errors import ConfigError, UnknownNameError
from afti_fcs.core.indices import Output, State
from afti_fcs.core.sensors import (
    BLOCK_SAMPLES,
    SURFACE_SENSOR_NAMES,
    X1DOT_NAMES,
    Y_NAMES,
    NoiseSource,
    SensorNoise,
    load_sensor_noise,
    read_sensor_noise,
)

N = 40_000  # independent samples: the sample std has a relative standard error of 1/sqrt(2N) = 0.35 %


@pytest.fixture(scope="module")
def default():
    return load_sensor_noise("mems")  # the profile with every feature: noise, quantisation


def test_tactical_default_profile_values():
    # HG1700 (NavToolkit hg1700_model): ARW 0.125 deg/sqrt(hr), VRW 0.065 ft/s/sqrt(hr), over T = 0.02 s
    tactical = load_sensor_noise("default")
    gyro, accel = math.radians(0.125 / 60.0) / math.sqrt(0.02), (0.065 / 60.0) / math.sqrt(0.02)
    np.testing.assert_allclose(tactical.std_y[[Output.Q, Output.P, Output.R]], gyro, rtol=1e-3)
    np.testing.assert_allclose(tactical.std_y[[Output.A_NP, Output.A_YP]], accel / 32.2, rtol=1e-3)
    np.testing.assert_allclose(tactical.std_x1dot[State.U], accel, rtol=1e-3)
    np.testing.assert_allclose(tactical.std_x1dot[[State.Q, State.P, State.R]], math.sqrt(2) * gyro / 0.1, rtol=1e-3)
    assert not np.any(tactical.quantum_y) and not np.any(tactical.bias_x1dot)


def test_mems_profile_values(default):
    # ISRN 2014 art. 409408 Table 3: rate gyros 0.14 deg/s, accelerometers 0.98 ft/s^2 (in g: / 32.2).
    np.testing.assert_allclose(default.std_y[[Output.Q, Output.P, Output.R]], math.radians(0.14), rtol=1e-3)
    np.testing.assert_allclose(default.std_y[[Output.A_NP, Output.A_YP]], 0.98 / 32.2, rtol=1e-3)
    np.testing.assert_allclose(default.std_x1dot[State.U], 0.98, rtol=1e-12)
    # derived angular accelerations: sqrt(2) sigma_gyro / 0.1 s
    np.testing.assert_allclose(
        default.std_x1dot[[State.Q, State.P, State.R]], math.sqrt(2) * math.radians(0.14) / 0.1, rtol=1e-3
    )
    assert not np.any(default.bias_y) and not np.any(default.quantum_x1dot)
    assert Y_NAMES == ("u", "A_np", "q", "A_yp", "p", "r")
    assert X1DOT_NAMES[3] == "q_dot"


def test_sample_std_and_bias_match_the_profile():
    noise = SensorNoise(
        std_y=[1.0, 0.03, 2e-3, 0.03, 2e-3, 2e-3],
        std_x1dot=[2e-3, 1.0, 4e-3, 0.03, 2e-3, 4e-3, 0.03, 0.03],
        bias_y=[0.5, -0.01, 1e-3, 0.02, -2e-3, 0.0],
        bias_x1dot=[0.0, 0.1, 0.0, -0.01, 0.0, 0.0, 0.02, 0.0],
    )
    y_true, x_true = np.full((N, 6), 3.0), np.full((N, 8), -1.0)
    y, x = NoiseSource(noise, seed=5).corrupt_sequence(y_true, x_true)
    for meas, true, std, bias in (
        (y, y_true, noise.std_y, noise.bias_y),
        (x, x_true, noise.std_x1dot, noise.bias_x1dot),
    ):
        err = meas - true
        # mean: standard error std/sqrt(N); std: std/sqrt(2N); 4.5 standard errors each
        np.testing.assert_allclose(err.mean(axis=0), bias, atol=4.5 * std.max() / math.sqrt(N))
        np.testing.assert_allclose(err.std(axis=0), std, rtol=4.5 / math.sqrt(2 * N))
        corr = np.corrcoef(err.T)
        assert np.abs(corr - np.eye(corr.shape[0])).max() < 4.5 / math.sqrt(N)  # channels independent
    lag1 = np.mean((y[1:] - y_true[1:]) * (y[:-1] - y_true[:-1]), axis=0) - noise.bias_y**2
    assert np.all(np.abs(lag1) < 4.5 * noise.std_y**2 / math.sqrt(N))  # white in time


def test_default_profile_std_includes_quantisation(default):
    # Quantising adds q^2/12 (Sheppard) when std >> q: std_meas^2 = std^2 + q^2/12.
    y, _ = NoiseSource(default, seed=9).corrupt_sequence(np.zeros((N, 6)), np.zeros((N, 8)))
    expected = np.sqrt(default.std_y**2 + default.quantum_y**2 / 12.0)
    np.testing.assert_allclose(y.std(axis=0), expected, rtol=4.5 / math.sqrt(2 * N))


def test_quantisation_step_is_honoured(default):
    rng = np.random.default_rng(0)
    y_true = rng.normal(0.0, 0.2, (3000, 6))
    y, x = NoiseSource(default, seed=3).corrupt_sequence(y_true, np.zeros((3000, 8)))
    q = default.quantum_y
    steps = y / q
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-6)
    assert np.unique(np.round(steps[:, Output.Q])).size > 50  # really on a grid, not constant
    # noiseless: plain rounding to the nearest step
    noise = SensorNoise(std_y=0.0, std_x1dot=0.0, quantum_y=0.5, quantum_x1dot=[0.0] * 7 + [0.1])
    yq, xq = NoiseSource(noise, seed=0).corrupt(0, np.array([0.2, 0.3, -0.74, 1.26, 2.0, 0.0]), np.full(8, 0.123))
    np.testing.assert_allclose(yq, [0.0, 0.5, -0.5, 1.5, 2.0, 0.0])
    np.testing.assert_allclose(xq, [0.123] * 7 + [0.1])


def test_reproducible_per_sample_and_independent_of_call_order(default):
    n = 3 * BLOCK_SAMPLES + 5
    rng = np.random.default_rng(1)
    y_true, x_true = rng.normal(size=(n, 6)), rng.normal(size=(n, 8))
    y_all, x_all = NoiseSource(default, seed=42).corrupt_sequence(y_true, x_true)
    source = NoiseSource(default, seed=42)
    for k in rng.permutation(n)[:400]:
        y_k, x_k = source.corrupt(int(k), y_true[k], x_true[k])
        assert np.array_equal(y_k, y_all[k]) and np.array_equal(x_k, x_all[k])
    y_tail, _ = NoiseSource(default, seed=42).corrupt_sequence(y_true[1000:], x_true[1000:], k0=1000)
    assert np.array_equal(y_tail, y_all[1000:])
    a = NoiseSource(default, seed=42).standard_normals(0, n).ravel()
    b = NoiseSource(default, seed=43).standard_normals(0, n).ravel()
    assert not np.any(a == b)
    assert abs(np.corrcoef(a, b)[0, 1]) < 4.5 / math.sqrt(a.size)  # independent streams


@pytest.mark.parametrize("profile", [None, "off"], ids=["SensorNoise.off()", "yaml off"])
def test_off_is_identity(profile):
    noise = SensorNoise.off() if profile is None else load_sensor_noise(profile)
    assert noise.is_off
    rng = np.random.default_rng(2)
    y_true, x_true = rng.normal(size=(50, 6)), rng.normal(size=(50, 8))
    y, x = NoiseSource(noise, seed=1).corrupt_sequence(y_true, x_true)
    assert np.array_equal(y, y_true) and np.array_equal(x, x_true)
    y0, x0 = NoiseSource(noise, seed=1).corrupt(7, y_true[7], x_true[7])
    assert np.array_equal(y0, y_true[7]) and np.array_equal(x0, x_true[7])


def test_bad_values_and_files(tmp_path, default):
    with pytest.raises(ConfigError, match="'std_y' must be >= 0"):
        SensorNoise(std_y=[-1.0] + [0.0] * 5, std_x1dot=0.0)
    with pytest.raises(ConfigError, match="'std_x1dot' must have 8 entries, found 6"):
        SensorNoise(std_y=0.0, std_x1dot=[0.0] * 6)
    with pytest.raises(ConfigError, match=r"expected y of shape \(n, 6\)"):
        NoiseSource(default, seed=0).corrupt_sequence(np.zeros((3, 5)), np.zeros((3, 8)))
    with pytest.raises(ConfigError, match="seed must be an integer >= 0"):
        NoiseSource(default, seed=-3)
    with pytest.raises(UnknownNameError, match="unknown sensor-noise profile 'loud'.*default, mems, off"):
        load_sensor_noise("loud")
    data = yaml.safe_load((config_dir() / "disturbances.yaml").read_text())
    data["sensors"]["default"]["x1dot"]["q_dot"].pop("std")
    path = tmp_path / "disturbances.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=rf"{re.escape(str(path))}: sensors.default.x1dot.q_dot: missing key 'std'"):
        read_sensor_noise(path, "default")


def test_surface_position_sensors_values_noise_and_own_stream(default):
    tactical = load_sensor_noise("default")
    # 0.05 deg white, a 12-bit step over Table 3-1's travel: tails +/-25, flaperons +/-20, rudder +/-30, canards +/-27
    np.testing.assert_allclose(tactical.std_surface, math.radians(0.05), rtol=1e-3)
    travel_deg = np.array([50.0, 50.0, 40.0, 40.0, 60.0, 54.0])
    np.testing.assert_allclose(tactical.quantum_surface, np.radians(travel_deg / 4096), rtol=1e-3)
    assert SURFACE_SENSOR_NAMES == ("left_tail", "right_tail", "left_flaperon", "right_flaperon", "rudder", "canard")
    assert not load_sensor_noise("off").std_surface.any()
    source = NoiseSource(tactical, seed=5)
    truth = np.radians([1.0, -2.0, 3.0, 0.0, 5.0, -1.0])
    readings = np.array([source.corrupt_surfaces(k, truth) for k in range(N // 10)])
    expected = np.sqrt(tactical.std_surface**2 + tactical.quantum_surface**2 / 12.0)
    np.testing.assert_allclose((readings - truth).std(axis=0), expected, rtol=0.05)
    assert abs((readings - truth).mean()) < 4 * math.radians(0.05) / math.sqrt(readings.size)
    steps = readings / tactical.quantum_surface
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-9)  # on the converter's grid
    # The surfaces have their own stream: the y and x1_dot noise of a seed does not change with them.
    y, x = NoiseSource(tactical, seed=5).corrupt(3, np.zeros(6), np.zeros(8))
    fresh = NoiseSource(tactical, seed=5)
    fresh.corrupt_surfaces(3, truth)
    assert np.array_equal(fresh.corrupt(3, np.zeros(6), np.zeros(8))[0], y)
    with pytest.raises(ConfigError, match="expected 6 surface positions"):
        source.corrupt_surfaces(0, np.zeros(7))


def test_a_profile_without_surfaces_says_so_and_an_unknown_section_is_refused(tmp_path):
    data = yaml.safe_load((config_dir() / "disturbances.yaml").read_text())
    data["sensors"]["default"].pop("surfaces")
    data["sensors"]["mems"]["surface"] = data["sensors"]["mems"].pop("surfaces")
    path = tmp_path / "disturbances.yaml"
    path.write_text(yaml.safe_dump(data))
    bare = read_sensor_noise(path, "default")
    assert not bare.std_surface.any() and not bare.has_surfaces and load_sensor_noise("default").has_surfaces
    with pytest.raises(ConfigError, match=r"sensors.mems: unknown section\(s\) surface; expected y, x1dot, surfaces"):
        read_sensor_noise(path, "mems")


def test_a_detector_reading_surface_sensors_refuses_a_profile_that_does_not_describe_them(tmp_path, monkeypatch):
    from afti_fcs.core.detection import hypotheses

    data = yaml.safe_load((config_dir() / "disturbances.yaml").read_text())
    data["sensors"]["default"].pop("surfaces")
    path = tmp_path / "disturbances.yaml"
    path.write_text(yaml.safe_dump(data))
    monkeypatch.setattr(hypotheses, "load_sensor_noise", lambda name: read_sensor_noise(path, name))
    assert hypotheses.measurement_noise("default").shape == (14, 14)  # without the sensors it is fine
    with pytest.raises(ConfigError, match="profile 'default' has no 'surfaces' section"):
        hypotheses.measurement_noise("default", surface_sensors=True)
