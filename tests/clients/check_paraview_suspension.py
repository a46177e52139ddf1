"""Opens the XDMF sidecar of an SPH-suspension run in ParaView (pvpython) and compares it with H5MD.

Usage: with_xvfb.sh pvpython check_paraview_suspension.py RUN_DIR
Per time step the sidecar holds a spatial collection of two grids, the spheres and the SPH
particles. For the first and the last time step: ParaView reads two blocks whose points equal
/particles/spheres/position and /particles/fluid/position, with the spheres' radius and the SPH
particles' species arrays. Renders both to RUN_DIR/paraview_suspension.png.
"""
import os
import sys

import h5py
import numpy as np
from paraview import servermanager
from paraview.simple import (ColorBy, GetActiveViewOrCreate, Render, SaveScreenshot, Show,
                             UpdatePipeline, XDMFReader)
from vtk.util.numpy_support import vtk_to_numpy


def blocks(data):
    """The leaf datasets of a composite dataset, in order."""
    if data.IsA("vtkMultiBlockDataSet"):
        out = []
        for i in range(data.GetNumberOfBlocks()):
            out += blocks(data.GetBlock(i))
        return out
    return [data]


def main(run_dir):
    f = h5py.File(os.path.join(run_dir, "trajectory.h5"), "r")
    sp, fl = f["particles/spheres"], f["particles/fluid"]
    reader = XDMFReader(FileNames=[os.path.join(run_dir, "trajectory.xdmf")])
    reader.UpdatePipelineInformation()
    times = np.array(reader.TimestepValues)
    bad = []
    if times.shape != sp["position/time"].shape or not np.allclose(
            times, sp["position/time"][:], rtol=1e-12, atol=0):
        bad.append(f"ParaView time steps {times} are not the H5MD frame times")
    for k in (0, len(times) - 1):
        UpdatePipeline(times[k], reader)
        leaves = blocks(servermanager.Fetch(reader))
        if len(leaves) != 2:
            bad.append(f"time step {k}: {len(leaves)} blocks, expected 2 (spheres, fluid)")
            continue
        for leaf, group, array, ref in ((leaves[0], sp, "radius", sp["radius"][:]),
                                        (leaves[1], fl, "species", fl["species"][:])):
            pts = vtk_to_numpy(leaf.GetPoints().GetData())
            if not np.array_equal(pts, group["position/value"][k]):
                bad.append(f"time step {k}: {group.name} points differ from position/value")
            arr = leaf.GetPointData().GetArray(array)
            if arr is None or not np.array_equal(vtk_to_numpy(arr), ref):
                bad.append(f"time step {k}: {group.name} point array {array} missing or different")
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [640, 480]
    view.ViewTime = times[-1]
    disp = Show(reader, view)
    disp.SetRepresentationType("Points")
    disp.PointSize = 3.0
    ColorBy(disp, ("POINTS", "velocity", "X"))
    view.ResetCamera()
    Render(view)
    png = os.path.join(run_dir, "paraview_suspension.png")
    SaveScreenshot(png, view, ImageResolution=[640, 480])
    if not os.path.exists(png) or os.path.getsize(png) < 3000:
        bad.append("the rendered PNG is missing or empty")
    print(f"ParaView: {len(times)} time steps of {sp['position/value'].shape[1]} spheres and "
          f"{fl['position/value'].shape[1]} SPH particles; wrote {png}")
    for m in bad:
        print("FAIL:", m)
    return 1 if bad else 0


if __name__ == "__main__":
    rc = main(sys.argv[1])
    sys.stdout.flush()
    os._exit(rc)  # no interpreter teardown: ParaView's GLX release under Xvfb raises an X error
