"""Renders Documentation/pictures/gear_ranks_input.png and gear_ranks_smoothed.png: the randomized
half gear on 2 ranks of ParaView's MPI engine, read in pieces, redistributed by Redistribute
DataSet, before and after the smoother, coloured by vtkProcessId (the rank that holds each
cell; the geometry filter adds the array in parallel). The smoother keeps the partition.

    xvfb-run -a mpiexec -np 2 pvbatch --symmetric Documentation/Scripts/render_ranks.py [build]

Needs the built plugin (Scripts/build). Deterministic apart from the renderer's anti-aliasing.
"""
import os
import sys

from paraview import simple

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build")
simple.LoadPlugin(os.path.join(build, "lib", "paraview-plugins", "HierarchicalCADSmoother",
                               "HierarchicalCADSmoother.so"), remote=False)
from paraview import simple  # noqa: E402,F811

data = os.path.join(root, "Data")
out = os.path.join(root, "Documentation", "pictures")


def render(source, name):
    view = simple.CreateView("RenderView")
    view.ViewSize = [900, 600]
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    display = simple.Show(source, view)
    display.SetRepresentationType("Surface With Edges")
    simple.ColorBy(display, ("CELLS", "vtkProcessId"))
    lut = simple.GetColorTransferFunction("vtkProcessId")
    lut.InterpretValuesAsCategories = 1
    lut.Annotations = ["0", "rank 0", "1", "rank 1"]
    lut.IndexedColors = [0.95, 0.6, 0.2, 0.25, 0.5, 0.85]
    display.SetScalarBarVisibility(view, True)
    bar = simple.GetScalarBar(lut, view)
    bar.Title = "vtkProcessId"
    bar.ComponentTitle = ""
    bar.TitleColor = [0, 0, 0]
    bar.LabelColor = [0, 0, 0]
    view.ResetCamera()
    camera = view.GetActiveCamera()
    camera.Elevation(35)
    camera.Azimuth(20)
    view.ResetCamera()
    simple.SaveScreenshot(os.path.join(out, name), view, ImageResolution=[900, 600])
    simple.Delete(view)


reader = simple.GmshCADMeshReader(FileName=os.path.join(data, "gear_half_randomized.msh"))
pieces = simple.RedistributeDataSet(Input=reader)
smoothed = simple.HierarchicalCADSmoother(Input=pieces,
                                          CADFileName=os.path.join(data, "gear_half.step"),
                                          NumberOfThreads=1)
render(pieces, "gear_ranks_input.png")
render(smoothed, "gear_ranks_smoothed.png")
print("wrote gear_ranks_input.png and gear_ranks_smoothed.png")
