"""pvpython: load the plugin by path, run Hierarchical CAD Smoother on a tiny grid, check that a
missing CAD file is an error (not a crash) and that a given CAD file lets the filter run."""
import os
import sys

from paraview import servermanager
from paraview.simple import LoadPlugin

plugin = os.environ["HCS_PLUGIN"]
data_dir = os.environ["HCS_DATA_DIR"]
# Without `ns`, LoadPlugin adds the plugin's constructors to paraview.simple itself.
LoadPlugin(plugin, remote=False)

from paraview import simple  # noqa: E402
from vtkmodules.vtkCommonCore import vtkCommand  # noqa: E402
from vtkmodules.vtkCommonDataModel import VTK_TETRA, vtkUnstructuredGrid  # noqa: E402
from vtkmodules.vtkCommonCore import vtkPoints  # noqa: E402

assert hasattr(simple, "HierarchicalCADSmoother"), "plugin did not register the filter"

# A one-tetrahedron grid made on the client and handed to the pipeline through a
# PVTrivialProducer.
points = vtkPoints()
for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]:
    points.InsertNextPoint(p)
grid = vtkUnstructuredGrid()
grid.SetPoints(points)
grid.InsertNextCell(VTK_TETRA, 4, [0, 1, 2, 3])
producer = simple.TrivialProducer()
producer.GetClientSideObject().SetOutput(grid)

smoother = simple.HierarchicalCADSmoother(Input=producer)
for name in ("CADFileName", "CADEntityDimension", "CADEntityTag", "CADParametricCoordinates",
             "Tolerance", "MaximumSweeps", "AutomaticDelta", "Delta", "SmoothCurves",
             "SmoothSurfaces", "SmoothVolume", "ReprojectInvalidParameters", "NumberOfThreads"):
    assert smoother.GetProperty(name) is not None, "missing property " + name

# No CAD file: the request must fail with an error message, and the process must survive.
algorithm = smoother.GetClientSideObject()
errors = []
algorithm.AddObserver(vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
smoother.UpdatePipeline()
assert errors, "no error was reported for a missing CAD file"
assert algorithm.GetOutputDataObject(0).GetNumberOfPoints() == 0, "output produced without CAD file"
print("missing CAD file rejected with", len(errors), "error event(s)")

# A CAD file but no classification arrays: an error naming them.
smoother.CADFileName = os.path.join(data_dir, "tiny_box.step")
errors.clear()
smoother.UpdatePipeline()
assert errors, "no error was reported for missing classification arrays"
print("missing classification arrays rejected with", len(errors), "error event(s)")

# Classified as interior nodes of the box's solid: the nodes of a lone tetrahedron are on the
# boundary of the mesh, an error naming the first one; as ghost points (frozen: the boundary of
# a piece, not of the mesh) they are accepted, and the filter runs and adds its arrays.
from vtkmodules.vtkCommonCore import vtkIntArray  # noqa: E402
for name, value in (("CADEntityDimension", 3), ("CADEntityTag", 1)):
    array = vtkIntArray()
    array.SetName(name)
    for _ in range(4):
        array.InsertNextValue(value)
    grid.GetPointData().AddArray(array)
grid.Modified()
producer.MarkModified(producer)
# The array selections were initialised when the input had no arrays: choose them now.
smoother.CADEntityDimension = ["POINTS", "CADEntityDimension"]
smoother.CADEntityTag = ["POINTS", "CADEntityTag"]
messages = []


def keep_message(caller, event, text):
    messages.append(text)


keep_message.CallDataType = "string0"
errors.clear()
algorithm.AddObserver(vtkCommand.ErrorEvent, keep_message)
smoother.UpdatePipeline()
assert errors, "no error for boundary nodes classified as interior"
assert any("node 0 is classified as interior" in m for m in messages), messages
print("interior-classified boundary nodes rejected:", messages[-1][:80])
from vtkmodules.vtkCommonCore import vtkUnsignedCharArray  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkDataSetAttributes  # noqa: E402
ghosts = vtkUnsignedCharArray()
ghosts.SetName(vtkDataSetAttributes.GhostArrayName())
for _ in range(4):
    ghosts.InsertNextValue(vtkDataSetAttributes.DUPLICATEPOINT)
grid.GetPointData().AddArray(ghosts)
grid.Modified()
producer.MarkModified(producer)
errors.clear()
smoother.UpdatePipeline()
output = servermanager.Fetch(smoother)
assert not errors, "unexpected error with a classified grid: %s" % errors
assert output.GetNumberOfCells() == 1, output.GetNumberOfCells()
assert output.GetCellData().GetArray("Quality") is not None, "no Quality array"
print("filter ran with CAD file; cells:", output.GetNumberOfCells(), "quality:",
      output.GetCellData().GetArray("Quality").GetValue(0))
sys.exit(0)
