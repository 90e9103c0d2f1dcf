#!/usr/bin/env python3
"""OpenSees reference runs of issue 22: free vibration of the 300 m span
(tests/reference/span-300m.toml) modelled as a geometrically exact chain of
corotational trusses, from an initial velocity V0 sin(n pi x / l).

Run:  python3 tests/reference/opensees_span.py [--quick]
Writes tests/reference/opensees_span.json (see README.md here for the fields).
`--time-loop` times the bare time loop instead (benches/README.md): one
`analyze(steps, dt)` call, no per-step bookkeeping, nothing written.

Needs OpenSees 3.7.1 from PyPI: `pip install openseespylinux==3.7.1.2`
(a py3-none-any wheel whose opensees.so loads on CPython 3.11; openseespy 3.8
needs 3.12). Its bundled liblapack finds libblas only through the loader's
search path, so the bundled libraries are preloaded below.

Model (units N, m, kg, s; x along the span, y across, z up):
- nodes at equal unstretched arc length on the elastic catenary of the case
  (Irvine, Cable Structures, 1981, eqs. 2.16-2.17) with the case's H;
- corotTruss elements, A = 1, each on its own InitStrainMaterial so that its
  force is exactly EA (L - L_u) / L_u for the current length L and its
  unstretched length L_u (E_eff = EA L_g / L_u, eps0 = (L_g - L_u) / L_g,
  L_g the element's length on the catenary);
- lumped mass m L_u / 2 per element end (corotTruss -rho), gravity as nodal
  loads m g L_u / 2, a static Newton solve of the discrete chain first;
- then Newmark average acceleration (gamma 1/2, beta 1/4), Newton with the
  tangent, no damping, from the static state with the velocity of the start
  (in-plane: along +z, the chord normal of a level span; out-of-plane: +y)
  at every interior node, x the node's static x.
"""

import argparse
import ctypes
import importlib.util
import json
import math
import os
import sys
import time
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))


def load_opensees():
    spec = importlib.util.find_spec("openseespylinux")
    if spec is None:
        sys.exit("openseespylinux is not installed: pip install openseespylinux==3.7.1.2")
    lib = os.path.join(os.path.dirname(spec.origin), "lib")
    for name in ("libquadmath.so.0", "libgfortran.so.4", "libblas.so.3", "liblapack.so.3",
                 "libgomp.so.1"):
        ctypes.CDLL(os.path.join(lib, name), mode=ctypes.RTLD_GLOBAL)
    import openseespylinux.opensees as ops
    return ops


def read_case():
    with open(os.path.join(HERE, "span-300m.toml"), "rb") as f:
        case = tomllib.load(f)
    c = case["conductor"]
    s = case["support"]
    return {
        "span": s[1]["x"] - s[0]["x"],
        "z": s[0]["z"],
        "m": c["mass_per_length"],
        "ea": c["ea"],
        "h": case["tension"]["horizontal"],
        "g": case.get("gravity", 9.80665),
    }


def catenary(p, elements):
    """Node positions (x, z) at equal unstretched arc length, and L_u."""
    l, h, ea = p["span"], p["h"], p["ea"]
    w = p["m"] * p["g"]

    def x_of(s, total):
        v0 = 0.5 * w * total
        return h * s / ea + h / w * (math.asinh((w * s - v0) / h) + math.asinh(v0 / h))

    def z_of(s, total):
        v0 = 0.5 * w * total
        return ((0.5 * w * s * s - v0 * s) / ea
                + h / w * (math.hypot(1.0, (w * s - v0) / h) - math.hypot(1.0, v0 / h)))

    lo, hi = 0.5 * l, 2.0 * l
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if x_of(mid, mid) > l:
            hi = mid
        else:
            lo = mid
    total = 0.5 * (lo + hi)
    nodes = [(x_of(k * total / elements, total), p["z"] + z_of(k * total / elements, total))
             for k in range(elements + 1)]
    nodes[-1] = (l, p["z"])
    return nodes, total / elements


def run(ops, p, start, elements, dt, duration, tension_only=False, bare=False):
    n, v0, direction = start["half_waves"], start["amplitude"], start["direction"]
    nodes, lu = catenary(p, elements)
    m, ea, g = p["m"], p["ea"], p["g"]
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 3)
    for k, (x, z) in enumerate(nodes):
        ops.node(k + 1, x, 0.0, z)
    ops.fix(1, 1, 1, 1)
    ops.fix(elements + 1, 1, 1, 1)
    for e in range(elements):
        (xa, za), (xb, zb) = nodes[e], nodes[e + 1]
        lg = math.hypot(xb - xa, zb - za)
        # Tension-only: no stiffness (and no force) in compression.
        negative = 0.0 if tension_only else ea * lg / lu
        ops.uniaxialMaterial("Elastic", 2 * e + 1, ea * lg / lu, 0.0, negative)
        ops.uniaxialMaterial("InitStrainMaterial", 2 * e + 2, 2 * e + 1, (lg - lu) / lg)
        ops.element("corotTruss", e + 1, e + 1, e + 2, 1.0, 2 * e + 2, "-rho", m * lu / lg)
    ops.timeSeries("Constant", 1)
    ops.pattern("Plain", 1, 1)
    for k in range(2, elements + 1):
        ops.load(k, 0.0, 0.0, -m * g * lu)
    ops.system("BandGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.test("NormDispIncr", 1e-10, 50)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    if ops.analyze(1) != 0:
        raise RuntimeError("static solve failed")
    ops.loadConst("-time", 0.0)
    ops.wipeAnalysis()

    def tension(e):
        return ops.basicForce(e + 1)[0]

    def horizontal_reaction():
        (xa, _, za), (xb, _, zb) = (
            [a + b for a, b in zip(ops.nodeCoord(k), ops.nodeDisp(k))] for k in (1, 2))
        return tension(0) * (xb - xa) / math.sqrt((xb - xa) ** 2 + (zb - za) ** 2)

    static_x = [ops.nodeCoord(k + 1)[0] for k in range(elements + 1)]
    static_disp = [ops.nodeDisp(k + 1) for k in range(elements + 1)]
    static_tensions = [tension(e) for e in range(elements)]
    mid = elements // 2
    static = {
        "horizontal_tension": horizontal_reaction(),
        "max_tension": max(static_tensions),
        "min_tension": min(static_tensions),
        "sag": p["z"] - (nodes[mid][1] + static_disp[mid][2]),
    }

    axis = 3 if direction == "in-plane" else 2
    for k in range(1, elements):
        ops.setNodeVel(k + 1, axis, v0 * math.sin(n * math.pi * static_x[k] / p["span"]), "-commit")

    antinode = min(range(1, elements), key=lambda k: abs(static_x[k] - p["span"] / (2 * n)))
    ops.system("BandGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.test("NormDispIncr", 1e-10, 50)
    ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")

    steps = round(duration / dt)
    if bare:
        clock = time.perf_counter()
        if ops.analyze(steps, dt) != 0:
            raise RuntimeError("the time loop failed to converge")
        return time.perf_counter() - clock
    largest = (static["max_tension"], 0, 0.0)
    least = (static["min_tension"], 0, 0.0)
    up = {"z": 0.0, "y": 0.0}
    down = {"z": 0.0, "y": 0.0}
    compressed_steps = 0
    clock = time.perf_counter()
    for step in range(1, steps + 1):
        if ops.analyze(1, dt) != 0:
            raise RuntimeError(f"transient step {step} failed to converge")
        t = step * dt
        forces = [tension(e) for e in range(elements)]
        hi = max(range(elements), key=forces.__getitem__)
        lo = min(range(elements), key=forces.__getitem__)
        if forces[hi] > largest[0]:
            largest = (forces[hi], hi + 1, t)
        if forces[lo] < least[0]:
            least = (forces[lo], lo + 1, t)
        compressed_steps += sum(1 for f in forces if f <= 0.0)
        d = ops.nodeDisp(antinode + 1)
        for name, i in (("y", 1), ("z", 2)):
            u = d[i] - static_disp[antinode][i]
            up[name] = max(up[name], u)
            down[name] = min(down[name], u)
    seconds = time.perf_counter() - clock
    return {
        "start": start,
        "elements": elements,
        "dt": dt,
        "duration": duration,
        "static": static,
        "max_tension": {"value": largest[0], "element": largest[1], "time": largest[2]},
        "min_tension": {"value": least[0], "element": least[1], "time": least[2]},
        "compressed_element_steps": compressed_steps,
        "antinode": {
            "node": antinode,
            "x": static_x[antinode],
            "up_z": up["z"], "down_z": down["z"], "up_y": up["y"], "down_y": down["y"],
        },
        "time_loop_seconds": seconds,
    }


STARTS = [
    {"half_waves": 1, "amplitude": 0.05, "direction": "in-plane"},
    {"half_waves": 1, "amplitude": 2.0, "direction": "in-plane"},
    {"half_waves": 1, "amplitude": 3.0, "direction": "in-plane"},
    {"half_waves": 2, "amplitude": 3.0, "direction": "in-plane"},
    {"half_waves": 1, "amplitude": 3.0, "direction": "out-of-plane"},
]

# (elements, dt): every start at the table's resolution (200, 0.005) and at
# half of it; the two large-amplitude table starts also with dt halved and
# with the elements doubled, each alone, for the convergence.
RESOLUTIONS = [(100, 0.01), (200, 0.005)]
REFINED = [(200, 0.0025), (400, 0.005)]


def resolutions(start):
    if start["amplitude"] == 3.0 and start["direction"] == "in-plane":
        return RESOLUTIONS + REFINED
    return RESOLUTIONS


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="6 s runs at 100 elements only")
    parser.add_argument("--tension-only", action="store_true",
                        help="the 3 m/s n = 1 in-plane start with a tension-only material, "
                             "into opensees_span_tension_only.json")
    parser.add_argument("--time-loop", action="store_true",
                        help="print the seconds of the bare time loop of the n = 1, 0.5 m/s "
                             "in-plane start at 100 elements, dt 0.01 s, 60 s (benches/README.md)")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    if args.time_loop:
        start = {"half_waves": 1, "amplitude": 0.5, "direction": "in-plane"}
        seconds = run(load_opensees(), read_case(), start, 100, 0.01, 60.0, bare=True)
        print(f"OpenSees time loop: {seconds:.3f} s")
        return
    default = "opensees_span_tension_only.json" if args.tension_only else "opensees_span.json"
    args.out = args.out or os.path.join(HERE, default)
    ops = load_opensees()
    p = read_case()
    duration = 6.0 if args.quick else 60.0
    runs = []
    starts = [STARTS[2]] if args.tension_only else STARTS
    for start in starts:
        chosen = RESOLUTIONS if args.tension_only else resolutions(start)
        for elements, dt in (RESOLUTIONS[:1] if args.quick else chosen):
            r = run(ops, p, start, elements, dt, duration, args.tension_only)
            r["material"] = "tension-only" if args.tension_only else "elastic"
            print(json.dumps({k: r[k] for k in ("start", "elements", "dt", "max_tension",
                                                 "min_tension", "antinode", "time_loop_seconds")}),
                  flush=True)
            runs.append(r)
            write(args.out, ops, p, runs)


def write(path, ops, p, runs):
    """Writes the runs so far, atomically."""
    out = {
        "source": "tests/reference/opensees_span.py",
        "opensees": ops.version(),
        "python": sys.version.split()[0],
        "case": "tests/reference/span-300m.toml",
        "parameters": p,
        "units": "N, m, s; displacements from the static state, z up, y across",
        "runs": runs,
    }
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


if __name__ == "__main__":
    main()
