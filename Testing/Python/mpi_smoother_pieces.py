"""pvbatch under MPI (2 processes, --symmetric): the reader's whole mesh is piece 0 and the other
piece is empty; the smoother smooths piece 0 and passes the empty piece through without an error
(it used to fail there with "no 2D or 3D cells")."""
import os
import sys

from paraview import simple
from paraview.modules.vtkRemotingCore import vtkProcessModule
from vtkmodules.vtkCommonCore import vtkCommand

simple.LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)
from paraview import simple  # noqa: E402,F811

module = vtkProcessModule.GetProcessModule()
rank, size = module.GetPartitionId(), module.GetNumberOfLocalPartitions()
data = os.environ["HCS_DATA_DIR"]
reader = simple.GmshCADMeshReader(FileName=os.path.join(data, "fig1_face.msh"))
reader.UpdatePipeline()
smoother = simple.HierarchicalCADSmoother(Input=reader,
                                          CADFileName=os.path.join(data, "fig1_face.step"))
errors = []
smoother.GetClientSideObject().AddObserver(vtkCommand.ErrorEvent,
                                           lambda caller, event: errors.append(event))
smoother.UpdatePipeline()
local = smoother.GetClientSideObject().GetOutputDataObject(0)
cells = local.GetNumberOfCells()
failures = []
if size != 2:
    failures.append("expected 2 processes, got %d" % size)
if errors:
    failures.append("errors: %s" % errors)
if rank == 0:
    quality = local.GetCellData().GetArray("Quality")
    inverted = local.GetCellData().GetArray("Inverted")
    if cells != 144 or quality is None:
        failures.append("piece 0 should hold the 144 smoothed quads, has %d cells" % cells)
    elif sum(inverted.GetValue(c) for c in range(cells)) != 0:
        failures.append("piece 0 still has inverted quads")
elif cells != 0:
    failures.append("piece %d should be empty, has %d cells" % (rank, cells))
print("rank %d/%d: %d cells; %s" % (rank, size, cells, "; ".join(failures) or "ok"))
if failures:
    # Leaving before MPI is finalized makes mpiexec report the failure and exit non-zero; on
    # success the script just ends so that pvbatch finalizes MPI normally.
    sys.exit(1)
