# Stubs of the native module (python/src/lib.rs). The public API is the
# annotated pure-Python layer (gallop/_case.py and beside it).
from typing import Any, Dict, List, Optional, Sequence, Tuple

__version__: str

class CaseError(ValueError):
    key: Optional[str]
    path: str
    message: str

class SolveError(RuntimeError): ...

class Case:
    @staticmethod
    def from_toml(path: str) -> Case: ...
    @staticmethod
    def from_text(text: str, label: str) -> Case: ...
    @staticmethod
    def from_json(json: str, label: str) -> Case: ...
    def with_parameter(self, column: str, value: float) -> Case: ...
    @property
    def title(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def label(self) -> str: ...
    def static_json(self) -> str: ...
    def modes(self, count: int) -> Dict[str, Any]: ...
    def stability(
        self,
        speeds: Sequence[float],
        thetas_deg: Optional[Sequence[float]] = None,
        modes: int = 20,
        basis: int = 60,
    ) -> Dict[str, Any]: ...
    def run(
        self,
        out: Optional[str] = None,
        csv: Optional[str] = None,
        starts: Optional[int] = None,
        fields: bool = False,
    ) -> Dict[str, Any]: ...

class Line:
    @staticmethod
    def from_toml(path: str) -> Line: ...
    @staticmethod
    def from_text(text: str, label: str) -> Line: ...
    @property
    def title(self) -> str: ...
    @property
    def wires(self) -> List[str]: ...
    @property
    def is_bundle(self) -> bool: ...
    def static_json(self) -> str: ...
    def modes(self, count: int) -> Dict[str, Any]: ...
    def stability(
        self,
        speeds: Sequence[float],
        thetas_deg: Optional[Sequence[float]] = None,
        modes: int = 20,
        basis: int = 60,
    ) -> Dict[str, Any]: ...

def sweep(
    case: Case,
    axes: List[Tuple[str, List[float]]],
    speeds: Optional[List[float]] = None,
    threads: int = 0,
    starts: Optional[int] = None,
) -> Tuple[List[str], Dict[str, List[Any]]]: ...
