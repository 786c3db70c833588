# ranks: 2 3
"""pvbatch --symmetric: progress and abort of a distributed smoothing. Every rank reports the same
progress fractions (those of the whole mesh: the ranks step through the colours together), never
backwards. When the last rank alone asks to stop (its AbortExecute set from a progress observer,
as ParaView's abort does), every rank stops at the same point, in the same sweep, without
hanging, and the pieces still fit: the copies of the interface nodes equal their owners'."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hcs_mpi_cases as cases  # noqa: E402

from hierarchicalcadsmoother import vtkGmshCADMeshReader, vtkHierarchicalCADSmoother  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkCommand  # noqa: E402
from vtkmodules.vtkParallelCore import vtkMultiProcessController  # noqa: E402

controller = vtkMultiProcessController.GetGlobalController()
rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
out_dir = os.path.join(os.environ["HCS_TEST_OUTPUT_DIR"], "mpi_abort_np%d" % ranks)
os.makedirs(out_dir, exist_ok=True)


def run(abort_at):
    reader = vtkGmshCADMeshReader()
    reader.SetFileName(cases.mesh_path("gear"))
    smoother = vtkHierarchicalCADSmoother()
    smoother.SetInputConnection(reader.GetOutputPort())
    smoother.SetCADFileName(cases.cad_path("gear"))
    smoother.SetNumberOfThreads(1)
    fractions = []

    def on_progress(caller, event):
        fractions.append(caller.GetProgress())
        if rank == ranks - 1 and abort_at is not None and caller.GetProgress() > abort_at:
            caller.SetAbortExecute(1)

    smoother.AddObserver(vtkCommand.ProgressEvent, on_progress)
    smoother.UpdatePiece(rank, ranks, 0)  # as ParaView asks: piece r of N on rank r
    return smoother, fractions


failures = []
smoother, fractions = run(abort_at=0.3)
out = smoother.GetOutputDataObject(0)
message = out.GetFieldData().GetAbstractArray("SmootherMessage")
message = message.GetValue(0) if message else "(no message)"
sweeps = out.GetFieldData().GetArray("SmootherSweeps")
points = out.GetPointData()
np.savez(os.path.join(out_dir, "rank%d.npz" % rank),
         fractions=np.array(fractions), message=np.array(message),
         sweeps=np.array(sweeps.GetValue(0) if sweeps else -1),
         gid=vtk_to_numpy(points.GetGlobalIds()) if points.GetGlobalIds() else np.zeros(0),
         xyz=vtk_to_numpy(out.GetPoints().GetData()) if out.GetPoints() else np.zeros((0, 3)))
print("rank %d: %s after %d progress reports" % (rank, message, len(fractions)))
controller.Barrier()
if rank == 0:
    parts = [dict(np.load(os.path.join(out_dir, "rank%d.npz" % r))) for r in range(ranks)]
    for r, part in enumerate(parts):
        if "aborted" not in str(part["message"]):
            failures.append("rank %d did not stop: %s" % (r, part["message"]))
        if not np.array_equal(part["fractions"], parts[0]["fractions"]):
            failures.append("rank %d reported other progress fractions than rank 0" % r)
        if np.any(np.diff(part["fractions"]) < 0):
            failures.append("rank %d: progress went backwards" % r)
        if str(part["message"]) != str(parts[0]["message"]):
            failures.append("rank %d stopped elsewhere: %s" % (r, part["message"]))
    # Every copy of a node, on any rank, at its owner's position.
    where = {}
    for r, part in enumerate(parts):
        for g, x in zip(part["gid"], part["xyz"]):
            if g in where and not np.array_equal(where[g], x):
                failures.append("node %d differs between ranks after the abort" % g)
                break
            where[g] = x
    if len(parts[0]["fractions"]) < 3:
        failures.append("too few progress reports: %d" % len(parts[0]["fractions"]))
    print("; ".join(failures) or "every rank stopped together, pieces consistent")
if failures:
    sys.exit(1)
