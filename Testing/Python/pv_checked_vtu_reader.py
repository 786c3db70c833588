"""pvpython: the plugin's Checked VTU Reader refuses every input of Testing/Data/vtu_crashers
with one error message (the session goes on to the next one, where ParaView's own XML Unstructured Grid
Reader would crash or hang on each, see py_vtu_crashers.py), and reads a valid .vtu as ParaView's
reader does."""
import os
import subprocess
import sys

from paraview import servermanager, simple
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING

simple.LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)
data = os.environ["HCS_DATA_DIR"]
out_dir = os.environ["HCS_TEST_OUTPUT_DIR"]
crashers = os.path.join(data, "..", "Testing", "Data", "vtu_crashers")
failures = []
messages = []


@calldata_type(VTK_STRING)
def on_error(caller, event, message):
    messages.append(message)


names = sorted(f for f in os.listdir(crashers) if f.endswith(".vtu"))
for name in names:
    messages.clear()
    # The observer first, then the file: its information and data requests are both heard.
    reader = simple.CheckedVTUReader()
    reader.GetClientSideObject().AddObserver("ErrorEvent", on_error)
    reader.FileName = os.path.join(crashers, name)
    reader.UpdatePipeline()
    output = servermanager.Fetch(reader)
    # Said once: the data request after the refused information request does not repeat it.
    refused = sum("line " in m for m in messages) == 1 and \
        (output is None or output.GetNumberOfCells() == 0)
    print(("refused: " if refused else "FAILED: not refused: ") + name, messages[:1])
    if not refused:
        failures.append(name)
    simple.Delete(reader)
if not names:
    failures.append("no regression inputs in " + crashers)

valid = os.path.join(out_dir, "pv_checked_valid.vtu")
subprocess.run([os.path.join(os.environ["HCS_BINARY_DIR"], "bin", "hcsmooth"),
                os.path.join(data, "tiny_box.msh"), "--cad", os.path.join(data, "tiny_box.step"),
                "-o", valid, "--max-sweeps", "2"], check=True, capture_output=True)
grids = [servermanager.Fetch(proxy) for proxy in
         (simple.XMLUnstructuredGridReader(FileName=[valid]),
          simple.CheckedVTUReader(FileName=valid))]
same = all(g is not None for g in grids) and \
    grids[0].GetNumberOfCells() == grids[1].GetNumberOfCells() > 0 and \
    grids[0].GetNumberOfPoints() == grids[1].GetNumberOfPoints() and \
    grids[0].GetPointData().GetNumberOfArrays() == grids[1].GetPointData().GetNumberOfArrays()
print(("ok: " if same else "FAILED: ") + "a valid file reads as with ParaView's reader")
if not same:
    failures.append("valid file")

if failures:
    print("FAILED:", failures)
    sys.exit(1)
print("Checked VTU Reader: every regression input refused, the session alive")
