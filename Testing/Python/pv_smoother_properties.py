"""pvpython: the Hierarchical CAD Smoother proxy end to end on the paper's Fig. 1 mesh.

Reads Data/fig1_face.msh with the plugin's reader proxy, sets EVERY property of the smoother
explicitly (so a property whose XML command or element type is wrong shows up here), and checks
that each value reached the VTK object, that the output carries the quality arrays and no
inverted cell, that the history table comes out of port 1, that MaximumSweeps = 0 leaves the
points as read, that the boundary switches really fix the boundary, and that a bad CAD file name
is an error (not a crash, not an output).
"""
import os
import sys

from paraview import servermanager
from paraview.simple import LoadPlugin

LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)

from paraview import simple  # noqa: E402
from vtkmodules.numpy_interface import dataset_adapter as dsa  # noqa: E402
from vtkmodules.vtkCommonCore import vtkCommand  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkDataObject  # noqa: E402
import numpy  # noqa: E402

data_dir = os.environ["HCS_DATA_DIR"]
mesh_file = os.path.join(data_dir, "fig1_face.msh")
cad_file = os.path.join(data_dir, "fig1_face.step")

failures = []


def check(condition, what):
    if condition:
        print("ok:", what)
    else:
        print("FAILED:", what)
        failures.append(what)


reader = simple.GmshCADMeshReader(FileName=mesh_file)
reader.CADFileName = cad_file
reader.UpdatePipeline()
read = dsa.WrapDataObject(servermanager.Fetch(reader))
read_points = numpy.array(read.Points)
dimension = numpy.array(read.PointData["CADEntityDimension"])
check(read.GetNumberOfCells() == 144, "reader gives the 144 quads")

smoother = simple.HierarchicalCADSmoother(Input=reader)
settings = {
    "CADFileName": cad_file,
    "CADEntityDimension": ["POINTS", "CADEntityDimension"],
    "CADEntityTag": ["POINTS", "CADEntityTag"],
    "CADParametricCoordinates": ["POINTS", "CADParametricCoordinates"],
    "Tolerance": 1e-4,
    "MaximumSweeps": 300,
    "AutomaticDelta": 1,
    "Delta": 2e-3,
    # paraview.simple names properties after their labels, which match the C++ setters.
    "SmoothCurves": 1,
    "SmoothSurfaces": 1,
    "SmoothVolume": 1,
    "ReprojectInvalidParameters": 0,
    "NumberOfThreads": 2,
}
check(sorted(settings) == sorted(set(smoother.ListProperties()) - {"Input"}),
      "the test sets every property: %s" % sorted(smoother.ListProperties()))
for name, value in settings.items():
    setattr(smoother, name, value)
smoother.UpdateVTKObjects()

# Every property reached the VTK object (the XML commands are right). The plugin's class is not
# Python-wrapped in pvpython, so its values are read from its PrintSelf.
algorithm = smoother.GetClientSideObject()
printed = {}
for line in str(algorithm).splitlines():
    key, _, value = line.strip().partition(": ")
    printed.setdefault(key, value)
expected = {"CADFileName": cad_file, "Tolerance": 1e-4, "MaximumSweeps": 300,
            "AutomaticDelta": 1, "Delta": 2e-3, "SmoothCurves": 1, "SmoothSurfaces": 1,
            "SmoothVolume": 1, "ReprojectInvalidParameters": 0, "NumberOfThreads": 2}
for key, value in expected.items():
    got = printed.get(key)
    same = got == value if isinstance(value, str) else got is not None and float(got) == value
    check(same, "%s reached the filter (%s)" % (key, got))
for index, array in enumerate(("CADEntityDimension", "CADEntityTag", "CADParametricCoordinates")):
    info = algorithm.GetInputArrayInformation(index)
    check(info.Get(vtkDataObject.FIELD_NAME()) == array, "input array %d is %s" % (index, array))

errors = []
algorithm.AddObserver(vtkCommand.ErrorEvent, lambda caller, event: errors.append(event))

smoother.UpdatePipeline()
output = dsa.WrapDataObject(servermanager.Fetch(smoother))
check(not errors, "no error on a valid run")
check(output.GetNumberOfCells() == 144, "output has the input's cells")
for name in ("Quality", "Distortion", "Inverted", "MinimumScaledJacobian"):
    check(output.CellData[name] is not None and len(output.CellData[name]) == 144,
          "cell array %s present" % name)
inverted = int(numpy.sum(numpy.array(output.CellData["Inverted"]) != 0))
print("hierarchical: %d inverted, minimum quality %.4f, mean %.4f"
      % (inverted, numpy.min(output.CellData["Quality"]), numpy.mean(output.CellData["Quality"])))
check(inverted == 0, "no inverted cell after hierarchical smoothing")
moved = numpy.linalg.norm(numpy.array(output.Points) - read_points, axis=1)
check(numpy.all(moved[dimension == 0] == 0.0), "CAD vertex nodes unchanged")
check(numpy.any(moved[dimension == 1] > 0.0), "curve nodes slid")

history = servermanager.Fetch(smoother, idx=1)
check(history is not None and history.IsA("vtkTable"), "port 1 is a vtkTable")
rows = history.GetNumberOfRows() if history is not None else 0
check(rows >= 2, "history has the input row and sweeps (%d rows)" % rows)
sweep_column = history.GetColumnByName("Sweep") if rows else None
check(sweep_column is not None and sweep_column.GetValue(0) == 0, "history row 0 is sweep 0")
sweeps = output.FieldData["SmootherSweeps"]
check(sweeps is not None and int(sweeps[0]) == rows - 1, "SmootherSweeps = history rows - 1")
check(sweeps is not None and int(sweeps[0]) <= 300, "MaximumSweeps bounds the sweeps")

# Fixed boundary through the proxy switches: curve nodes stay where they were read.
smoother.SmoothCurves = 0
smoother.SmoothSurfaces = 0
smoother.UpdatePipeline()
fixed = dsa.WrapDataObject(servermanager.Fetch(smoother))
fixed_moved = numpy.linalg.norm(numpy.array(fixed.Points) - read_points, axis=1)
check(numpy.all(fixed_moved[dimension <= 1] == 0.0), "fixed boundary keeps every boundary node")
check(numpy.any(fixed_moved[dimension == 2] > 0.0), "fixed boundary moves the interior")
smoother.SmoothCurves = 1
smoother.SmoothSurfaces = 1

# No sweep: the points are the input's.
smoother.MaximumSweeps = 0
smoother.UpdatePipeline()
unchanged = dsa.WrapDataObject(servermanager.Fetch(smoother))
check(numpy.array_equal(numpy.array(unchanged.Points), read_points),
      "MaximumSweeps = 0 leaves the points unchanged")
check(unchanged.CellData["Quality"] is not None, "MaximumSweeps = 0 still measures the quality")
smoother.MaximumSweeps = 300

# A bad CAD file is an error event and no output, and the session survives it.
errors.clear()
smoother.CADFileName = os.path.join(data_dir, "no_such_model.step")
smoother.UpdatePipeline()
check(len(errors) > 0, "a bad CAD file name reports an error")
check(algorithm.GetOutputDataObject(0).GetNumberOfPoints() == 0,
      "a bad CAD file name gives no output")
smoother.CADFileName = cad_file
errors.clear()
smoother.UpdatePipeline()
check(not errors and algorithm.GetOutputDataObject(0).GetNumberOfPoints() == read.GetNumberOfPoints(),
      "the filter runs again after the error")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
sys.exit(0)
