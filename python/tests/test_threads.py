"""Sweeps on rayon's pool, the GIL released, Ctrl-C."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np

import gallop
from conftest import ROOT, THREE_SPAN, cli

GRID = {"wind_speed": [8.0, 14.0], "ice_angle_deg": [0.0, 20.0]}


def _short_case(duration=60.0):
    text = THREE_SPAN.read_text().replace("duration = 300.0", f"duration = {duration}")
    return gallop.Case.from_text(text, label=str(THREE_SPAN))


def test_sweep_two_threads_equal_one():
    case = _short_case()
    one = gallop.sweep(case, GRID, threads=1)
    two = gallop.sweep(case, GRID, threads=2)
    assert list(one) == list(two)
    for name in one:
        np.testing.assert_array_equal(one[name], two[name], err_msg=name)
    assert one["case"].tolist() == [0, 1, 2, 3]
    assert one["wind_speed_m_s"].tolist() == [8.0, 8.0, 14.0, 14.0]
    assert set(one["status"]) <= {"ok"} | {s for s in one["status"] if s.startswith("invalid")}


def test_sweep_row_equals_a_run():
    case = _short_case()
    table = gallop.sweep(case, {"wind_speed": [14.0]}, threads=1)
    run = case.with_(wind_speed=14.0).run()
    span = int(table["span"][0])
    assert table["vertical_peak_to_peak_m"][0] == run.monitors.vertical_peak_to_peak[span - 1]


def test_gil_is_released_during_run():
    case = _short_case(300.0)
    counts = []
    stop = threading.Event()

    def count():
        n = 0
        while not stop.is_set():
            n += 1
            if n % 1000 == 0:
                counts.append((time.perf_counter(), n))

    t = threading.Thread(target=count)
    t.start()
    try:
        start = time.perf_counter()
        case.run()
        end = time.perf_counter()
    finally:
        stop.set()
        t.join()
    during = [n for (when, n) in counts if start <= when <= end]
    # The counter went on through the whole run (without the GIL released
    # it would stall for the run's length).
    assert len(during) > 10, (end - start, len(during))
    assert max(when for when, _ in counts if when <= end) > end - 0.2 * (end - start)


def _interrupted(script):
    """Runs `script` in a new interpreter, sends it SIGINT two seconds after
    it prints "ready", and returns the process and the rest of its output."""
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(2.0)
    p.send_signal(signal.SIGINT)
    try:
        rest, _ = p.communicate(timeout=60)
    finally:
        p.kill()
    return p, rest


def test_ctrl_c_raises_keyboard_interrupt_and_marks_the_file(tmp_path):
    out = tmp_path / "stopped.h5"
    script = textwrap.dedent(
        f"""
        import sys, time, gallop
        text = open({str(THREE_SPAN)!r}).read().replace("duration = 300.0", "duration = 20000.0")
        case = gallop.Case.from_text(text, label={str(THREE_SPAN)!r})
        print("ready", flush=True)
        try:
            case.run(out={str(out)!r})
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(0)
        print("finished", flush=True)
        """
    )
    p, rest = _interrupted(script)
    assert "interrupted" in rest and p.returncode == 0
    data = gallop.read(out)
    assert data["attrs"]["complete"] in (0, False)


def test_sweep_equals_the_cli_table(tmp_path):
    """The table equals `gallop sweep`'s CSV (numbers written with Rust's
    shortest round-trip digits, so float() gives back the same f64)."""
    import csv

    case_file = tmp_path / "short.toml"
    case_file.write_text(
        THREE_SPAN.read_text()
        .replace("duration = 300.0", "duration = 60.0")
        .replace('table = "aero/', f'table = "{THREE_SPAN.parent}/aero/')
    )
    out = tmp_path / "sweep.csv"
    cli("sweep", case_file, "--wind", "8:14:6", "--theta", "0:20:20", "--out", out, "--quiet")
    with open(out, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, rows = rows[0], rows[1:]
    assert len(rows) == 4
    table = gallop.sweep(gallop.Case.from_toml(case_file), GRID, threads=2)
    assert header == list(table)
    for j, name in enumerate(header):
        mine = table[name]
        for i, text in enumerate(r[j] for r in rows):
            if mine.dtype.kind == "U":
                assert mine[i] == text, name
            elif text == "":
                assert np.isnan(mine[i]), name
            else:
                assert mine[i] == float(text), name


def test_ctrl_c_stops_a_sweep():
    script = textwrap.dedent(
        f"""
        import time, gallop
        text = open({str(THREE_SPAN)!r}).read().replace("duration = 300.0", "duration = 20000.0")
        case = gallop.Case.from_text(text, label={str(THREE_SPAN)!r})
        print("ready", flush=True)
        start = time.perf_counter()
        try:
            gallop.sweep(case, {{"wind_speed": [8.0, 14.0]}}, threads=2)
        except KeyboardInterrupt:
            print("interrupted", time.perf_counter() - start, flush=True)
        """
    )
    p, rest = _interrupted(script)
    words = rest.split()
    # Two runs of 20000 s each take minutes; the interrupt ends them at once.
    assert words[0] == "interrupted" and float(words[1]) < 30.0, rest
