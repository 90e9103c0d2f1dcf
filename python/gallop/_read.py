"""`gallop.read`: a result file of `gallop run`, `modes` or `stability`
(docs/output.md) back as nested dicts of numpy arrays."""

from __future__ import annotations

import os
from typing import Any, Dict, Union

import numpy as np


def _load(node: Any) -> Dict[str, Any]:
    import h5py

    out: Dict[str, Any] = {"attrs": {k: _value(v) for k, v in node.attrs.items()}}
    for name, item in node.items():
        if isinstance(item, h5py.Group):
            out[name] = _load(item)
        else:
            out[name] = _value(item[()])
    return out


def _value(v: Any) -> Any:
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray) and v.dtype.kind in "SO":
        return np.array([x.decode() if isinstance(x, bytes) else x for x in v.ravel()]).reshape(v.shape)
    return v


def read(path: Union[str, "os.PathLike[str]"]) -> Dict[str, Any]:
    """The whole HDF5 result file at `path`: groups as dicts, datasets as
    numpy arrays, attributes under "attrs" (`complete` says whether a run
    finished). Needs h5py (`pip install gallop[hdf5]`)."""
    try:
        import h5py
    except ImportError as e:  # pragma: no cover - depends on the install
        raise ImportError("gallop.read needs h5py: pip install h5py") from e
    with h5py.File(os.fspath(path), "r") as f:
        return _load(f)
