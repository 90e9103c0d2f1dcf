"""Every API call against the CLI's `--json` on the shipped cases: the same
Rust functions run, so the numbers agree to the last bit (dict equality of
floats is exact equality)."""

import math

import numpy as np
import pytest

import gallop
from conftest import SHIPPED, SUBCONDUCTORS, THREE_SPAN, cli_json


def test_the_subconductor_model_is_refused_naming_its_key():
    assert SUBCONDUCTORS.exists()
    with pytest.raises(gallop.CaseError, match="conductor.bundle.model"):
        gallop.Case.from_toml(SUBCONDUCTORS)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_static_equals_cli(path):
    s = gallop.Case.from_toml(path).static()
    assert s.report == cli_json("static", path)
    assert s.spans.rows == len(s.report["spans"])


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_modes_equal_cli(path):
    m = gallop.Case.from_toml(path).modes(6)
    assert m.report == cli_json("modes", path, "--count", 6)


def test_stability_equals_cli_and_curves_match_report():
    speeds = np.arange(0.0, 30.0 + 1e-9, 0.5)
    s = gallop.Case.from_toml(THREE_SPAN).stability(speeds)
    assert s.report == cli_json("stability", THREE_SPAN, "--wind", "0:30:0.5")
    # The curves are the scan the report's minima come from.
    np.testing.assert_array_equal(s.damping_ratio.min(axis=1), s.modes.min_damping_ratio)
    assert math.isclose(s.onset_speed, 3.17, abs_tol=0.01)  # README's worked example


def test_stability_map_equals_cli():
    s = gallop.Case.from_toml(THREE_SPAN).stability([0, 5, 10, 15], ice_angles_deg=[0, 30], modes=8, basis=24)
    assert s.report == cli_json(
        "stability", THREE_SPAN, "--wind", "0:15:5", "--theta", "0:30:30", "--modes", 8, "--basis", 24
    )
    assert s.map_onset_speed.shape == (2, 8)


def test_run_equals_cli_and_writes_the_same_file(tmp_path):
    out = tmp_path / "module.h5"
    r = gallop.Case.from_toml(THREE_SPAN).run(out=out)
    assert r.report == cli_json("run", THREE_SPAN, "--quiet")
    data = gallop.read(out)
    assert data["attrs"]["complete"] in (1, True)
    tr = data["transient"]
    assert float(tr["attrs"]["max_tension"]) == r.max_tension
    # The histories are the samples the CLI's writer stores, bit for bit.
    np.testing.assert_array_equal(tr["time"], r.t)
    np.testing.assert_array_equal(np.ravel(tr["support_reaction"]), r.reactions.ravel())
    np.testing.assert_array_equal(np.ravel(tr["monitors"]["displacement"]), r.monitor_displacement.ravel())
    np.testing.assert_array_equal(np.ravel(tr["span_added_tension"]), r.tension_added.ravel())


def test_with_equals_an_edited_case_file(tmp_path):
    """`with_` changes the case as `gallop sweep` does; the CLI on the same
    values written into the file agrees."""
    text = THREE_SPAN.read_text()
    assert "speed = 15.0" in text and "angle_deg = 10.0" in text
    edited = tmp_path / "edited.toml"
    edited.write_text(
        text.replace("speed = 15.0", "speed = 11.0")
        .replace("angle_deg = 10.0", "angle_deg = 25.0")
        .replace('table = "aero/', f'table = "{THREE_SPAN.parent}/aero/')
    )
    mine = gallop.Case.from_toml(THREE_SPAN).with_(wind_speed=11.0, ice_angle_deg=25.0).static().report
    assert mine == cli_json("static", edited)


def test_from_dict_equals_from_toml():
    import tomllib

    tables = tomllib.loads(THREE_SPAN.read_text())
    # The label says where relative paths (the [aero] table) are found from.
    tables["tension"]["horizontal"] = np.float64(tables["tension"]["horizontal"])
    a = gallop.Case.from_dict(tables, label=str(THREE_SPAN)).static().report
    b = gallop.Case.from_toml(THREE_SPAN).static().report
    assert a == b
