"""The subprocess-and-`--json` loop over ice angles against the same loop
through `import gallop`, side by side in one process (docs/performance.md).

    python3 python/benchmarks/subprocess_vs_module.py [--repeat N]

from the repository root, after `cargo build --release` and `pip install
./python`. Prints the wall-clock time of each loop (best of N), and of one
`gallop run` of the shipped case by the CLI and by `case.run()`.
"""

import argparse
import json
import pathlib
import subprocess
import tempfile
import time

import numpy as np

import gallop

ROOT = pathlib.Path(__file__).resolve().parents[2]
CASE = ROOT / "meshes" / "three-span-section.toml"
BINARY = ROOT / "target" / "release" / "gallop"
ANGLES = np.arange(0.0, 180.0 + 1e-9, 10.0)
SPEEDS = "0:30:0.5"


def subprocess_loop(command: str) -> list:
    """Each ice angle as a user writes it without the module: an edited
    copy of the case file, `gallop COMMAND --json`, json.loads."""
    text = CASE.read_text()
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for theta in ANGLES:
            path = pathlib.Path(tmp) / f"theta-{theta:g}.toml"
            path.write_text(
                text.replace("angle_deg = 10.0", f"angle_deg = {float(theta)!r}").replace(
                    'table = "aero/', f'table = "{CASE.parent}/aero/'
                )
            )
            args = [str(BINARY), command, str(path), "--json"]
            if command == "stability":
                args += ["--wind", SPEEDS]
            out.append(json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout))
    return out


def module_loop(command: str) -> list:
    case = gallop.Case.from_toml(CASE)
    speeds = np.arange(0.0, 30.0 + 1e-9, 0.5)
    out = []
    for theta in ANGLES:
        c = case.with_(ice_angle_deg=theta)
        out.append(c.static().report if command == "static" else c.stability(speeds).report)
    return out


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = f()
        times.append(time.perf_counter() - t0)
    return min(times), result


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    for command in ("static", "stability"):
        t_sub, a = best(lambda: subprocess_loop(command), args.repeat)
        t_mod, b = best(lambda: module_loop(command), args.repeat)
        same = all(x["spans" if command == "static" else "modes"] == y["spans" if command == "static" else "modes"] for x, y in zip(a, b))
        print(
            f"{command:9} over {len(ANGLES)} ice angles: subprocess {t_sub:.3f} s, module {t_mod:.3f} s "
            f"({t_mod / t_sub:.1%}), same numbers: {same}"
        )
    t_start, _ = best(lambda: subprocess.run([str(BINARY), "--version"], capture_output=True, check=True), 10)
    t_cli, _ = best(
        lambda: subprocess.run([str(BINARY), "run", str(CASE), "--json"], capture_output=True, check=True), args.repeat
    )
    case = gallop.Case.from_toml(CASE)
    t_run, _ = best(case.run, args.repeat)
    print(
        f"one run: CLI {t_cli:.3f} s (process start-up {t_start * 1e3:.1f} ms), module {t_run:.3f} s "
        f"({t_run / (t_cli - t_start) - 1:+.1%} against the CLI less its start-up)"
    )


if __name__ == "__main__":
    main()
