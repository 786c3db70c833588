"""Renders the propeller's pictures of the p = 2 pipeline for Documentation/pictures: the tip of
the first blade after the elevation to quadratic tetrahedra and after the curved smoothing,
cells coloured by Quality (inverted cells have quality 0, the darkest red), drawn curved
(Nonlinear Subdivision Level 2). Two views: the whole tip, with both edges of the blade (the
ends of its elliptic sections' major axis, where the elevated mesh folds), and a close-up of the
tip cap at the seam vertex of the tip curve.

    xvfb-run -a /usr/bin/pvpython Documentation/Scripts/render_propeller_p2.py [build dir]
        [elevated.vtu smoothed.vtu]

Without the two files it runs the pipeline itself (GmshCADMeshReader, Hierarchical CAD Smoother,
CAD Degree Elevation with Order 2, Hierarchical CAD Smoother): about 10 minutes on the loaded
machine. With them it renders them (e.g. the output of `hcsmooth Data/propeller.msh --cad
Data/propeller.step --order 2 -o smoothed.vtu` and the elevation of its linear stage).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_common as common  # noqa: E402

from paraview import simple  # noqa: E402

common.load_plugin()

STEP = os.path.join(common.DATA, "propeller.step")
# The first blade's tip is the plane x = 1.2; its tip curve's seam vertex is at (1.2, 0.0706,
# -0.0376), the other end of the section's major axis near (1.2, -0.066, 0.035); the section's
# normal in the (y, z) plane is about (0.47, 0.88).
SEAM_VERTEX = [1.2, 0.0706, -0.0376]


def look_at_tip(view, focus, scale):
    """From outside the tip (+x) and a little to the side of the blade's thickness direction,
    the section's major axis across the picture."""
    view.CameraFocalPoint = focus
    view.CameraPosition = [focus[0] + 0.3, focus[1] + 0.47 * 0.1, focus[2] + 0.88 * 0.1]
    view.CameraViewUp = [0, 0.47, 0.88]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = scale


def tip_camera(view):
    look_at_tip(view, [1.2, 0.0, 0.0], 0.066)


def vertex_camera(view):
    look_at_tip(view, SEAM_VERTEX, 0.01)


def render(source, name, title, camera):
    """The cells beyond x = 1.1 (whole cells) coloured by Quality; prints the counts of the whole
    mesh."""
    quality = simple.MeshDistortionQuality(Input=source)
    tip = simple.Clip(Input=quality, ClipType="Plane", Crinkleclip=1, Invert=0)
    tip.ClipType.Origin = [1.1, 0, 0]
    tip.ClipType.Normal = [1, 0, 0]
    view = common.new_view()
    display = simple.Show(tip, view)
    display.SetRepresentationType("Surface With Edges")
    display.NonlinearSubdivisionLevel = 2
    common.colour_by_quality(display, view)
    common.add_title(view, title)
    camera(view)
    data = simple.servermanager.Fetch(quality)
    q = data.GetCellData().GetArray("Quality")
    inv = data.GetCellData().GetArray("Inverted")
    n = data.GetNumberOfCells()
    values = [q.GetValue(i) for i in range(n)]
    inverted = sum(int(inv.GetValue(i)) for i in range(n))
    common.save(view, name)
    print("wrote %s: %d inverted, minimum %.4f, mean %.4f" %
          (name, inverted, min(values), sum(values) / n))


if len(sys.argv) > 3:
    elevated = simple.XMLUnstructuredGridReader(FileName=[sys.argv[2]])
    curved = simple.XMLUnstructuredGridReader(FileName=[sys.argv[3]])
else:
    reader = simple.GmshCADMeshReader(FileName=os.path.join(common.DATA, "propeller.msh"),
                                      CADFileName=STEP)
    linear = simple.HierarchicalCADSmoother(Input=reader, CADFileName=STEP)
    elevated = simple.CADDegreeElevation(Input=linear, CADFileName=STEP, Order=2)
    curved = simple.HierarchicalCADSmoother(Input=elevated, CADFileName=STEP)
render(elevated, "propeller_p2_tip_elevated.png", "propeller, raised to order 2 on the CAD",
       tip_camera)
render(curved, "propeller_p2_tip_smoothed.png", "order 2, after the high-order smoother",
       tip_camera)
render(elevated, "propeller_p2_seam_vertex_elevated.png",
       "tip cap at the seam vertex, raised to order 2", vertex_camera)
render(curved, "propeller_p2_seam_vertex_smoothed.png",
       "tip cap at the seam vertex, order 2 smoothed", vertex_camera)
