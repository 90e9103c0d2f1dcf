"""A galloping study of the shipped three-span section through `import gallop`.

Scans the section's stability over the mean wind speed, maps the onset over
the ice angle, runs the worst ice angle's transient, and draws the damping
curves, the onset against ice angle, the iced span's mid-span orbit, the
span envelopes and the support reactions with matplotlib.

    python3 python/examples/galloping_study.py [--out DIR]

(from the repository root; the figures go to DIR, default
`galloping-study/`; docs/python.md shows them). Every quantity is SI, angles
in degrees; x along the line, y downwind, z up.
"""

import argparse
import pathlib
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gallop  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
CASE = ROOT / "meshes" / "three-span-section.toml"


def finish(fig, ax, path: pathlib.Path, xlabel: str, ylabel: str, title: str, legend: bool = True) -> None:
    """Labels one figure's axes and writes it to `path`."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if legend:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("galloping-study"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    case = gallop.Case.from_toml(CASE)
    static = case.static()
    print(f"{case.title}: H = {np.round(static.spans.horizontal_tension)} N, sag = {np.round(static.spans.sag, 3)} m")

    # 1. Stability over the wind speed at the case's ice angle.
    t0 = time.perf_counter()
    speeds = np.arange(0.0, 30.0 + 1e-9, 0.5)
    scan = case.stability(speeds)
    print(f"stability scan: {len(speeds)} speeds in {time.perf_counter() - t0:.2f} s, lowest onset {scan.onset_speed:.2f} m/s")
    fig, ax = plt.subplots(figsize=(7, 4))
    for k in range(scan.modes.rows):
        unstable = np.isfinite(scan.modes.onset_speed[k])
        ax.plot(
            scan.wind_speed,
            scan.damping_ratio[k],
            lw=1.6 if unstable else 0.7,
            color=None if unstable else "0.7",
            label=f"mode {scan.modes.index[k]} ({scan.modes.family[k]}, span {scan.modes.span[k]})" if unstable else None,
        )
    ax.axhline(0.0, color="k", lw=0.8)
    finish(
        fig,
        ax,
        args.out / "python-damping.png",
        "mean wind speed U [m/s]",
        "damping ratio ζ [1]",
        f"{case.title}: the {scan.modes.rows} lowest modes",
    )

    # 2. The onset over the ice angle.
    t0 = time.perf_counter()
    angles = np.arange(0.0, 180.0 + 1e-9, 10.0)
    sweep = case.stability(np.arange(0.0, 20.0 + 1e-9, 0.5), ice_angles_deg=angles, modes=10, basis=30)
    onset = np.array([np.nanmin(row) if np.isfinite(row).any() else np.nan for row in sweep.map_onset_speed])
    print(f"onset map: {len(angles)} ice angles in {time.perf_counter() - t0:.2f} s")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(sweep.map_theta_deg, onset, "o-")
    ax.grid(alpha=0.3)
    finish(
        fig,
        ax,
        args.out / "python-onset-vs-ice-angle.png",
        "ice angle θ [°]",
        "lowest onset speed [m/s]",
        "onset of galloping against the ice angle (gaps: stable to 20 m/s)",
        legend=False,
    )

    # 3. The worst ice angle's transient at the case's 15 m/s.
    worst = float(sweep.map_theta_deg[np.nanargmin(onset)])
    t0 = time.perf_counter()
    run = case.with_(ice_angle_deg=worst).run(fields=True)
    print(
        f"run at θ = {worst:.0f}°: {run.steps} steps in {time.perf_counter() - t0:.2f} s, "
        f"span 2 vertical p-p {run.monitors.vertical_peak_to_peak[1]:.3f} m, max tension {run.max_tension:.0f} N"
    )

    # The iced span's mid-span orbit, the last fifth of the run dark.
    mid = run.monitor_displacement[:, 1, :]
    last = run.t >= 0.8 * run.t[-1]
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(mid[~last, 1], mid[~last, 2], color="0.8", lw=0.5, label="start-up")
    ax.plot(mid[last, 1], mid[last, 2], color="C0", lw=1.0, label=f"t ≥ {0.8 * run.t[-1]:.0f} s")
    ax.set_aspect("equal")
    finish(fig, ax, args.out / "python-orbit.png", "y, downwind [m]", "z, up [m]", f"span 2 mid-span orbit, θ = {worst:.0f}°")

    # The envelope: every node's extremes over the last fifth of the run.
    modes = case.modes(1)
    x = modes.node_position[:, 0]
    order = np.argsort(x)
    window = run.displacement[last]
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for ax, c, name in ((axes[0], 2, "vertical z"), (axes[1], 1, "horizontal y")):
        ax.fill_between(x[order], window[:, order, c].min(axis=0), window[:, order, c].max(axis=0), alpha=0.5)
        ax.set_ylabel(f"{name} [m]")
    axes[1].set_xlabel("x along the line [m]")
    axes[0].set_title(f"envelope over t ≥ {0.8 * run.t[-1]:.0f} s, θ = {worst:.0f}°")
    fig.tight_layout()
    fig.savefig(args.out / "python-envelope.png", dpi=110)

    # The support reactions' magnitude against time.
    fig, ax = plt.subplots(figsize=(8, 4))
    for k, kind in enumerate(run.supports.kind):
        ax.plot(run.t, np.linalg.norm(run.reactions[:, k, :], axis=1) / 1e3, lw=0.8, label=f"support {k + 1} ({kind})")
    finish(fig, ax, args.out / "python-reactions.png", "t [s]", "|R| [kN]", "force of the conductors on each support")
    print(f"figures in {args.out}/")


if __name__ == "__main__":
    main()
