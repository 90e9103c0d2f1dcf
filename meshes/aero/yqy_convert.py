#!/usr/bin/env python3
"""Converts the YQY_BB coefficient tables into gallop coefficient files.

Usage: python3 meshes/aero/yqy_convert.py SOURCE_DIR [OUT_DIR]

SOURCE_DIR holds the CSV files as the source names them, copied from
github.com/jiwangxia/YQY_BB, YQY/Import/Aero_Data/Input_Data/ at the commits
listed in TABLES below (the script checks each file's SHA-256). OUT_DIR
defaults to this script's folder (meshes/aero/).

The conversion (derived in docs/torsion.md, "Coefficient tables from
YQY_BB"):
- each CSV row i is the angle of attack 5*i degrees, rows 0..72 = 0..360 deg;
  the 360 deg row is dropped (gallop's tables are periodic and list each
  angle once), so the interval 355..360 deg closes onto the 0 deg row, which
  is what the source's own periodic lookup does. The source's 360 deg row is
  not its 0 deg row (C_L and C_M change sign there): the tables jump at the
  seam, which becomes a steep segment between 355 and 360 = 0 deg;
- the source's angle of attack is gallop's alpha, unchanged (same origin,
  same sense);
- C_D, C_L and C_M keep their values and signs; only the column order changes
  (source CL, CD, CM -> gallop cd, cl, cm). The numbers are copied as the
  source writes them, digit for digit.
"""

import hashlib
import sys
from pathlib import Path

REPOSITORY = "github.com/jiwangxia/YQY_BB"
FOLDER = "YQY/Import/Aero_Data/Input_Data"
SCRIPT = "meshes/aero/yqy_convert.py"

# (source file, commit, SHA-256, subconductor columns, output name, description)
TABLES = [
    (
        "1分裂-风速10-厚度12.csv",
        "261d695cd4f4b373e813496db2584d0b51d2d3f9",
        "67d4804bf22e4301e8bdd914b885608476cbb9a0068ad894e6580f98809a4db2",
        [(1, "yqy-single-10ms-12mm.toml")],
        "single conductor, wind 10 m/s, ice 12 mm",
    ),
    (
        "1分裂-风速10-厚度18.csv",
        "8003732c3934b59970313c2f5f1db2131c50586b",
        "ed3bbbdde71c4bc450c3991199683741055d251dbf4f85dbd1986355b0d0684b",
        [(1, "yqy-single-10ms-18mm.toml")],
        "single conductor, wind 10 m/s, ice 18 mm",
    ),
    (
        "4分裂-风速10-厚度12.csv",
        "261d695cd4f4b373e813496db2584d0b51d2d3f9",
        "feb5d2bc60adbfc49321f8c5b2d8b036fa9117926575439cc0f87dd039aa9172",
        [(p, f"yqy-quad-10ms-12mm-p{p}.toml") for p in (1, 2, 3, 4)],
        "quad bundle, wind 10 m/s, ice 12 mm",
    ),
]

# Where each subconductor of the quad bundle sits at the measurement zero,
# as the source states it (docs/04_气动与舞动/气动模型与理论对照.md, section 3:
# "P1 上游、P2 上方、P3 下游、P4 下方"), in gallop's axes.
QUAD_POSITION = {
    1: "P1, upwind of the bundle centre (-y)",
    2: "P2, above the bundle centre (+z)",
    3: "P3, downwind of the bundle centre (+y)",
    4: "P4, below the bundle centre (-z)",
}

ROWS = 73  # 0, 5, ..., 360 deg
STEP_DEG = 5


def header(name, commit, digest, description, position):
    lines = [
        f"YQY_BB coefficient table: {description}",
        *(
            [
                f"Subconductor {position} at the measurement zero, as the source",
                "states it (docs/04_气动与舞动/气动模型与理论对照.md, section 3); one file",
                "per subconductor, yqy-quad-10ms-12mm-p1..p4.toml.",
            ]
            if position
            else []
        ),
        "",
        f"Source: {REPOSITORY}, {FOLDER}/{name}, commit {commit}",
        f"(SHA-256 of that file {digest}). The source calls these wind-tunnel",
        "measurements without a citation: it names no laboratory, report, ice shape,",
        "Reynolds number or reference diameter. Treat them as unreviewed data.",
        "",
        "Convention mapping onto gallop (docs/aerodynamics.md; derivation in",
        "docs/torsion.md, \"Coefficient tables from YQY_BB\"): the source's angle of",
        "attack is gallop's alpha (same origin, same sense), and its C_D, C_L, C_M",
        "are gallop's with unchanged signs (lift up at rest, a positive C_M tends to",
        "increase alpha). Reference length: the source multiplies by the bare",
        "conductor diameter (2 x section radius), so a case using this file should",
        "leave [ice] diameter unset (gallop then takes the conductor's diameter).",
        "",
        "Seam: the source lists 0..360 deg in 5 deg steps with its 180..360 deg rows",
        "mirrored from 0..180 deg (C_L, C_M antisymmetric, C_D symmetric), so its",
        "360 deg row is not its 0 deg row: C_L and C_M jump at the seam. The 360 deg",
        "row is dropped and the last interval runs from the 355 deg row to the 0 deg",
        "row, as the source's own periodic lookup does: a steep segment there.",
        "The source reads the table piecewise linearly: set [aero] interpolation =",
        "\"linear\" to reproduce it.",
        "",
        f"Written by {SCRIPT} (re-run it on the source files to regenerate).",
    ]
    return "".join(f"# {line}".rstrip() + "\n" for line in lines)


def convert(source_dir, out_dir):
    for name, commit, digest, columns, description in TABLES:
        data = (source_dir / name).read_bytes()
        actual = hashlib.sha256(data).hexdigest()
        if actual != digest:
            sys.exit(f"{name}: SHA-256 {actual}, expected {digest} (commit {commit})")
        text = data.decode("utf-8").splitlines()
        rows = [line.split(",") for line in text[1:] if line.strip()]
        if len(rows) != ROWS:
            sys.exit(f"{name}: {len(rows)} rows, expected {ROWS} (0..360 deg)")
        rows = rows[:-1]  # drop 360 deg: the table is periodic
        head = text[0].split(",")
        for subconductor, out_name in columns:
            k = 3 * (subconductor - 1)
            expected = [f"CL{subconductor}", f"CD{subconductor}", f"CM{subconductor}"]
            if head[k : k + 3] != expected:
                sys.exit(f"{name}: columns {head[k:k + 3]}, expected {expected}")
            cl, cd, cm = ([row[k + j].strip() for row in rows] for j in range(3))
            angles = [f"{STEP_DEG * i}.0" for i in range(len(rows))]
            position = QUAD_POSITION[subconductor] if len(columns) > 1 else None
            body = header(name, commit, digest, description, position) + "\n"
            for key, values in (("angle_deg", angles), ("cd", cd), ("cl", cl), ("cm", cm)):
                body += f"{key} = [{', '.join(values)}]\n"
            (out_dir / out_name).write_text(body, encoding="utf-8")
            print(f"wrote {out_dir / out_name}")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    out = Path(sys.argv[2]) if len(sys.argv) == 3 else Path(__file__).resolve().parent
    convert(Path(sys.argv[1]), out)
