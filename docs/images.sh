#!/bin/sh
# Draws every image under docs/ from the current code: the worked example's
# plots (README.md), the sweep heat map (README.md, docs/sweeps.md), the
# Python study's figures (docs/python.md) and, when
# ParaView is installed, the ParaView screenshots (docs/paraview.md).
#
# Run from anywhere: sh docs/images.sh   (a release build, then about 30 s)
set -eu
cd "$(dirname "$0")/.."
cargo build --release --quiet
gallop=target/release/gallop
case=meshes/three-span-section.toml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The worked example's transient (README "gallop run"): 300 s of Newmark.
"$gallop" run "$case" --out "$work/run.h5" --quiet > /dev/null
for what in orbit history envelope; do
    "$gallop" plot "$work/run.h5" --what "$what" --out "docs/$what-three-span.png"
done

# Its stability scan (README "gallop stability").
"$gallop" stability "$case" --wind 0:30:0.5 --out "$work/stability.h5" > /dev/null
for what in stability den-hartog; do
    "$gallop" plot "$work/stability.h5" --what "$what" --out "docs/$what-three-span.png"
done

# The sweep of the README and docs/sweeps.md: its vertical amplitude map.
"$gallop" sweep "$case" --wind 6:16:2 --theta 0:30:10 --out "$work/sweep.csv" \
    --plot "$work/maps" --quiet 2> /dev/null
cp "$work/maps/vertical_peak_to_peak_m-over-wind_speed_m_s-ice_angle_deg.png" \
    docs/sweep-heat-map.png

# The design galloping ellipses of the iced span (docs/ellipses.md).
"$gallop" ellipses "$case" --plot "$work/ellipses" > /dev/null
cp "$work/ellipses/ellipses-span-2.png" docs/ellipses-three-span.png
# The Python study's figures (docs/python.md): needs the module installed
# (pip install "./python[examples]").
if python3 -c "import gallop, matplotlib" 2> /dev/null; then
    python3 python/examples/galloping_study.py --out docs > /dev/null
else
    echo "docs/images.sh: the gallop Python module or matplotlib not installed; docs/python-*.png left as they are" >&2
fi

# ParaView's view of a run and of the tests' synthetic line (docs/paraview.md):
# needs pvpython and, for a screenshot, an X server (xvfb-run).
if command -v pvpython > /dev/null && command -v xvfb-run > /dev/null; then
    shot() { xvfb-run -a -s "-screen 0 1600x1200x24" pvpython tests/python/paraview_check.py "$@"; }
    mkdir -p "$work/pv"
    sed 's/duration = 300.0/duration = 120.0/' "$case" > "$work/pv/case.toml"
    cp -r meshes/aero "$work/pv/"
    "$gallop" run "$work/pv/case.toml" --out "$work/pv/results.h5" --quiet > /dev/null
    shot "$work/pv/results.xdmf" docs/paraview-run.png 3
    # The ignored ParaView test writes the synthetic line's file.
    cargo test --release --quiet --test output_python -- --ignored paraview_opens > /dev/null
    shot target/tmp/output_python/paraview.xdmf docs/paraview-synthetic.png 5
else
    echo "docs/images.sh: pvpython or xvfb-run not found; docs/paraview-*.png left as they are" >&2
fi
ls -l docs/*.png
