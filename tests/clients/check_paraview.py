"""Opens a run's trajectory.xdmf in ParaView (pvpython), reads it at several times, renders a PNG.

Usage: xvfb-run -a pvpython check_paraview.py RUN_DIR
Checks that the time steps are the trajectory frames, that the points and the radius/velocity
arrays at three times equal the H5MD datasets, and writes RUN_DIR/paraview_spheres.png.
"""
import os
import sys

import h5py
import numpy as np
from paraview import servermanager
from paraview.simple import (ColorBy, Glyph, Render, SaveScreenshot, Show, UpdatePipeline,
                             GetActiveViewOrCreate, XDMFReader)
from vtk.util.numpy_support import vtk_to_numpy


def main(run_dir):
    ref = h5py.File(os.path.join(run_dir, "trajectory.h5"), "r")["particles/spheres"]
    r = XDMFReader(FileNames=[os.path.join(run_dir, "trajectory.xdmf")])
    r.UpdatePipelineInformation()
    times = list(r.TimestepValues)
    failures = []
    if not np.allclose(times, ref["position/time"][:], rtol=1e-12, atol=0):
        failures.append(f"time steps {times[:3]}... differ from the H5MD times")
    for k in sorted({0, len(times) // 2, len(times) - 1}):
        UpdatePipeline(times[k], r)
        d = servermanager.Fetch(r)
        pts = vtk_to_numpy(d.GetPoints().GetData())
        if not np.array_equal(pts, ref["position/value"][k]):
            failures.append(f"frame {k}: points differ from position/value")
        rad = vtk_to_numpy(d.GetPointData().GetArray("radius"))
        vel = vtk_to_numpy(d.GetPointData().GetArray("velocity"))
        if not np.array_equal(rad, ref["radius"][:]):
            failures.append(f"frame {k}: radius differs")
        if not np.array_equal(vel, ref["velocity/value"][k]):
            failures.append(f"frame {k}: velocity differs")
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [640, 480]
    g = Glyph(Input=r, GlyphType="Sphere")
    g.GlyphType.ThetaResolution = 24
    g.GlyphType.PhiResolution = 16
    g.ScaleArray = ["POINTS", "radius"]
    g.ScaleFactor = 2.0  # the unit glyph sphere has diameter 1
    disp = Show(g, view)
    ColorBy(disp, ("POINTS", "velocity", "X"))  # the shear flow: v_x from -V_w to +V_w in z
    L = np.diag(ref["box/edges/value"][-1])
    view.CameraFocalPoint = [L[0] / 2, L[1] / 2, L[2] / 2]
    view.CameraPosition = [L[0] / 2, -3.0 * L[1], L[2] / 2]  # side view: x right, z up
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.ResetCamera()
    Render(view)
    png = os.path.join(run_dir, "paraview_spheres.png")
    SaveScreenshot(png, view, ImageResolution=[640, 480])
    if not os.path.exists(png) or os.path.getsize(png) < 5000:
        failures.append("the rendered PNG is missing or empty")
    print(f"ParaView: {len(times)} time steps, {d.GetNumberOfPoints()} points; wrote {png}")
    for m in failures:
        print("FAIL:", m)
    return 1 if failures else 0


if __name__ == "__main__":
    code = main(sys.argv[1])
    sys.stdout.flush()
    # skip the interpreter's teardown: under Xvfb, ParaView's GLX context release at exit raises
    # an X error (GLXBadContext) after all the work is done, which would mask the result
    os._exit(code)
