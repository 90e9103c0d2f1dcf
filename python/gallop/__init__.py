"""gallop: galloping of overhead transmission-line conductors, as a Python
module.

The physics is the gallop crate's (the same code the `gallop` command line
runs; a report here equals `--json` to the last bit):

>>> import gallop
>>> case = gallop.Case.from_toml("meshes/three-span-section.toml")
>>> case.static().spans.horizontal_tension          # N, per span
>>> case.modes(8).frequency                          # Hz
>>> case.stability(np.arange(0, 30.5, 0.5)).modes.onset_speed   # m/s
>>> run = case.with_(wind_speed=12.0).run(out="results.h5")
>>> table = gallop.sweep(case, {"wind_speed": [6, 8], "ice_angle_deg": [0, 10]}, threads=2)
>>> line = gallop.Line.from_toml("meshes/lines/three-phase-vertical.toml")
>>> line.static().clearances.distance                # m, per span and pair

Units: SI everywhere, angles in degrees only where a name ends in `_deg`;
x along the line, y across it (downwind), z up. Every field's unit:
`gallop.UNITS` and each table's `.units`. Long calls release the GIL, and
Ctrl-C raises KeyboardInterrupt (a run stops at its next sample).
"""

from ._gallop import CaseError, SolveError, __version__
from ._case import PARAMETERS, Case, Modes, Run, Stability, Static
from ._line import Line, LineStatic
from ._sweep import sweep
from ._read import read
from ._table import Table
from .units import UNITS

__all__ = [
    "Case",
    "CaseError",
    "Line",
    "LineStatic",
    "Modes",
    "PARAMETERS",
    "Run",
    "SolveError",
    "Stability",
    "Static",
    "Table",
    "UNITS",
    "__version__",
    "read",
    "sweep",
]
