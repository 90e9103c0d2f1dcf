#!/usr/bin/env python3
"""Check a gallop results file with real readers: h5py for the HDF5 file,
meshio for its XDMF sidecar.

    python3 tests/python/check_results.py RESULTS.h5 SUMMARY.json

SUMMARY.json describes what the file must hold (docs/output.md lists the
keys); every key but "nodes" is optional. Exits non-zero with a message on
the first mismatch.
"""

import json
import math
import pathlib
import sys
import xml.etree.ElementTree as ET

import h5py
import meshio
import numpy as np

REL = 1e-12


def fail(msg):
    print(f"check_results: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def expect(cond, msg):
    if not cond:
        fail(msg)


def close(a, b, what, rel=REL):
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    expect(a.shape == b.shape, f"{what}: shape {a.shape} != {b.shape}")
    scale = max(1.0, float(np.max(np.abs(b))) if b.size else 1.0)
    err = float(np.max(np.abs(a - b))) if a.size else 0.0
    expect(err <= rel * scale, f"{what}: {a} != {b} (error {err:.3e})")


def field(ds):
    """A per-step dataset as [t x row_shape]: the file stores it flattened."""
    row = tuple(int(x) for x in ds.attrs["row_shape"])
    return ds[()].reshape((-1,) + row)


def check_units(f):
    """Every dataset opens, reads whole and has str units and description."""
    count = 0

    def visit(name, obj):
        nonlocal count
        if isinstance(obj, h5py.Dataset):
            for key in ("units", "description"):
                value = obj.attrs.get(key)
                expect(isinstance(value, str) and value, f"/{name}: attribute {key} is {value!r}, not a str")
            expect(obj[()].shape == obj.shape, f"/{name}: read {obj[()].shape}, shape {obj.shape}")
            count += 1

    f.visititems(visit)
    return count


def array_kind(items):
    """The kind of a JSON array stored as one attribute, or None (a group)."""
    if any(isinstance(x, (int, float)) and not isinstance(x, bool) for x in items) and all(
            x is None or (isinstance(x, (int, float)) and not isinstance(x, bool)) for x in items):
        return "number"
    if items and all(isinstance(x, str) for x in items):
        return "string"
    if items and all(isinstance(x, bool) for x in items):
        return "bool"
    return None


def check_member(group, key, value, where):
    """`group` holds the JSON `value` under `key` as docs/output.md maps it."""
    key = key.replace("/", "_")
    what = f"{where}/{key}"
    if value is None:
        expect(key not in group.attrs and key not in group, f"{what}: null must be absent")
    elif isinstance(value, dict):
        expect(isinstance(group.get(key), h5py.Group), f"{what}: not a group")
        sub = group[key]
        present = {k.replace("/", "_") for k, v in value.items() if v is not None}
        held = set(sub.attrs) | set(sub)
        expect(held == present, f"{what}: holds {sorted(held)}, the JSON {sorted(present)}")
        for k, v in value.items():
            check_member(sub, k, v, what)
    elif isinstance(value, list) and array_kind(value) is None:
        expect(isinstance(group.get(key), h5py.Group), f"{what}: not a group")
        width = len(str(len(value) - 1)) if value else 1
        expect(len(group[key]) + len(group[key].attrs) == sum(v is not None for v in value),
               f"{what}: {len(group[key])} members for {len(value)} items")
        for i, v in enumerate(value):
            check_member(group[key], f"{i:0{width}d}", v, what)
    else:
        expect(key in group.attrs, f"{what}: no attribute")
        got = group.attrs[key]
        kind = array_kind(value) if isinstance(value, list) else None
        if kind == "number":
            want = np.array([np.nan if x is None else x for x in value], dtype=float)
            expect(np.array_equal(np.asarray(got, dtype=float), want, equal_nan=True), f"{what}: {got} != {value}")
        elif kind == "string":
            expect([str(x) for x in got] == value and all(isinstance(x, str) for x in got), f"{what}: {got!r}")
        elif kind == "bool":
            expect([int(x) for x in got] == [int(x) for x in value], f"{what}: {got} != {value}")
        elif isinstance(value, str):
            expect(isinstance(got, str) and got == value, f"{what}: {got!r} != {value!r}")
        elif isinstance(value, bool):
            expect(int(got) == int(value), f"{what}: {got} != {value}")
        elif isinstance(value, int):
            expect(np.issubdtype(np.asarray(got).dtype, np.integer) and int(got) == value, f"{what}: {got!r} != {value}")
        else:
            expect(float(got) == value, f"{what}: {got!r} != {value}")


def check_summary(f, expected):
    """/transient/summary holds `expected`: as JSON text and as a tree."""
    expect("summary" in f["transient"], "no /transient/summary")
    g = f["transient/summary"]
    expect(json.loads(g.attrs["json"]) == expected, "/transient/summary json != the run's summary")
    for key, value in expected.items():
        check_member(g, key, value, "/transient/summary")
    present = {k for k, v in expected.items() if v is not None} | {"json"}
    expect(set(g.attrs) | set(g) == present, f"/transient/summary holds {sorted(set(g.attrs) | set(g))}")


class HyperSlabReader(meshio.xdmf.TimeSeriesReader):
    """meshio's TimeSeriesReader reads Format="HDF" items whole; gallop's
    sidecar addresses each step as a hyperslab of one dataset in the form
    ParaView's XDMF3 reader takes, "file.h5:/path|start:stride:count:dims".
    Resolve that form here and leave everything else to meshio."""

    def _read_data_item(self, data_item):
        text = data_item.text.strip()
        if data_item.get("Format") != "HDF" or "|" not in text:
            return super()._read_data_item(data_item)
        location, selection = text.split("|")
        start, stride, count, space = (np.array(part.split(), dtype=np.int64) for part in selection.split(":"))
        whole = ET.Element("DataItem", dict(data_item.attrib, Dimensions=" ".join(map(str, space))))
        whole.text = location
        data = super()._read_data_item(whole)
        expect(data.shape == tuple(space), f"{location}: shape {data.shape}, the XDMF says {tuple(space)}")
        index = tuple(slice(s, s + c * st, st) for s, st, c in zip(start, stride, count))
        dims = [int(d) for d in data_item.get("Dimensions").split()]
        return data[index].reshape(dims)


def check_mesh(points, cells, f, what):
    close(points, f["mesh/nodes"][()], f"{what} points")
    expect(len(cells) == 1 and cells[0].type == "line", f"{what} cells {cells}")
    expect(np.array_equal(cells[0].data, f["mesh/elements"][()]), f"{what} line cells != /mesh/elements")


def check_steps(reader, f, steps, what):
    """`reader` (a TimeSeriesReader) gives the results file's fields at `steps`."""
    time = f["transient/time"][()]
    expect(reader.num_steps == len(time), f"{what} has {reader.num_steps} steps, the file {len(time)}")
    disp = field(f["transient/displacement"])
    vel = field(f["transient/velocity"])
    tens = field(f["transient/element_added_tension"])
    for k in steps:
        t, point_data, cell_data = reader.read_data(k)
        close(t, time[k], f"{what} time of step {k}")
        close(point_data["displacement"], disp[k], f"{what} displacement of step {k}")
        close(point_data["velocity"], vel[k], f"{what} velocity of step {k}")
        close(cell_data["added_tension"][0], tens[k], f"{what} tension of step {k}")


def check_xdmf(xdmf, f):
    root = ET.parse(xdmf).getroot()
    for topo in root.iter("Topology"):
        expect(topo.get("TopologyType") != "Polyline" or topo.get("NodesPerElement") == "2",
               "a Polyline topology without NodesPerElement=\"2\" makes ParaView abort")
    if "transient" in f:
        with HyperSlabReader(xdmf) as reader:
            check_mesh(*reader.read_points_cells(), f, "XDMF")
            steps = reader.num_steps
            check_steps(reader, f, sorted({0, steps // 2, steps - 1}), "XDMF")
        series = xdmf.with_name(xdmf.stem + ".meshio.xdmf")
        if series.exists():
            # meshio's own reader, unchanged, on the meshio series: every step.
            with meshio.xdmf.TimeSeriesReader(series) as reader:
                check_mesh(*reader.read_points_cells(), f, "meshio series")
                check_steps(reader, f, range(steps), "meshio series")
        return steps
    # A modes file: one grid, which meshio.read takes as it is.
    mesh = meshio.read(xdmf)
    check_mesh(mesh.points, mesh.cells, f, "XDMF modes")
    shapes = f["modes/shapes"][()]
    freq = f["modes/frequency"][()]
    expect(len(mesh.point_data) == shapes.shape[0], f"XDMF modes: {list(mesh.point_data)}")
    for k in range(shapes.shape[0]):
        name = f"mode {k + 1} ({freq[k]:.4f} Hz)"
        expect(name in mesh.point_data, f"XDMF modes: no {name!r} among {list(mesh.point_data)}")
        close(mesh.point_data[name], shapes[k], f"XDMF shape of mode {k + 1}")
        close(f[f"modes/shape_{k + 1}"][()], shapes[k], f"/modes/shape_{k + 1}")
    return shapes.shape[0]


def main():
    if len(sys.argv) != 3:
        fail(__doc__)
    path = pathlib.Path(sys.argv[1])
    summary = json.loads(pathlib.Path(sys.argv[2]).read_text())
    with h5py.File(path, "r") as f:
        expect(f.attrs["format"] == "gallop-results-2", f"format {f.attrs.get('format')!r}")
        datasets = check_units(f)
        if "title" in summary:
            expect(f.attrs["title"] == summary["title"], f"title {f.attrs['title']!r}")
            expect(f["case"].attrs["title"] == summary["title"], "/case title")
        if "complete" in summary:
            expect(bool(f.attrs["complete"]) == summary["complete"], f"complete = {f.attrs['complete']}")
        n = summary["nodes"]
        nodes = f["mesh/nodes"]
        expect(nodes.shape == (n, 3), f"/mesh/nodes shape {nodes.shape}")
        expect(nodes.attrs["units"] == "m", "/mesh/nodes units")
        e = summary.get("elements", n - 1)
        expect(f["mesh/elements"].shape == (e, 2), f"/mesh/elements shape {f['mesh/elements'].shape}")
        expect(f["mesh/node_span"].shape == (n,), "/mesh/node_span shape")
        expect(f["mesh/dof_map"].shape[0] in (0, n), "/mesh/dof_map rows")
        expect(isinstance(f["case"].attrs["text"], str), "/case text is not a str")

        if "modes" in summary:
            k = summary["modes"]
            expect(f["modes/shapes"].shape == (k, n, 3), f"/modes/shapes shape {f['modes/shapes'].shape}")
            close(f["modes/frequency"][()], f["modes/omega"][()] / (2 * math.pi), "/modes/frequency")
            expect(f["modes/omega"].attrs["units"] == "rad/s", "/modes/omega units")
            expect(f["modes/frequency"].attrs["units"] == "Hz", "/modes/frequency units")
            expect(f["modes/shapes"].attrs["units"] == "kg^-1/2", "/modes/shapes units (mass-normalised)")

        steps = None
        if "transient" in f:
            tr = f["transient"]
            time = tr["time"][()]
            steps = len(time)
            expect(np.all(np.diff(time) > 0), "time does not increase")
            expect(tr["time"].attrs["units"] == "s", "time units")
            expect(f.attrs["steps_written"] == steps, f"steps_written {f.attrs['steps_written']} != {steps}")
            if steps:
                close(f.attrs["last_time"], time[-1], "last_time")
            disp = field(tr["displacement"])
            vel = field(tr["velocity"])
            spans = summary.get("spans", int(f["mesh/element_span"][()].max()) + 1)
            th = field(tr["span_added_tension"])
            expect(disp.shape == (steps, n, 3), f"displacement shape {disp.shape}")
            expect(vel.shape == (steps, n, 3), f"velocity shape {vel.shape}")
            expect(th.shape == (steps, spans), f"span_added_tension shape {th.shape}")
            for name, unit in (("displacement", "m"), ("velocity", "m/s"), ("span_added_tension", "N")):
                expect(tr[name].attrs["units"] == unit, f"{name} units {tr[name].attrs['units']!r}")
            if "steps" in summary:
                expect(steps == summary["steps"], f"{steps} steps, expected {summary['steps']}")
            if "final_time" in summary:
                close(time[-1], summary["final_time"], "final time")
            for s in summary.get("samples", []):
                close(disp[s["step"], s["node"]], s["displacement"], f"displacement at {s}")
                if "velocity" in s:
                    close(vel[s["step"], s["node"]], s["velocity"], f"velocity at {s}")
            for s in summary.get("span_added_tension", []):
                close(th[s["step"]], s["values"], f"span tension at step {s['step']}")
            if "support_reaction" in tr:
                sr = field(tr["support_reaction"])
                supports = summary.get("supports", spans + 1)
                expect(sr.shape == (steps, supports, 3), f"support_reaction shape {sr.shape}")
                expect(tr["support_reaction"].attrs["units"] == "N", "support_reaction units")
                expect(bool(np.all(np.isfinite(sr))), "support_reaction not finite")
            if summary.get("monitors"):
                mon = tr["monitors"]
                # h5py reads string datasets as bytes by design; UTF-8
                # variable-length ones decode with asstr().
                info = h5py.check_string_dtype(mon["label"].dtype)
                expect(info is not None and info.encoding == "utf-8" and info.length is None,
                       f"monitor labels are {info}, not UTF-8 variable-length strings")
                labels = list(mon["label"].asstr()[()])
                md = field(mon["displacement"])
                expect(md.shape == (steps, len(labels), 3), f"monitor displacement shape {md.shape}")
                for i, m in enumerate(summary["monitors"]):
                    expect(labels[i] == m["label"], f"monitor {i} label {labels[i]!r}")
                    close(md[:, i], disp[:, mon["node"][i]], f"monitor {m['label']} vs its node")
                    for key in ("y_peak_to_peak", "z_peak_to_peak"):
                        if key in m:
                            close(mon["orbit"][key][i], m[key], f"{m['label']} {key}", rel=1e-9)

        if "run_summary" in summary:
            check_summary(f, summary["run_summary"])

        xdmf = path.with_suffix(".xdmf")
        grids = check_xdmf(xdmf, f) if xdmf.exists() else None
        if summary.get("meshio_series"):
            expect(xdmf.with_name(xdmf.stem + ".meshio.xdmf").exists(), "no meshio series")
        if summary.get("xdmf", True):
            expect(grids is not None, f"no XDMF sidecar {xdmf}")
    print(f"check_results: ok: {path.name}: {datasets} datasets, {steps} steps, XDMF grids {grids}")


if __name__ == "__main__":
    main()
