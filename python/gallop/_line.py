"""`gallop.Line`: a case read as a line of wires (several phases and shield
wires on the same towers, or a bundle modelled as its subconductors)."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from . import _gallop
from ._case import Modes, PathLike, Stability, Static, _scan_arguments
from ._table import Table


class LineStatic:
    """The static state of every wire, as `gallop static --json` reports a
    line: `phases` maps each wire's name to its `Static` (spans, supports);
    `kinds` each wire's kind ("phase" or "shield"); `clearances` is the
    table of every span's least clearances (m) between phases, phase to
    shield wire and phase to ground, with where they occur and the pass
    flag against `[clearance]`; `report` is the `--json` object itself."""

    def __init__(self, report: Dict[str, Any]):
        self.report = report
        self.title: str = report["title"]
        self.phases: Dict[str, Static] = {w["name"]: Static(w) for w in report["phases"]}
        self.kinds: Dict[str, str] = {w["name"]: w["kind"] for w in report["phases"]}
        self.clearances = Table(report["clearances"], {"distance": "m", "required": "m"})

    def __repr__(self) -> str:
        return f"LineStatic({self.title!r}: {len(self.phases)} wires, {self.clearances.rows} clearances)"


class Line:
    """A validated line (docs/phases.md, docs/bundles.md): read with
    `Line.from_toml(path)` or `Line.from_text(text)`. Any case file reads
    as a line; a single-conductor case is a line of one wire, whose reports
    take the line's shape (one entry in `phases`). The analyses are the
    command line's on a line, to the last bit: `static()`, `modes(count)`
    (with each mode's `phase` and its share per wire, `participation`,
    modes x wires) and `stability(speeds, ...)` (for a bundle as
    subconductors, at the case's ice angle only)."""

    def __init__(self, native: "_gallop.Line"):
        self._native = native

    @classmethod
    def from_toml(cls, path: PathLike) -> "Line":
        """Reads and validates the case file at `path`."""
        return cls(_gallop.Line.from_toml(os.fspath(path)))

    @classmethod
    def from_text(cls, text: str, label: str = "<text>") -> "Line":
        """Validates case text (TOML); `label` names it in messages."""
        return cls(_gallop.Line.from_text(text, label))

    @property
    def title(self) -> str:
        return self._native.title

    @property
    def wires(self) -> List[str]:
        """The wires' names, in the order of the reports."""
        return list(self._native.wires)

    @property
    def is_bundle(self) -> bool:
        """The case is a bundle modelled as its subconductors."""
        return bool(self._native.is_bundle)

    def static(self) -> LineStatic:
        """The static state of every wire and the clearances (`gallop static`)."""
        return LineStatic(json.loads(self._native.static_json()))

    def modes(self, count: int = 20) -> Modes:
        """The lowest `count` modes of the whole line (`gallop modes`); the
        table has each mode's `phase` (the wire with the largest share) and
        `participation` (modes x wires, each wire's share of the mode's
        kinetic energy)."""
        return Modes(self._native.modes(int(count)))

    def stability(
        self,
        speeds: Sequence[float],
        ice_angles_deg: Optional[Sequence[float]] = None,
        modes: int = 20,
        basis: int = 60,
    ) -> Stability:
        """The stability scan of the whole line (`gallop stability`), as
        `Case.stability`; the modes table has `phase` and `participation`,
        and `validity` is a list with one entry per wire."""
        return Stability(self._native.stability(*_scan_arguments(speeds, ice_angles_deg, modes, basis)))

    def __repr__(self) -> str:
        return f"Line({self.title!r}: {len(self.wires)} wires)"
