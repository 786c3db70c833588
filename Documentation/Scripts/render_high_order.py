"""Renders the high-order pictures of Documentation/pictures: the paper's Table 2 pipeline on the
toy block (the linear mesh smoothed, raised to order 4 onto its CAD model by CAD Degree
Elevation, then smoothed again as a curved mesh), and gmsh's own order-4 toy block
(Data/toy_block_p4.msh) before and after the smoother. Cells are coloured by Quality (inverted
cells have quality 0, the darkest red). The Lagrange cells are drawn curved: the displays
subdivide them (Nonlinear Subdivision Level 3), so their edges and faces are the curved ones.

    xvfb-run -a /usr/bin/pvpython Documentation/Scripts/render_high_order.py [build dir]

Needs the built plugin (Scripts/build). The order-4 smoothing takes a minute or more.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_common as common  # noqa: E402

from paraview import simple  # noqa: E402

common.load_plugin()

STEP = os.path.join(common.DATA, "toy_block.step")


def block_camera(view):
    """The block from the front (-y) and a little above: the top spline's overhang and the
    bumps, where the curved cells are."""
    view.CameraFocalPoint = [1.0, 0.5, 0.5]
    view.CameraPosition = [1.6, -3.0, 2.0]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    view.GetActiveCamera().Zoom(1.2)


def show_quality(source, view, title):
    """Quality per cell, with the title in the upper left corner."""
    quality = simple.MeshDistortionQuality(Input=source)
    display = simple.Show(quality, view)
    display.SetRepresentationType("Surface With Edges")
    display.NonlinearSubdivisionLevel = 3
    common.colour_by_quality(display, view)
    common.add_title(view, title)
    quality.UpdatePipeline()
    return quality


def counts(quality):
    """(inverted, minimum, mean) of the cells, from the quality filter's arrays."""
    data = simple.servermanager.Fetch(quality)
    q = data.GetCellData().GetArray("Quality")
    inv = data.GetCellData().GetArray("Inverted")
    n = data.GetNumberOfCells()
    values = [q.GetValue(i) for i in range(n)]
    return (sum(int(inv.GetValue(i)) for i in range(n)), min(values), sum(values) / n)


def render(source, name, title):
    view = common.new_view()
    quality = show_quality(source, view, title)
    inverted, minimum, mean = counts(quality)
    block_camera(view)
    common.save(view, name)
    print("wrote %s: %d inverted, minimum %.3f, mean %.3f" % (name, inverted, minimum, mean))


reader = simple.GmshCADMeshReader(FileName=os.path.join(common.DATA, "toy_block.msh"),
                                  CADFileName=STEP)
linear = simple.HierarchicalCADSmoother(Input=reader, CADFileName=STEP)
elevated = simple.CADDegreeElevation(Input=linear, CADFileName=STEP, Order=4)
curved = simple.HierarchicalCADSmoother(Input=elevated, CADFileName=STEP)
render(reader, "toy_block_linear_input.png", "toy block, linear input")
render(elevated, "toy_block_p4_elevated.png", "smoothed, then raised to order 4 on the CAD")
render(curved, "toy_block_p4_smoothed.png", "order 4, after the high-order smoother")

gmsh = simple.GmshCADMeshReader(FileName=os.path.join(common.DATA, "toy_block_p4.msh"),
                                CADFileName=STEP)
smoothed = simple.HierarchicalCADSmoother(Input=gmsh, CADFileName=STEP)
render(gmsh, "toy_block_p4_gmsh_input.png", "gmsh's order-4 toy block")
render(smoothed, "toy_block_p4_gmsh_smoothed.png", "gmsh's order-4 toy block, smoothed")
