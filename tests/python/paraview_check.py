"""Open a gallop XDMF sidecar in ParaView (pvpython, headless) and check that
the reader sees the line, its time steps and its arrays; optionally render
the line warped by displacement to a PNG.

    QT_QPA_PLATFORM=offscreen pvpython --force-offscreen-rendering \
        tests/python/paraview_check.py RESULTS.xdmf [SHOT.png [SCALE]]

Exits non-zero with a message on the first problem.
"""

import os
import sys

from paraview.simple import (ColorBy, GetActiveCamera, GetActiveViewOrCreate, GetColorTransferFunction,
                             Render, SaveScreenshot, Show, WarpByVector, Xdmf3ReaderT)


def fail(msg):
    print(f"paraview_check: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def main():
    if len(sys.argv) < 2:
        fail(__doc__)
    # The reader resolves the HDF5 name against the sidecar's directory, which
    # it needs as an absolute path.
    path = os.path.abspath(sys.argv[1])
    reader = Xdmf3ReaderT(FileName=[path])
    # A transient has time steps; a modes sidecar is one grid with an array
    # per mode, and no time.
    times = list(reader.TimestepValues)
    t = times[len(times) // 2] if times else 0.0
    reader.UpdatePipeline(t)
    info = reader.GetDataInformation()
    points, cells = info.GetNumberOfPoints(), info.GetNumberOfCells()
    if points < 2 or cells != points - 1:
        fail(f"{points} points and {cells} cells: not a polyline")
    arrays = list(reader.PointData.keys())
    modes = [a for a in arrays if a.startswith("mode ")]
    vector = "displacement" if "displacement" in arrays else (modes[0] if modes else None)
    if vector is None:
        fail(f"no displacement or mode array among {arrays}")
    if not times and not modes:
        fail("no time steps")
    if reader.PointData[vector].GetNumberOfComponents() != 3:
        fail(f"{vector} is not a vector")
    low, high = reader.PointData[vector].GetRange(-1)
    if not high > 0.0:
        fail(f"{vector} is zero at t = {t}")
    print(f"paraview_check: ok: {len(times)} steps, {points} points, {cells} cells, "
          f"point arrays {arrays}, cell arrays {list(reader.CellData.keys())}, "
          f"|{vector}| up to {high:.4g} at t = {t}")
    if len(sys.argv) >= 3:
        scale = float(sys.argv[3]) if len(sys.argv) >= 4 else 10.0
        warp = WarpByVector(Input=reader, Vectors=["POINTS", vector], ScaleFactor=scale)
        view = GetActiveViewOrCreate("RenderView")
        view.ViewSize = [1200, 500]
        view.ViewTime = t
        view.OrientationAxesVisibility = 1
        shown = Show(reader, view)
        shown.Opacity = 0.3
        line = Show(warp, view)
        line.LineWidth = 3.0
        if "added_tension" in reader.CellData.keys():
            ColorBy(line, ("CELLS", "added_tension"))
            GetColorTransferFunction("added_tension")
        else:
            ColorBy(line, ("POINTS", vector, "Magnitude"))
        line.SetScalarBarVisibility(view, True)
        # A span is hundreds of metres long and sags a few: exaggerate z.
        for d in (shown, line):
            d.Scale = [1.0, 1.0, 10.0]
        view.CameraParallelProjection = 1
        view.CameraPosition = [0.0, -1.0, 0.0]
        view.CameraFocalPoint = [0.0, 0.0, 0.0]
        view.CameraViewUp = [0.0, 0.0, 1.0]
        view.ResetCamera()
        Render(view)
        bounds = warp.GetDataInformation().GetBounds()
        camera = GetActiveCamera()
        camera.SetParallelScale(0.55 * (bounds[1] - bounds[0]) * 500 / 1200)
        Render(view)
        SaveScreenshot(sys.argv[2], view, ImageResolution=[1200, 500])
        print(f"paraview_check: screenshot {sys.argv[2]} (displacement x {scale}, z x 10)")


main()
