"""The sweep spec: YAML keys and their errors, expansion into scenarios, chunks and their ids."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from afti_fcs.core.controller import IntegratorPolicy
from afti_fcs.core.errors import ConfigError
from afti_fcs.core.failures import FailureKind
from afti_fcs.core.indices import Surface
from afti_fcs.sweep.spec import ALL_CASES, SPEC_KEYS, SweepSpec, chunk_id, load_spec, make_chunks, parse_spec

REPO = Path(__file__).resolve().parents[2]
BASE = {"cases": ["0.9M/g_command", "0.3M/roll"], "failure_times_s": [1.0, 2.0]}


def test_all_is_the_28_healthy_cases():
    spec = parse_spec({"cases": "all", "failure_times_s": [1.0]})
    assert spec.cases == ALL_CASES
    assert len(ALL_CASES) == 28 and len(set(ALL_CASES)) == 28  # 4 flight conditions x 7 maneuvers


def test_defaults():
    spec = parse_spec(BASE)
    assert spec.detection_delays_s == (0.0,)
    assert spec.policies == ("keep",)
    assert spec.failure_kinds == ("floating",)
    assert spec.failed_surface == "right_tail"
    assert spec.seeds == (0,)
    assert spec.computation_delays_s == (0.0,)
    assert spec.limits is False and spec.duration_s is None
    assert spec.turbulence is None and spec.sensor_noise is None


def test_the_example_spec_has_every_key():
    spec = load_spec(REPO / "config" / "sweeps" / "quick.yaml")
    assert len(spec) == 24  # its comment: 2 cases x 2 failure times x 2 delays x 3 policies
    assert set(spec.to_mapping()) == set(SPEC_KEYS)


def test_expansion_is_the_cartesian_product_in_a_fixed_order():
    spec = parse_spec(
        {
            **BASE,
            "detection_delays_s": [0.0, 0.1, 0.2],
            "policies": ["keep", "reset", "bumpless"],
            "failure_kinds": ["floating", "stuck"],
            "seeds": [0, 1],
            "turbulence": "light",
            "computation_delays_s": [0.0, 0.01],
        }
    )
    points = spec.points()
    assert len(points) == len(spec) == 2 * 2 * 3 * 3 * 2 * 2 * 2
    assert len(set(points)) == len(points)
    # the last axis (seed) varies fastest, the case slowest
    assert [p.seed for p in points[:2]] == [0, 1]
    assert {p.case for p in points[: len(points) // 2]} == {"0.9M/g_command"}
    assert points == spec.points()


def test_points_build_the_scenarios_they_describe():
    spec = parse_spec({**BASE, "policies": ["bumpless"], "failure_kinds": ["partial"], "duration_s": 4.0})
    options = spec.points()[-1].scenario().options
    assert options.failure_time_s == 2.0 and options.duration_s == 4.0
    assert options.integrator_policy is IntegratorPolicy.BUMPLESS
    assert options.failure_kind is FailureKind.PARTIAL and options.failed_surface is Surface.RIGHT_TAIL


def test_the_case_default_duration_fills_in():
    spec = parse_spec(BASE)
    # default_duration_s: 4 s past the end of the command, at least 6 s
    assert all(p.duration_s >= 6.0 for p in spec.points())
    assert spec.scenario_seconds() == pytest.approx(sum(p.duration_s for p in spec.points()), rel=1e-12)


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        ({"policy": ["keep"]}, r"'policy': unknown sweep key"),
        ({"policies": ["keep", "hold"]}, r"'policies': unknown value 'hold'; expected one of keep, reset, bumpless"),
        ({"policies": "keep"}, r"'policies': expected a non-empty list"),
        ({"failure_kinds": ["melted"]}, r"'failure_kinds': unknown value 'melted'"),
        ({"cases": ["0.9M/loop"]}, r"'cases': unknown case '0.9M/loop'"),
        ({"cases": "some"}, r"'cases': expected 'all' or a list"),
        ({"failure_times_s": [1.0, "2"]}, r"'failure_times_s': expected finite numbers >= 0"),
        ({"failure_times_s": [-1.0]}, r"'failure_times_s': expected finite numbers >= 0"),
        ({"failure_times_s": [1.0, 1.0]}, r"'failure_times_s': 1.0 appears twice"),
        ({"failure_times_s": [60.0]}, r"'failure_times_s': failure at 60 s is not before the end of 0.9M/g_command"),
        ({"detection_delays_s": []}, r"'detection_delays_s': expected a non-empty list"),
        ({"seeds": [0, -1], "turbulence": "light"}, r"'seeds': expected integers >= 0"),
        ({"seeds": [True]}, r"'seeds': expected integers >= 0"),
        ({"failed_surface": "aileron"}, r"'failed_surface': unknown surface 'aileron'"),
        ({"failed_surface": "thrust"}, r"'failure_kinds': floating thrust: unknown failure type"),
        ({"turbulence": "gale"}, r"'turbulence': unknown value 'gale'; expected one of light, moderate, severe"),
        ({"sensor_noise": "bad"}, r"'sensor_noise': .*bad"),
        ({"limits": "yes"}, r"'limits': expected true or false"),
        ({"duration_s": 0}, r"'duration_s': expected a duration > 0 s"),
    ],
    ids=lambda v: next(iter(v)) if isinstance(v, dict) else None,
)
def test_bad_values_name_the_key(extra, match):
    with pytest.raises(ConfigError, match=match):
        parse_spec({**BASE, **extra})


def test_missing_required_key():
    with pytest.raises(ConfigError, match="missing key 'failure_times_s'"):
        parse_spec({"cases": "all"})


def test_more_seeds_than_one_need_disturbances():
    with pytest.raises(ConfigError, match=r"'seeds': 3 seeds with still air .*add --turbulence or --sensor-noise"):
        parse_spec({**BASE, "seeds": [0, 1, 2]})
    assert len(parse_spec({**BASE, "seeds": [0, 1, 2], "sensor_noise": "default"})) == 2 * 2 * 3
    with pytest.raises(ConfigError, match="'seeds': 2 seeds"):  # the all-zero profile perturbs nothing either
        parse_spec({**BASE, "seeds": [0, 1], "sensor_noise": "off"})


def test_errors_from_a_file_name_the_file(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("cases: all\nfailure_times_s: [1.0]\npolicies: [keep, hold]\n")
    with pytest.raises(ConfigError, match=rf"{path}: 'policies': unknown value 'hold'"):
        load_spec(path)


def test_labels_name_flags():
    with pytest.raises(ConfigError, match=r"^--policies: unknown value 'hold'"):
        parse_spec({**BASE, "policies": ["hold"]}, labels={"policies": "--policies"})


def test_to_mapping_reads_back():
    spec = parse_spec({**BASE, "seeds": [3, 4], "turbulence": "moderate", "limits": True, "duration_s": 7.0})
    assert parse_spec(spec.to_mapping()) == spec


def test_chunks_split_by_size_and_run_length():
    spec = parse_spec({**BASE, "detection_delays_s": [0.0, 0.1, 0.2], "policies": ["keep", "reset", "bumpless"]})
    points = spec.points()
    chunks = make_chunks(points, size=4)
    assert sorted(i for c in chunks for i in c.indices) == list(range(len(points)))
    assert all([points[i] for i in c.indices] == list(c.points) for c in chunks)
    assert all(len(c) <= 4 and list(c.indices) == sorted(c.indices) for c in chunks)
    assert all(len({p.duration_s for p in c.points}) == 1 for c in chunks)
    # two cases of different run lengths, 18 scenarios each: 4 + 4 + 4 + 4 + 2 per case
    assert len({p.duration_s for p in points}) == 2
    assert [len(c) for c in chunks] == [4, 4, 4, 4, 2] * 2


def test_chunks_gather_the_cases_of_one_run_length():
    # 0.9M g_command and sideforce both run 6 s (steps: command end + 4 s, at least 6 s), roll 7.8 s
    spec = parse_spec({**BASE, "cases": ["0.9M/g_command", "0.9M/roll", "0.9M/sideforce"]})
    chunks = make_chunks(spec.points(), size=256)
    assert sorted({p.case for p in c.points} for c in chunks) == sorted(
        [{"0.9M/g_command", "0.9M/sideforce"}, {"0.9M/roll"}]
    )


def test_chunk_ids_are_stable_and_follow_the_contents():
    spec = parse_spec({**BASE, "policies": ["keep", "reset"]})
    chunks = make_chunks(spec.points(), size=3)
    again = make_chunks(parse_spec({**BASE, "policies": ["keep", "reset"]}).points(), size=3)
    assert [c.id for c in chunks] == [c.id for c in again]
    assert len({c.id for c in chunks}) == len(chunks)
    # a chunk's id is its scenarios': another spec's chunk of the same scenarios has it, any other does not
    ones = make_chunks(spec.points(), size=1)
    other = make_chunks(parse_spec({**BASE, "policies": ["keep", "bumpless"]}).points(), size=1)
    assert ones[0].id == other[0].id  # 0.9M/g_command failing at 1 s, keep, in both
    assert ones[1].id != other[1].id  # reset against bumpless
    # and not from Python's per-process hash: the same in a fresh interpreter with another hash seed
    code = (
        "from afti_fcs.sweep.spec import parse_spec, make_chunks;"
        f"print(make_chunks(parse_spec({dict(BASE, policies=['keep', 'reset'])!r}).points(), 3)[1].id)"
    )
    fresh = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "PYTHONHASHSEED": "123"},
    )
    assert fresh.stdout.strip() == chunks[1].id == chunk_id(chunks[1].points, chunks[1].indices)


def test_bad_chunk_size():
    with pytest.raises(ConfigError, match="chunk size must be an integer >= 1, found 0"):
        make_chunks(parse_spec(BASE).points(), size=0)


def test_spec_is_frozen():
    spec = SweepSpec(cases=("0.9M/g_command",), failure_times_s=(1.0,))
    with pytest.raises(AttributeError):
        spec.limits = True  # type: ignore[misc]
