#!/usr/bin/env python3
"""`gallop modes --count 20` as a whole process against scipy's `eigsh`
shift-invert alone, on the matrices `gallop assemble` exports.

gallop's time covers everything its process does (reading the case, statics,
assembly, the shift search, Lanczos, the Sturm check, classification, the
table); scipy's covers only `eigsh(K, 20, M, sigma=0)` on K = K_sparse + U Uᵀ
already loaded (the factorisation of K - σM by SuperLU and ARPACK). Both are
the best of `--repeat` rounds, the two alternated in each round. The
eigenvalues are checked to agree (exit 1 otherwise).

Run: python3 benches/modes_vs_scipy.py [CASE] [--repeat N] [--gallop PATH]
(needs `python3 -m pip install scipy`; figures in benches/README.md).
"""

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.io
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
COUNT = 20


def cpu_seconds():
    """CPU time (s, user + system) of this process's threads and of its
    finished child processes so far."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def best_of_alternated(repeat, runs):
    """The shortest wall time and the shortest CPU time (s) of each of `runs`
    over `repeat` rounds, the runs alternated within each round (on a shared
    machine both then see the same load), and each one's last result. The
    CPU time (all threads, a child process's included) moves less with the
    load than the wall time: another session's work is not counted in it."""
    best = [float("inf")] * len(runs)
    best_cpu = [float("inf")] * len(runs)
    results = [None] * len(runs)
    for _ in range(repeat):
        for k, run in enumerate(runs):
            start, start_cpu = time.perf_counter(), cpu_seconds()
            results[k] = run()
            best[k] = min(best[k], time.perf_counter() - start)
            best_cpu[k] = min(best_cpu[k], cpu_seconds() - start_cpu)
    return best, best_cpu, results


def gallop_omegas(table):
    """rad/s, the omega column of `gallop modes`' table."""
    omegas = []
    for line in table.splitlines():
        fields = line.split()
        if len(fields) >= 3 and fields[0].isdigit():
            omegas.append(float(fields[1]))
    return np.array(omegas)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", nargs="?", default=os.path.join(ROOT, "tests/cases/ten-span-section.toml"))
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--gallop", default=os.path.join(ROOT, "target/release/gallop"))
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as out:
        subprocess.run([args.gallop, "assemble", args.case, "--out", out], check=True, capture_output=True)
        m = scipy.io.mmread(os.path.join(out, "M.mtx")).tocsc()
        k_sparse = scipy.io.mmread(os.path.join(out, "K_sparse.mtx")).tocsc()
        u = sp.csc_matrix(scipy.io.mmread(os.path.join(out, "K_lowrank.mtx")))
    k = (k_sparse + u @ u.T).tocsc()
    n = k.shape[0]

    command = [args.gallop, "modes", args.case, "--count", str(COUNT)]
    run_gallop = lambda: subprocess.run(command, check=True, capture_output=True, text=True).stdout
    run_scipy = lambda: eigsh(k, k=COUNT, M=m, sigma=0.0, which="LM")[0]
    (t_gallop, t_scipy), (c_gallop, c_scipy), (table, lam) = best_of_alternated(
        args.repeat, [run_gallop, run_scipy]
    )

    omega_scipy = np.sqrt(np.sort(lam))
    omega_gallop = gallop_omegas(table)
    # The table prints omega to 1e-6 rad/s.
    agree = omega_gallop.shape == omega_scipy.shape and np.allclose(omega_gallop, omega_scipy, rtol=0, atol=2e-6)
    print(f"{n} DOFs, {COUNT} modes; omega agree to the printed digits: {agree}")
    print(f"gallop modes (whole process): {1e3 * t_gallop:.1f} ms")
    print(f"scipy eigsh shift-invert alone: {1e3 * t_scipy:.1f} ms")
    print(f"ratio: {t_scipy / t_gallop:.2f}x (best of {args.repeat} each)")
    print(
        f"CPU time (user + system, all threads): gallop {1e3 * c_gallop:.1f} ms, "
        f"scipy {1e3 * c_scipy:.1f} ms, ratio {c_scipy / c_gallop:.2f}x (best of {args.repeat} each)"
    )
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
