"""`gallop.Case` and the results of its analyses."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Mapping, Optional, Sequence, Union

import numpy as np

from . import _gallop
from ._table import Table
from .units import UNITS

PathLike = Union[str, "os.PathLike[str]"]

#: `Case.with_` keyword → the sweep parameter it sets (a sweep table's column).
PARAMETERS: Dict[str, str] = {
    "wind_speed": "wind_speed_m_s",
    "ice_angle_deg": "ice_angle_deg",
    "incidence_deg": "incidence_deg",
    "damping_ratio": "damping_ratio",
    "ice_thickness": "ice_thickness_m",
    "pendulum_mass": "pendulum_mass_kg",
    "pendulum_position": "pendulum_position",
    "pendulum_count": "pendulum_count",
}


def _plain(value: Any) -> Any:
    """numpy scalars and arrays in a case dict as the JSON numbers and lists
    they hold."""
    if isinstance(value, (np.generic, np.ndarray)):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not a case value (numbers, strings, booleans, lists, tables)")


def _scan_arguments(
    speeds: Sequence[float], ice_angles_deg: Optional[Sequence[float]], modes: int, basis: int
) -> tuple:
    """A stability scan's arguments, checked as `gallop stability` checks
    its options."""
    speeds = [float(u) for u in speeds]
    if not speeds:
        raise ValueError("speeds: give at least one wind speed")
    if any(u < 0 for u in speeds):
        raise ValueError("speeds: wind speeds must not be negative")
    if any(b <= a for a, b in zip(speeds, speeds[1:])):
        raise ValueError("speeds: wind speeds must be ascending")
    if basis < modes:
        raise ValueError(f"basis {basis} is smaller than modes {modes}")
    thetas = None if ice_angles_deg is None else [float(t) for t in ice_angles_deg]
    return speeds, thetas, int(modes), int(basis)


class Static:
    """The static state, as `gallop static --json` reports it.

    `spans` and `supports` are tables (one numpy array per field, units in
    `.units`); `report` is the `--json` object itself.
    """

    def __init__(self, report: Dict[str, Any]):
        self.report = report
        self.title: str = report["title"]
        self.iterations: int = report["iterations"]
        self.spans = Table(report["spans"], UNITS["static.spans"])
        self.supports = Table(report["supports"], UNITS["static.supports"])

    def __repr__(self) -> str:
        return f"Static({self.title!r}: {self.spans.rows} spans, {self.supports.rows} supports)"


class Modes:
    """The lowest natural modes, as `gallop modes --json` reports them.

    Per mode (arrays of length `count`): `omega` (rad/s), `frequency` (Hz),
    `family`, `symmetry`, `span` (1-based), `modal_mass` (kg),
    `damping_ratio` (1). `shapes` (float64, DOFs x count) are the
    mass-normalised shapes; the DOF map: `dof_node` (int64, DOFs),
    `dof_kind` (str, DOFs), `dof_direction` (float64, DOFs x 3, the unit
    vector along which each DOF moves its node) and `node_position`
    (float64, nodes x 3, m). The displacement of node k in mode j is the
    sum of `shapes[i, j] * dof_direction[i]` over the DOFs i of node k.
    """

    def __init__(self, raw: Dict[str, Any]):
        self.report = json.loads(raw["json"])
        table = Table(self.report["modes"], UNITS["modes"])
        self.table = table
        self.index: np.ndarray = table["index"]
        self.omega: np.ndarray = table["omega"]
        self.frequency: np.ndarray = table["frequency"]
        self.family: np.ndarray = table["family"]
        self.symmetry: np.ndarray = table["symmetry"]
        self.span: np.ndarray = table["span"]
        self.modal_mass: np.ndarray = table["modal_mass"]
        self.damping_ratio: np.ndarray = table["damping_ratio"]
        self.shapes: np.ndarray = raw["shapes"]
        self.dof_node: np.ndarray = raw["dof_node"]
        self.dof_kind: np.ndarray = np.array(raw["dof_kind"], dtype=str)
        self.dof_direction: np.ndarray = raw["dof_direction"]
        self.node_position: np.ndarray = raw["node_position"]
        self.units = UNITS["modes"]

    def nodal_shape(self, mode: int) -> np.ndarray:
        """Mode `mode`'s (0-based) displacement of every node, nodes x 3
        (global x, y, z; zero at held nodes)."""
        out = np.zeros_like(self.node_position)
        np.add.at(out, self.dof_node, self.shapes[:, mode, None] * self.dof_direction)
        return out

    def __len__(self) -> int:
        return len(self.omega)

    def __repr__(self) -> str:
        return f"Modes({len(self)} modes of {self.shapes.shape[0]} DOFs)"


class Stability:
    """A stability scan, as `gallop stability --json` reports it.

    `modes` is the table of the followed modes (`onset_speed` NaN where
    stable over the range); `wind_speed` (m/s) the scanned speeds;
    `damping_ratio`, `growth_rate` (1/s) and `damped_omega` (rad/s) are
    float64 arrays modes x speeds; `den_hartog_angle_deg` and
    `den_hartog_coefficient` the Den Hartog chart; `unstable_ranges_deg`
    (k x 2); with ice angles, `map_theta_deg` and `map_onset_speed`
    (angles x modes, NaN: stable).
    """

    def __init__(self, raw: Dict[str, Any]):
        r = json.loads(raw["json"])
        self.report = r
        self.title: str = r["title"]
        self.theta_deg: float = r["theta_deg"]
        self.mean_angle_deg: float = r["mean_angle_deg"]
        self.wind_speed = np.array(r["wind_speeds"], dtype=np.float64)
        self.modes = Table(r["modes"], UNITS["stability.modes"])
        self.damping_ratio: np.ndarray = raw["damping_ratio"]
        self.growth_rate: np.ndarray = raw["growth_rate"]
        self.damped_omega: np.ndarray = raw["damped_omega"]
        # A line's report gives the unstable ranges only, not the chart.
        chart = Table(r.get("den_hartog", []), {})
        self.den_hartog_angle_deg: np.ndarray = chart.get("angle_deg", np.empty(0))
        self.den_hartog_coefficient: np.ndarray = chart.get("coefficient", np.empty(0))
        self.unstable_ranges_deg = np.array(r["unstable_ranges_deg"], dtype=np.float64).reshape(-1, 2)
        self.validity: Dict[str, Any] = r["validity"]
        self.map_theta_deg: Optional[np.ndarray] = None
        self.map_onset_speed: Optional[np.ndarray] = None
        if "map" in r:
            self.map_theta_deg = np.array([p["theta_deg"] for p in r["map"]], dtype=np.float64)
            self.map_onset_speed = np.array(
                [[np.nan if m["onset_speed"] is None else m["onset_speed"] for m in p["modes"]] for p in r["map"]],
                dtype=np.float64,
            ).reshape(len(r["map"]), -1)
        self.units = UNITS["stability.curves"]

    @property
    def onset_speed(self) -> float:
        """m/s, the lowest onset of any followed mode; NaN if none gallops."""
        onsets = self.modes["onset_speed"]
        return float(np.nanmin(onsets)) if np.isfinite(onsets).any() else float("nan")

    def __repr__(self) -> str:
        return f"Stability({self.title!r}: {self.modes.rows} modes, {len(self.wind_speed)} speeds, onset {self.onset_speed:.3g} m/s)"


class Run:
    """A transient, as `gallop run --json` reports it, with its time
    histories.

    Tables: `monitors` (the mid-spans, then the case's `[[monitor]]`s:
    orbit metrics, NaN where a monitor did not oscillate), `spans` (each
    span's envelope), `supports` (reaction extremes). Scalars: `max_tension`
    (N), `steps`, `dt` (s), `time` (s), `complete`, `failure`, `validity`.
    Histories (float64, one row per output sample): `t` (s),
    `monitor_displacement` (samples x monitors x 3, m, global x, y, z from
    the static state), `tension_added` (samples x spans, N), `reactions`
    (samples x supports x 3, N, force on the support) and, with
    `fields=True`, `displacement` (samples x nodes x 3, m).
    """

    def __init__(self, raw: Dict[str, Any]):
        if raw["json"] is None:
            raise _gallop.SolveError(raw["failure"] or "the run failed before its first step")
        r = json.loads(raw["json"])
        self.report = r
        self.title: str = r["title"]
        self.monitors = Table(r["monitors"], UNITS["run.monitors"])
        self.spans = Table(r["spans"], UNITS["run.spans"])
        self.supports = Table(r["supports"], UNITS["run.supports"])
        self.max_tension: float = r["max_tension"]
        self.max_tension_per_span = np.array(r["max_tension_per_span"], dtype=np.float64)
        self.steps: int = r["steps"]
        self.dt: float = r["dt"]
        self.time: float = r["time"]
        self.complete: bool = r["complete"]
        self.failure: Optional[str] = r["failure"]
        self.validity: Dict[str, Any] = r["validity"]
        self.t: np.ndarray = raw["time"]
        self.monitor_labels = list(raw["monitor_labels"])
        self.monitor_displacement: np.ndarray = raw["monitor_displacement"]
        self.tension_added: np.ndarray = raw["tension_added"]
        self.reactions: np.ndarray = raw["reactions"]
        self.displacement: Optional[np.ndarray] = raw.get("displacement")
        self.units = UNITS["run.history"]

    def __repr__(self) -> str:
        state = "complete" if self.complete else f"stopped: {self.failure}"
        return f"Run({self.title!r}: {self.steps} steps of {self.dt} s, {state})"


class Case:
    """A validated case (a case file's content, docs/case-format.md).

    Build one with `Case.from_toml(path)`, `Case.from_text(text)` or
    `Case.from_dict(d)`; a case the model refuses raises `gallop.CaseError`
    with the key path (`err.key`, e.g. "conductor.ea") and the message the
    command line prints. Cases are immutable: `case.with_(wind_speed=12.0)`
    returns a changed copy.
    """

    def __init__(self, native: "_gallop.Case"):
        self._native = native

    @classmethod
    def from_toml(cls, path: PathLike) -> "Case":
        """Reads and validates a case file."""
        return cls(_gallop.Case.from_toml(os.fspath(path)))

    @classmethod
    def from_text(cls, text: str, label: str = "<text>") -> "Case":
        """Validates case text (TOML); `label` names it in messages and is
        the path relative file names (`[aero] table`) are found from."""
        return cls(_gallop.Case.from_text(text, label))

    @classmethod
    def from_dict(cls, tables: Mapping[str, Any], label: str = "<dict>") -> "Case":
        """Validates a case given as nested dicts and lists, the tables of a
        case file (`{"title": ..., "conductor": {"ea": 1e8, ...}, "support":
        [...]}`); `label` names it in messages and is the path relative
        file names (`[aero] table`) are found from, as a case file's own
        path is."""
        return cls(_gallop.Case.from_json(json.dumps(tables, default=_plain), label))

    def with_(self, **parameters: float) -> "Case":
        """A copy with sweep parameters changed, as `gallop sweep` changes
        them: `wind_speed` (m/s), `ice_angle_deg`, `incidence_deg`,
        `damping_ratio` (1), `ice_thickness` (m, radial), `pendulum_mass`
        (kg) and `pendulum_position` (fraction of its span) of the first
        `[[pendulum]]`, and `pendulum_count` (n copies of the first
        `[[pendulum]]` at k/(n + 1) of its span, replacing every one)."""
        native = self._native
        for name, value in parameters.items():
            if name not in PARAMETERS:
                raise TypeError(f"with_() got an unknown parameter {name!r} (one of {', '.join(PARAMETERS)})")
            native = native.with_parameter(PARAMETERS[name], float(value))
        return Case(native)

    @property
    def title(self) -> str:
        return self._native.title

    @property
    def source(self) -> str:
        """The case text (TOML)."""
        return self._native.source

    def static(self) -> Static:
        """The static state (`gallop static`)."""
        return Static(json.loads(self._native.static_json()))

    def modes(self, count: int = 20) -> Modes:
        """The lowest `count` natural modes (`gallop modes --count`)."""
        return Modes(self._native.modes(int(count)))

    def stability(
        self,
        speeds: Sequence[float],
        ice_angles_deg: Optional[Sequence[float]] = None,
        modes: int = 20,
        basis: int = 60,
    ) -> Stability:
        """The damping of the lowest `modes` modes at each mean wind speed
        in `speeds` (m/s, ascending, not negative), statics re-solved at
        each (`gallop stability`); with `ice_angles_deg`, the onset map over
        those ice angles too (`--theta`)."""
        return Stability(self._native.stability(*_scan_arguments(speeds, ice_angles_deg, modes, basis)))

    def run(
        self,
        out: Optional[PathLike] = None,
        csv: Optional[PathLike] = None,
        starts: Optional[int] = None,
        fields: bool = False,
    ) -> Run:
        """The galloping transient (`gallop run`): writes the HDF5 result
        file `out` (with its XDMF sidecar) and the CSV histories into the
        directory `csv` as the command line does; `starts` runs K initial
        shapes and reports the worst; `fields` keeps every node's
        displacement at every sample in memory. Releases the GIL; Ctrl-C
        stops it at the next sample (files marked incomplete) and raises
        KeyboardInterrupt. A run that stops early (divergence) returns with
        `complete` False and `failure` set."""
        return Run(
            self._native.run(
                None if out is None else os.fspath(out),
                None if csv is None else os.fspath(csv),
                starts,
                bool(fields),
            )
        )

    def __repr__(self) -> str:
        return f"Case({self.title!r})"
