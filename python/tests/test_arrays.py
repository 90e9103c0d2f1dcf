"""The documented shapes and dtypes, and the histories against the run's own
report."""

import numpy as np

import gallop
from conftest import THREE_SPAN


def test_static_tables():
    s = gallop.Case.from_toml(THREE_SPAN).static()
    assert s.spans.horizontal_tension.dtype == np.float64
    assert s.spans.horizontal_tension.shape == (3,)
    assert s.spans.iced.dtype == bool and list(s.spans.iced) == [False, True, False]
    assert s.spans.index.dtype == np.int64
    assert s.supports.kind.dtype.kind == "U" and s.supports.x.shape == (4,)
    assert s.spans.units["horizontal_tension"] == "N"
    assert set(s.spans) <= set(gallop.UNITS["static.spans"])


def test_modes_arrays_and_dof_map():
    m = gallop.Case.from_toml(THREE_SPAN).modes(8)
    n = len(m.dof_node)
    assert m.shapes.shape == (n, 8) and m.shapes.dtype == np.float64
    assert m.frequency.shape == (8,) and m.family.dtype.kind == "U"
    assert m.dof_direction.shape == (n, 3)
    np.testing.assert_allclose(np.linalg.norm(m.dof_direction, axis=1), 1.0, rtol=1e-12)
    assert m.node_position.shape[1] == 3 and m.dof_node.max() < m.node_position.shape[0]
    assert m.nodal_shape(0).shape == m.node_position.shape
    # 598 DOFs: the README's worked example.
    assert n == 598


def test_stability_arrays():
    s = gallop.Case.from_toml(THREE_SPAN).stability([0.0, 5.0, 10.0], modes=6, basis=20)
    for a in (s.damping_ratio, s.growth_rate, s.damped_omega):
        assert a.shape == (6, 3) and a.dtype == np.float64
    assert s.unstable_ranges_deg.shape[1] == 2
    assert s.map_onset_speed is None


def test_run_histories_agree_with_the_report():
    r = gallop.Case.from_toml(THREE_SPAN).run(fields=True)
    n = len(r.t)
    assert r.t.dtype == np.float64 and np.all(np.diff(r.t) > 0)
    assert r.t[-1] == r.time
    assert r.monitor_displacement.shape == (n, 3, 3)
    assert r.tension_added.shape == (n, 3)
    assert r.reactions.shape == (n, 4, 3)
    assert r.displacement.shape[0] == n and r.displacement.shape[2] == 3
    # The samples lie inside the extremes the report takes over every step:
    # each span's envelope (all its nodes) and each support's reaction.
    for j in range(3):
        assert r.monitor_displacement[:, j, 2].max() <= r.spans.max_up[j] + 1e-12
        assert -r.monitor_displacement[:, j, 2].min() <= r.spans.max_down[j] + 1e-12
    for k, support in enumerate(r.report["supports"]):
        assert np.all(r.reactions[:, k, :].max(axis=0) <= np.array(support["max"]) + 1e-9)
        assert np.all(r.reactions[:, k, :].min(axis=0) >= np.array(support["min"]) - 1e-9)
    assert r.monitors.vertical_peak_to_peak.shape == (3,)
