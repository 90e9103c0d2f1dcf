"""`gallop.Line` against the CLI's `--json` on the shipped lines (several
phases with a shield wire, with and without interphase spacers) and on the
bundle modelled as its subconductors: the same Rust functions run, so the
reports agree to the last bit."""

import numpy as np
import pytest

import gallop
from conftest import LINES, SUBCONDUCTORS, THREE_SPAN, cli_json

WITH_WIRES = LINES + [SUBCONDUCTORS]


@pytest.mark.parametrize("path", WITH_WIRES, ids=lambda p: p.name)
def test_static_equals_cli(path):
    s = gallop.Line.from_toml(path).static()
    assert s.report == cli_json("static", path)
    assert list(s.phases) == gallop.Line.from_toml(path).wires


@pytest.mark.parametrize("path", WITH_WIRES, ids=lambda p: p.name)
def test_modes_equal_cli_with_shares_per_wire(path):
    line = gallop.Line.from_toml(path)
    m = line.modes(6)
    assert m.report == cli_json("modes", path, "--count", 6)
    shares = m.table["participation"]
    assert shares.shape == (6, len(line.wires))
    np.testing.assert_allclose(shares.sum(axis=1), 1.0, rtol=1e-12)
    # Each mode's phase is the wire with the largest share.
    assert list(m.table["phase"]) == [line.wires[k] for k in shares.argmax(axis=1)]


def test_stability_of_a_line_equals_cli():
    path = LINES[0]
    s = gallop.Line.from_toml(path).stability([0, 4, 8], modes=6, basis=18)
    assert s.report == cli_json("stability", path, "--wind", "0:8:4", "--modes", 6, "--basis", 18)
    assert s.damping_ratio.shape == (6, 3)
    np.testing.assert_array_equal(s.damping_ratio.min(axis=1), s.modes.min_damping_ratio)


def test_the_subconductor_bundle_scan_names_what_it_misses():
    """The shipped subconductor case has no wind: its scan is refused naming
    the table, as the CLI refuses it; the ice-angle map is not built for it."""
    line = gallop.Line.from_toml(SUBCONDUCTORS)
    assert line.is_bundle
    with pytest.raises(gallop.CaseError, match="wind"):
        line.stability([0, 5])
    with pytest.raises(ValueError, match="--theta"):
        line.stability([0, 5], ice_angles_deg=[0, 10])


def test_a_single_conductor_case_is_a_line_of_one_wire():
    """The one wire's static report is the section's (`Case.static`) with
    its name and kind beside it."""
    line = gallop.Line.from_toml(THREE_SPAN)
    assert len(line.wires) == 1 and not line.is_bundle
    wire = line.static().report["phases"][0]
    section = gallop.Case.from_toml(THREE_SPAN).static().report
    assert {k: v for k, v in wire.items() if k not in ("name", "kind")} == section


def test_bad_speeds_are_refused_before_any_work():
    line = gallop.Line.from_toml(LINES[0])
    with pytest.raises(ValueError, match="ascending"):
        line.stability([4, 2])
