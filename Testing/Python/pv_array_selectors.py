"""pvpython: the smoother's array selectors and CAD file, as the panel shows them.

1. A smoother made before its input has run (the usual script order), or loaded from a state
   saved that way, selects the conventional arrays by name (ParaView used to show "0 (?)",
   "1 (?)", "2 (?)", the input-array indices).
2. Once the input has run, the dimension and tag selectors list only one-component point
   arrays, the parameter selector only two-component ones.
3. The parameter selector's "None" means no parameter array: the run projects the nodes on the
   CAD model (a warning says so) and still untangles the mesh.
4. With its own CAD File Name empty, the smoother uses the CAD file given to the reader
   (passed downstream as field data) and says so in the output messages.
"""
import os
import sys
import tempfile

from paraview import servermanager, simple

simple.LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)
from paraview import simple  # noqa: E402,F811
from vtkmodules.util.misc import calldata_type  # noqa: E402
from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand, vtkOutputWindow  # noqa: E402
from vtkmodules.vtkCommonCore import vtkStringOutputWindow  # noqa: E402

data = os.environ["HCS_DATA_DIR"]
mesh_file = os.path.join(data, "fig1_face.msh")
cad_file = os.path.join(data, "fig1_face.step")
failures = []
SELECTORS = {"CADEntityDimension": 1, "CADEntityTag": 1, "CADParametricCoordinates": 2}


def check(condition, what):
    print(("ok: " if condition else "FAILED: ") + what)
    if not condition:
        failures.append(what)


def selected(proxy, name):
    prop = proxy.GetProperty(name)
    return [prop.GetAssociation(), prop.GetArrayName()]


# 1. Made before the reader ran, then saved and loaded as a state.
reader = simple.GmshCADMeshReader(FileName=mesh_file)
smoother = simple.HierarchicalCADSmoother(Input=reader)
for name in SELECTORS:
    check(selected(smoother, name) == ["POINTS", name],
          "before the input ran, %s selects %s (%s)" % (name, name, selected(smoother, name)))
state = os.path.join(os.environ.get("HCS_TEST_OUTPUT_DIR", tempfile.gettempdir()),
                     "pv_array_selectors.pvsm")
simple.SaveState(state)
simple.ResetSession()
simple.LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)
simple.LoadState(state)
smoother = simple.FindSource("HierarchicalCADSmoother1")
reader = simple.FindSource("GmshCADMeshReader1")
check(smoother is not None and reader is not None, "the state gives the reader and the smoother")
for name in SELECTORS:
    check(selected(smoother, name) == ["POINTS", name],
          "loaded from the state, %s selects %s (%s)" % (name, name, selected(smoother, name)))

# 2. Once the input has run, each selector offers the arrays of its component count.
reader.UpdatePipeline()
arrays = {}
point_data = reader.GetDataInformation().DataInformation.GetPointDataInformation()
for i in range(point_data.GetNumberOfArrays()):
    info = point_data.GetArrayInformation(i)
    arrays[info.GetName()] = info.GetNumberOfComponents()
print("reader point arrays:", arrays)
for name, components in SELECTORS.items():
    domain = smoother.GetProperty(name).SMProperty.GetDomain("array_list")
    domain.Update(None)
    offered = sorted(domain.GetString(i) for i in range(domain.GetNumberOfStrings()))
    expected = sorted(a for a, n in arrays.items() if n == components)
    check(offered == expected and name in offered,
          "%s offers the %d-component point arrays %s" % (name, components, offered))

errors, warnings = [], []


@calldata_type(VTK_STRING)
def on_error(caller, event, text):
    errors.append(text)


@calldata_type(VTK_STRING)
def on_warning(caller, event, text):
    warnings.append(text)


algorithm = smoother.GetClientSideObject()
algorithm.AddObserver(vtkCommand.ErrorEvent, on_error)
algorithm.AddObserver(vtkCommand.WarningEvent, on_warning)

# 3. "None" for the parameters: projection, with a warning; the mesh is still untangled.
smoother.CADFileName = cad_file
smoother.CADParametricCoordinates = ["POINTS", "None"]
smoother.UpdatePipeline()
smoother.UpdatePropertyInformation()
check(not errors, "None: no error")
check(len(warnings) == 1 and "computed by projecting" in warnings[0],
      "None: one warning, the projection: %s" % warnings)
check(smoother.GetPropertyValue("LastUntangled") == 1, "None: untangled all the same")
smoother.CADParametricCoordinates = ["POINTS", "CADParametricCoordinates"]
warnings.clear()
smoother.UpdatePipeline()
check(not errors and not warnings, "the array again: no warning")

# 4. The CAD file of the reader, when the smoother's own is empty.
messages = vtkStringOutputWindow()
previous = vtkOutputWindow.GetInstance()
vtkOutputWindow.SetInstance(messages)
reader.CADFileName = cad_file
smoother.CADFileName = ""
smoother.UpdatePipeline()
vtkOutputWindow.SetInstance(previous)
smoother.UpdatePropertyInformation()
output = servermanager.Fetch(smoother)
check(not errors and not warnings, "no error or warning with the reader's CAD file")
check(smoother.GetPropertyValue("LastCADFileName") == cad_file, "the reader's CAD file is used")
check("using the input's CAD file '%s'" % cad_file in messages.GetOutput(),
      "the output messages say so: %r" % messages.GetOutput().strip())
check("(from the input)" in smoother.GetPropertyValue("LastRunSummary"), "the summary says so")
check(output.GetFieldData().GetAbstractArray("CADFileName").GetValue(0) == cad_file,
      "the output passes the CAD file name on")
reader.CADFileName = ""
smoother.UpdatePipeline()
check(len(errors) == 1 and "No CAD file" in errors[0], "no CAD file anywhere: an error: %s" % errors)

print("\n".join("FAILED: " + f for f in failures) or "all checks passed")
sys.exit(1 if failures else 0)
