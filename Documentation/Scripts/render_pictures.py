"""Renders the pictures of Documentation/pictures: the randomized half gear and the Fig. 1 quad
mesh before and after hierarchical smoothing, cells coloured by Quality with the colour map the
GUI uses (Plugin/pqHierarchicalCADSmootherBehavior.h): inverted Spectral on [0, 1], dark red at 0
(inverted), pale yellow at 0.5, blue at 1 (ideal); and the Fig. 1 displacement arrows coloured by
the stage that moved each node. (The gui_*.png pictures are the GUI test's baselines.)

    xvfb-run -a pvpython Documentation/Scripts/render_pictures.py [build dir]

Needs the built plugin (Scripts/build). Deterministic apart from the renderer's anti-aliasing.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_common as common  # noqa: E402

from paraview import simple  # noqa: E402

common.load_plugin()


def show_quality(source, view):
    display = simple.Show(source, view)
    display.SetRepresentationType("Surface With Edges")
    common.colour_by_quality(display, view)
    return display


def render(pairs, name, camera):
    view = common.new_view()
    for source in pairs:
        show_quality(source, view)
    camera(view)
    common.save(view, name)


def flat_camera(view):
    view.ResetCamera()
    view.CameraPosition = [0.5, 0.5, 4]
    view.CameraFocalPoint = [0.5, 0.5, 0]
    view.CameraViewUp = [0, 1, 0]
    view.ResetCamera()


def render_displacement(smoothed, camera):
    """Arrows from each node's input position to its smoothed one (true length), coloured by
    SmoothingStage, over the smoothed mesh (dark) and the input mesh (light): Warp By Vector with
    scale -1 takes the nodes of the output back to where they started."""
    view = common.new_view()
    mesh = simple.Show(smoothed, view)
    mesh.SetRepresentationType("Wireframe")
    mesh.AmbientColor = mesh.DiffuseColor = [0.3, 0.3, 0.3]
    mesh.LineWidth = 1.5
    simple.ColorBy(mesh, None)
    started = simple.WarpByVector(Input=smoothed, Vectors=["POINTS", "Displacement"],
                                  ScaleFactor=-1.0)
    before = simple.Show(started, view)  # the input mesh, faint
    before.SetRepresentationType("Wireframe")
    before.AmbientColor = before.DiffuseColor = [0.8, 0.8, 0.8]
    simple.ColorBy(before, None)
    moved = simple.Threshold(Input=started, Scalars=["POINTS", "SmoothingStage"],
                             LowerThreshold=1, UpperThreshold=3)
    arrows = simple.Glyph(Input=moved, GlyphType="Arrow",
                          OrientationArray=["POINTS", "Displacement"],
                          ScaleArray=["POINTS", "Displacement"], ScaleFactor=1.0,
                          GlyphMode="All Points")
    shown = simple.Show(arrows, view)
    simple.ColorBy(shown, ("POINTS", "SmoothingStage"))
    stages = simple.GetColorTransferFunction("SmoothingStage")
    stages.InterpretValuesAsCategories = 1
    stages.Annotations = ["1", "curves", "2", "surfaces", "3", "volume (face)"]
    stages.IndexedColors = [0.85, 0.1, 0.1, 0.1, 0.6, 0.1, 0.1, 0.3, 0.85]
    common.show_scalar_bar(shown, stages, view, "moved by stage")
    camera(view)
    common.save(view, "fig1_displacement.png")


for mesh, step, tag, camera in (
        ("gear_half_randomized.msh", "gear_half.step", "gear", common.gear_camera),
        ("fig1_face.msh", "fig1_face.step", "fig1_quads", flat_camera)):
    reader = simple.GmshCADMeshReader(FileName=os.path.join(common.DATA, mesh),
                                      CADFileName=os.path.join(common.DATA, step))
    before = simple.MeshDistortionQuality(Input=reader)
    after = simple.HierarchicalCADSmoother(Input=reader,
                                           CADFileName=os.path.join(common.DATA, step))
    render([before], "%s_input.png" % tag, camera)
    render([after], "%s_smoothed.png" % tag, camera)
    if tag == "fig1_quads":
        render_displacement(after, camera)
    print("wrote %s_input.png and %s_smoothed.png" % (tag, tag))
