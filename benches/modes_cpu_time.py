#!/usr/bin/env python3
"""CPU and wall time of `gallop modes --count 20` as a whole process, for
one or more binaries run alternately (on a shared machine each then sees the
same load; the CPU time, user + system from getrusage, moves far less with
the load than the wall time).

Run: python3 benches/modes_cpu_time.py ROUNDS BINARY [BINARY ...] [--case CASE]
(figures in benches/README.md § "`gallop modes`: no thread pool, one-pass quadratics").
"""

import argparse
import os
import resource
import statistics
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rounds", type=int)
    parser.add_argument("binaries", nargs="+")
    parser.add_argument("--case", default=os.path.join(ROOT, "tests/cases/ten-span-section.toml"))
    args = parser.parse_args()
    command = ["modes", args.case, "--count", "20"]
    cpu = {b: [] for b in args.binaries}
    wall = {b: [] for b in args.binaries}
    for _ in range(args.rounds):
        for b in args.binaries:
            before, start = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
            subprocess.run([b] + command, stdout=subprocess.DEVNULL, check=True)
            end, after = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
            used = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
            cpu[b].append(1e3 * used)
            wall[b].append(1e3 * (end - start))
    for b in args.binaries:
        print(
            f"{b}: CPU min {min(cpu[b]):.1f} median {statistics.median(cpu[b]):.1f} ms | "
            f"wall min {min(wall[b]):.1f} median {statistics.median(wall[b]):.1f} ms"
        )


if __name__ == "__main__":
    main()
