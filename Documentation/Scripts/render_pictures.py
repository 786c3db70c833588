"""Renders the pictures of Documentation/pictures: the randomized half gear and the Fig. 1 quad
mesh before and after hierarchical smoothing, cells coloured by Quality (inverted cells red).

    xvfb-run -a pvpython Documentation/Scripts/render_pictures.py [build dir]

Needs the built plugin (Scripts/build). Deterministic apart from the renderer's anti-aliasing.
"""
import os
import sys

from paraview import simple

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build")
plugin = os.path.join(build, "lib", "paraview-plugins", "HierarchicalCADSmoother",
                      "HierarchicalCADSmoother.so")
simple.LoadPlugin(plugin, remote=False)
data = os.path.join(root, "Data")
out = os.path.join(root, "Documentation", "pictures")


def show_quality(source, view):
    display = simple.Show(source, view)
    display.SetRepresentationType("Surface With Edges")
    simple.ColorBy(display, ("CELLS", "Quality"))
    lut = simple.GetColorTransferFunction("Quality")
    # Red at 0 (inverted), through yellow, to blue at 1 (ideal).
    lut.RGBPoints = [0.0, 0.8, 0.0, 0.0, 0.5, 1.0, 0.9, 0.2, 1.0, 0.1, 0.3, 0.8]
    lut.RescaleTransferFunction(0.0, 1.0)
    lut.AutomaticRescaleRangeMode = "Never"
    display.SetScalarBarVisibility(view, True)
    bar = simple.GetScalarBar(lut, view)
    bar.Title = "Quality"
    bar.ComponentTitle = ""
    bar.TitleColor = [0, 0, 0]
    bar.LabelColor = [0, 0, 0]
    return display


def render(pairs, name, camera):
    view = simple.CreateView("RenderView")
    view.ViewSize = [900, 600]
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    for source in pairs:
        show_quality(source, view)
    camera(view)
    simple.SaveScreenshot(os.path.join(out, name), view, ImageResolution=[900, 600])
    simple.Delete(view)


def gear_camera(view):
    view.ResetCamera()
    camera = view.GetActiveCamera()
    camera.Elevation(35)
    camera.Azimuth(20)
    view.ResetCamera()


def flat_camera(view):
    view.ResetCamera()
    view.CameraPosition = [0.5, 0.5, 4]
    view.CameraFocalPoint = [0.5, 0.5, 0]
    view.CameraViewUp = [0, 1, 0]
    view.ResetCamera()


for mesh, step, tag, camera in (
        ("gear_half_randomized.msh", "gear_half.step", "gear", gear_camera),
        ("fig1_face.msh", "fig1_face.step", "fig1_quads", flat_camera)):
    reader = simple.GmshCADMeshReader(FileName=os.path.join(data, mesh),
                                      CADFileName=os.path.join(data, step))
    before = simple.MeshDistortionQuality(Input=reader)
    after = simple.HierarchicalCADSmoother(Input=reader, CADFileName=os.path.join(data, step))
    render([before], "%s_input.png" % tag, camera)
    render([after], "%s_smoothed.png" % tag, camera)
    print("wrote %s_input.png and %s_smoothed.png" % (tag, tag))
