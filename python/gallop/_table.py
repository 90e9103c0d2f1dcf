"""Column tables: the per-span, per-support and per-mode lists of a report
as numpy arrays, one per field."""

from __future__ import annotations

import math
from typing import Any, Dict, Iterable, List, Mapping

import numpy as np


def _column(values: List[Any]) -> np.ndarray:
    """One field over the rows: float64 (NaN where the report has null),
    int64, bool, or str, as the values are."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present) and len(present) == len(values):
        return np.array(values, dtype=bool)
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present) and len(
        present
    ) == len(values):
        return np.array(values, dtype=np.int64)
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return np.array([math.nan if v is None else float(v) for v in values], dtype=np.float64)
    if all(isinstance(v, (list, tuple)) for v in present) and len(present) == len(values):
        return np.array(values, dtype=np.float64)
    return np.array(["" if v is None else str(v) for v in values], dtype=str)


def _flatten(row: Mapping[str, Any], prefix: str = "") -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for key, value in row.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(_flatten(value, name + "_"))
        else:
            out[name] = value
    return out


class Table(Mapping[str, np.ndarray]):
    """Rows of a report as one array per field (`table.sag`, `table["sag"]`);
    nested fields are joined with `_` (`ellipse_major`). Missing numbers
    (`null` in `--json`) are NaN. `units[name]` is each field's unit."""

    def __init__(self, rows: Iterable[Mapping[str, Any]], units: Mapping[str, str]):
        flat = [_flatten(r) for r in rows]
        names: List[str] = []
        for r in flat:
            names.extend(k for k in r if k not in names)
        self._columns = {k: _column([r.get(k) for r in flat]) for k in names}
        self._rows = len(flat)
        self.units = {k: units.get(k, "") for k in names}

    def __getitem__(self, name: str) -> np.ndarray:
        return self._columns[name]

    def __getattr__(self, name: str) -> np.ndarray:
        try:
            return self.__dict__["_columns"][name]
        except KeyError:
            raise AttributeError(name) from None

    def __iter__(self):
        return iter(self._columns)

    def __len__(self) -> int:
        return len(self._columns)

    @property
    def rows(self) -> int:
        """How many rows (spans, supports, modes) the table has."""
        return self._rows

    def __repr__(self) -> str:
        return f"Table({self._rows} rows: {', '.join(self._columns)})"
