"""Renders Documentation/pictures/gear_ranks_input.png and gear_ranks_smoothed.png: the randomized
half gear on 2 ranks of ParaView's MPI engine, read in pieces, redistributed by Redistribute
DataSet, before and after the smoother, coloured by vtkProcessId (the rank that holds each
cell; the geometry filter adds the array in parallel). The smoother keeps the partition.

    xvfb-run -a mpiexec -np 2 pvbatch --symmetric Documentation/Scripts/render_ranks.py [build]

(The committed pictures were made with an X server of its own, `Xvfb :158 -screen 0
1280x1024x24 &` then `DISPLAY=:158 mpiexec --bind-to none -np 2 pvbatch --symmetric ...`: on the
loaded machine `xvfb-run -a` handed out displays the renderer could not connect to.)

Needs the built plugin (Scripts/build). Deterministic apart from the renderer's anti-aliasing.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_common as common  # noqa: E402

from paraview import simple  # noqa: E402

common.load_plugin()


def render(source, name):
    view = common.new_view()
    display = simple.Show(source, view)
    display.SetRepresentationType("Surface With Edges")
    simple.ColorBy(display, ("CELLS", "vtkProcessId"))
    lut = simple.GetColorTransferFunction("vtkProcessId")
    lut.InterpretValuesAsCategories = 1
    lut.Annotations = ["0", "rank 0", "1", "rank 1"]
    lut.IndexedColors = [0.95, 0.6, 0.2, 0.25, 0.5, 0.85]
    common.show_scalar_bar(display, lut, view, "vtkProcessId")
    common.gear_camera(view)
    common.save(view, name)


reader = simple.GmshCADMeshReader(FileName=os.path.join(common.DATA, "gear_half_randomized.msh"))
pieces = simple.RedistributeDataSet(Input=reader)
smoothed = simple.HierarchicalCADSmoother(Input=pieces,
                                          CADFileName=os.path.join(common.DATA, "gear_half.step"),
                                          NumberOfThreads=1)
render(pieces, "gear_ranks_input.png")
render(smoothed, "gear_ranks_smoothed.png")
print("wrote gear_ranks_input.png and gear_ranks_smoothed.png")
