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
    "ActiveSetFraction": 0.0,  # the defaults: every node every sweep, the paper's objective
    "DistortionExponent": 2.0,
    "AutomaticDelta": 1,
    "Delta": 2e-3,
    # paraview.simple names properties after their labels, which match the C++ setters.
    "SmoothCurves": 1,
    "SmoothSurfaces": 1,
    "SmoothVolume": 1,
    "ReprojectInvalidParameters": 0,
    "NumberOfThreads": 2,
}
settable = [name for name in smoother.ListProperties()
            if name != "Input" and not smoother.GetProperty(name).SMProperty.GetInformationOnly()]
check(sorted(settings) == sorted(settable), "the test sets every property: %s" % sorted(settable))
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

# Where the nodes moved: Displacement is output minus input (the active vectors); the stage
# that moved a node follows its CAD dimension (a planar 2D mesh: face nodes are the volume).
displacement = numpy.array(output.PointData["Displacement"])
check(numpy.array_equal(displacement, numpy.array(output.Points) - read_points),
      "Displacement = smoothed - input points")
check(output.GetPointData().GetVectors() is not None
      and output.GetPointData().GetVectors().GetName() == "Displacement",
      "Displacement is the active vectors")
check(output.GetCellData().GetScalars() is not None
      and output.GetCellData().GetScalars().GetName() == "Quality", "Quality is the active scalars")
stage = numpy.array(output.PointData["SmoothingStage"])
moved_nodes = numpy.any(displacement != 0.0, axis=1)
expected_stage = numpy.where(dimension == 1, 1, numpy.where(dimension == 2, 3, 0)) * moved_nodes
check(numpy.array_equal(stage, expected_stage), "SmoothingStage: 1 on curves, 3 in the face, "
      "0 where nothing moved (%d curve, %d face nodes moved)"
      % (numpy.sum(stage == 1), numpy.sum(stage == 3)))

# The last run, read back through the information properties (the panel's summary), against
# the history and field data written by other code paths.
smoother.UpdatePropertyInformation()
last = {name: smoother.GetPropertyValue(name) for name in (
    "LastSweeps", "LastConverged", "LastUntangled", "LastInvertedBefore", "LastInvertedAfter",
    "LastSeconds", "LastCADFileName", "LastRunSummary")}
print("last run:", last)
inverted_column = history.GetColumnByName("InvertedCount")
check(last["LastSweeps"] == rows - 1, "LastSweeps = history rows - 1")
check(last["LastConverged"] == int(output.FieldData["SmootherConverged"][0]),
      "LastConverged = field data SmootherConverged")
check(last["LastInvertedBefore"] == inverted_column.GetValue(0) == 8,
      "LastInvertedBefore = the 8 inverted quads of Fig. 1")
check(last["LastInvertedAfter"] == inverted_column.GetValue(rows - 1) == 0,
      "LastInvertedAfter = 0")
check(last["LastUntangled"] == 1, "LastUntangled")
check(abs(last["LastSeconds"] - history.GetColumnByName("Seconds").GetValue(rows - 1)) < 1e-12,
      "LastSeconds = the history's last Seconds")
check(last["LastCADFileName"] == cad_file, "LastCADFileName is the CAD File Name")
check("Untangled: 8 inverted cells before, 0 after" in last["LastRunSummary"]
      and "fig1_face.step" in last["LastRunSummary"], "the summary says untangled and the CAD")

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
check(not numpy.any(numpy.array(unchanged.PointData["SmoothingStage"])),
      "MaximumSweeps = 0: no node has a stage")
smoother.MaximumSweeps = 300

# A bad CAD file is an error event and no output, and the session survives it.
errors.clear()
smoother.CADFileName = os.path.join(data_dir, "no_such_model.step")
smoother.UpdatePipeline()
check(len(errors) > 0, "a bad CAD file name reports an error")
smoother.UpdatePropertyInformation()
check(smoother.GetPropertyValue("LastRunSummary").startswith("The last run failed"),
      "the summary says the run failed")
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
