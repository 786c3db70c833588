"""Runs Hierarchical CAD Smoother through paraview.simple on a bundled example."""
import os
import sys

from paraview import servermanager, simple

root = sys.argv[1]
plugin = os.path.join(os.environ["PV_PLUGIN_PATH"], "HierarchicalCADSmoother.so")
simple.LoadPlugin(plugin, remote=False)

from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIntArray, vtkPoints  # noqa: E402
from vtkmodules.vtkCommonDataModel import VTK_TETRA, vtkUnstructuredGrid  # noqa: E402

# A single tetrahedron in the corner of the bundled unit box, its nodes on the box's vertices.
points = vtkPoints()
for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]:
    points.InsertNextPoint(p)
grid = vtkUnstructuredGrid()
grid.SetPoints(points)
grid.InsertNextCell(VTK_TETRA, 4, [0, 1, 2, 3])
dimension, tag, params = vtkIntArray(), vtkIntArray(), vtkDoubleArray()
dimension.SetName("CADEntityDimension")
tag.SetName("CADEntityTag")
params.SetName("CADParametricCoordinates")
params.SetNumberOfComponents(2)
for i in range(4):
    dimension.InsertNextValue(0)
    tag.InsertNextValue(i + 1)
    params.InsertNextTuple2(0.0, 0.0)
for array in (dimension, tag, params):
    grid.GetPointData().AddArray(array)

producer = simple.TrivialProducer()
producer.GetClientSideObject().SetOutput(grid)
smoother = simple.HierarchicalCADSmoother(Input=producer,
                                          CADFileName=os.path.join(root, "Data", "tiny_box.step"))
smoother.UpdatePipeline()
result = servermanager.Fetch(smoother)
print("Hierarchical CAD Smoother: %d points, %d cells" %
      (result.GetNumberOfPoints(), result.GetNumberOfCells()))
sys.exit(0 if result.GetNumberOfCells() == 1 else 1)
