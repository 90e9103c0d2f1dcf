"""`gallop.sweep`: a grid of cases on rayon's pool, as `gallop sweep`."""

from __future__ import annotations

from typing import Dict, Mapping, Optional, Sequence

import numpy as np

from . import _gallop
from ._case import PARAMETERS, Case


def sweep(
    case: Case,
    grid: Mapping[str, Sequence[float]],
    threads: Optional[int] = None,
    speeds: Optional[Sequence[float]] = None,
    starts: Optional[int] = None,
) -> Dict[str, np.ndarray]:
    """Every combination of the values in `grid` (keys as `Case.with_`
    takes them: `wind_speed`, `ice_angle_deg`, `incidence_deg`,
    `damping_ratio`, `ice_thickness`), each an independent run (or, with
    `speeds`, a stability scan over those wind speeds), on `threads`
    threads (None: one per core). Returns the table of `gallop sweep` as a
    dict of equal-length arrays in its column order: `case` (int64), the
    axes (float64, the table's units), `status` and `reason` (str), the
    results (float64, NaN where a case has no value). A failing case is a
    row with its reason, not an exception. Releases the GIL; Ctrl-C skips
    the cases not started and raises KeyboardInterrupt.
    """
    axes = []
    for name, values in grid.items():
        if name not in PARAMETERS:
            raise TypeError(f"sweep() got an unknown parameter {name!r} (one of {', '.join(PARAMETERS)})")
        axes.append((PARAMETERS[name], [float(v) for v in values]))
    if threads is not None and threads < 1:
        raise ValueError(f"threads {threads}: at least 1")
    columns, values = _gallop.sweep(
        case._native,
        axes,
        None if speeds is None else [float(u) for u in speeds],
        0 if threads is None else int(threads),
        starts,
    )
    out: Dict[str, np.ndarray] = {}
    for name in columns:
        column = values[name]
        if all(isinstance(v, int) for v in column):
            out[name] = np.array(column, dtype=np.int64)
        elif all(v is None or isinstance(v, float) for v in column):
            out[name] = np.array([np.nan if v is None else v for v in column], dtype=np.float64)
        else:
            out[name] = np.array(column, dtype=str)
    return out
