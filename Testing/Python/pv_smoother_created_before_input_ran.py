"""pvpython: the usual script order, a filter created on a reader that has not run yet.

ParaView then cannot pick the input arrays (the reader's arrays are unknown) and leaves a
meaningless selection; the filter must still find the conventional CADEntityDimension /
CADEntityTag / CADParametricCoordinates arrays, run without an error or warning, and smooth."""
import os
import sys

from paraview import servermanager, simple

simple.LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)
from paraview import simple  # noqa: E402,F811
from vtkmodules.vtkCommonCore import vtkCommand  # noqa: E402

data = os.environ["HCS_DATA_DIR"]
reader = simple.GmshCADMeshReader(FileName=os.path.join(data, "fig1_face.msh"))
smoother = simple.HierarchicalCADSmoother(Input=reader,
                                          CADFileName=os.path.join(data, "fig1_face.step"))
# (Default options: the run converges, so any warning would be about the arrays.)
events = []
algorithm = smoother.GetClientSideObject()
for event in (vtkCommand.ErrorEvent, vtkCommand.WarningEvent):
    algorithm.AddObserver(event, lambda caller, name: events.append(name))
smoother.UpdatePipeline()
output = servermanager.Fetch(smoother)
failures = []
if events:
    failures.append("error or warning events: %s" % events)
if output.GetNumberOfCells() != 144 or output.GetCellData().GetArray("Quality") is None:
    failures.append("no smoothed output")
history = servermanager.Fetch(smoother, idx=1)
if history.GetNumberOfRows() < 2:
    failures.append("no sweep ran: %d history rows" % history.GetNumberOfRows())
print("\n".join(failures) or "filter created before its input ran: smoothed, no warning")
sys.exit(1 if failures else 0)
