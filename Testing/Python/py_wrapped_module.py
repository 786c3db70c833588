"""/usr/bin/python3 with the build's PYTHONPATH: the wrapped module imports and runs in a plain
VTK pipeline (ParaView's vtkmodules), and rejects bad input with an error, not a crash."""
import os
import sys

from hierarchicalcadsmoother import vtkHierarchicalCADSmoother
from vtkmodules.vtkCommonCore import vtkCommand, vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_TETRA, vtkPolyData, vtkUnstructuredGrid

points = vtkPoints()
for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]:
    points.InsertNextPoint(p)
grid = vtkUnstructuredGrid()
grid.SetPoints(points)
grid.InsertNextCell(VTK_TETRA, 4, [0, 1, 2, 3])

smoother = vtkHierarchicalCADSmoother()
errors = []
smoother.AddObserver(vtkCommand.ErrorEvent, lambda o, e: errors.append(e))

# Missing CAD file name.
smoother.SetInputData(grid)
assert not smoother.Update(0, None) and len(errors) == 1, errors

# Not an unstructured grid.
errors.clear()
smoother.SetCADFileName(os.path.join(os.environ["HCS_DATA_DIR"], "tiny_box.step"))
smoother.SetInputData(vtkPolyData())
assert not smoother.Update(0, None) and len(errors) == 1, errors

# A nonexistent CAD file.
errors.clear()
smoother.SetInputData(grid)
smoother.SetCADFileName("/nonexistent/model.step")
assert not smoother.Update(0, None) and len(errors) == 1, errors
print("wrapped module: 3 bad inputs rejected with one error each")
sys.exit(0)
