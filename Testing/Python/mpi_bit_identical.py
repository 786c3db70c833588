# ranks: 1 2 3 4
"""pvbatch --symmetric on N ranks: the smoother on a partitioned mesh gives every point (every
copy on every rank) the serial run's coordinates and parameters bit for bit, and the serial run's
quality statistics; the output stays partitioned; the history is global and on rank 0 only.

The serial reference is hcsmooth's (mpi_serial_reference.py). The partitions: the reader's own
pieces, ParaView's Redistribute DataSet of them, and a .pvtu of 3 pieces (on 4 ranks one rank
gets none). Each rank count runs its own mix of the gear (hexahedra, 85 % inverted) and the
propeller (tetrahedra, a B-spline blade), to convergence or for a few sweeps, with 1 or 2 threads
per rank; 2D planar quads (Fig. 1) on 1 and 2 ranks; gmsh's order-4 toy block (Lagrange
hexahedra) on 2 and 3 ranks. A run with 2 threads per rank fails when a
rank may use fewer cores than that (a rank bound to one core, as OpenMPI binds 2 ranks unless
told --bind-to none, would run its TBB arena on one thread and test nothing of the threads)."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hcs_mpi_cases as cases  # noqa: E402

from paraview import simple  # noqa: E402
from paraview.modules.vtkRemotingCore import vtkProcessModule  # noqa: E402

simple.LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)
from paraview import simple  # noqa: E402,F811
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader  # noqa: E402
from vtkmodules.vtkParallelCore import vtkMultiProcessController  # noqa: E402

module = vtkProcessModule.GetProcessModule()
rank, ranks = module.GetPartitionId(), module.GetNumberOfLocalPartitions()
controller = vtkMultiProcessController.GetGlobalController()
out_dir = os.path.join(os.environ["HCS_TEST_OUTPUT_DIR"], "mpi_bit_identical_np%d" % ranks)
os.makedirs(out_dir, exist_ok=True)

# (case, partition, threads per rank) for each rank count.
RUNS = {
    1: [("gear4", "reader", 1), ("propeller6", "pvtu", 1), ("fig1", "reader", 1)],
    2: [("gear4", "redistribute", 2), ("propeller", "reader", 1), ("fig1", "reader", 1),
        ("toyp4", "redistribute", 1)],
    3: [("gear", "reader", 1), ("propeller6", "pvtu", 1), ("propeller6", "redistribute", 1),
        ("toyp4", "reader", 1)],
    4: [("gear4", "reader", 1), ("gear4", "redistribute", 1), ("propeller6", "pvtu", 1)],
}


def source(case, partition, proxies):
    if partition == "pvtu":
        proxies.append(simple.XMLPartitionedUnstructuredGridReader(FileName=[cases.pvtu_path()]))
        return proxies[-1]
    proxies.append(simple.GmshCADMeshReader(FileName=cases.mesh_path(case)))
    if partition == "redistribute":
        proxies.append(simple.RedistributeDataSet(Input=proxies[-1]))
    return proxies[-1]


def smooth(case, partition, threads, proxies):
    """This rank's output: global ids, points, parameters, and what the checks need."""
    smoother = simple.HierarchicalCADSmoother(Input=source(case, partition, proxies),
                                              CADFileName=cases.cad_path(case),
                                              NumberOfThreads=threads,
                                              MaximumSweeps=cases.sweeps(case))
    proxies.append(smoother)
    smoother.UpdatePipeline()
    out = smoother.GetClientSideObject().GetOutputDataObject(0)
    history = smoother.GetClientSideObject().GetOutputDataObject(1)
    points = out.GetPointData()
    statistics = out.GetFieldData().GetArray("AllCellsQualityStatistics")
    return dict(
        # One piece: the reader's whole mesh, numbered as the serial run (no ids needed).
        gid=(vtk_to_numpy(points.GetGlobalIds()).astype(np.int64) if points.GetGlobalIds()
             else np.arange(out.GetNumberOfPoints())),
        xyz=vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64),
        par=vtk_to_numpy(points.GetArray("CADParametricCoordinates")),
        cells=np.array(out.GetNumberOfCells()),
        rows=np.array(history.GetNumberOfRows()),
        sweeps=np.array(out.GetFieldData().GetArray("SmootherSweeps").GetValue(0)),
        statistics=vtk_to_numpy(statistics) if statistics else np.zeros((1, 7)),
        cores=np.array(len(os.sched_getaffinity(0))))


def read_reference(case):
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(cases.reference_path(case))
    reader.Update()
    grid = reader.GetOutput()
    return dict(
        xyz=vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64),
        par=vtk_to_numpy(grid.GetPointData().GetArray("CADParametricCoordinates")),
        cells=grid.GetNumberOfCells(),
        sweeps=grid.GetFieldData().GetArray("SmootherSweeps").GetValue(0),
        statistics=vtk_to_numpy(grid.GetFieldData().GetArray("AllCellsQualityStatistics")))


def compare(name, case, partition, threads, parts):
    """Rank 0: every rank's points against the serial run."""
    ref = read_reference(case)
    problems = []
    for r, part in enumerate(parts):
        if int(part["cores"]) < threads:
            problems.append("rank %d may run on %d core(s) only: its %d threads would be one"
                            % (r, int(part["cores"]), threads))
    differing = 0
    covered = np.zeros(len(ref["xyz"]), dtype=bool)
    for r, part in enumerate(parts):
        gid = part["gid"]
        if len(gid) and (gid.min() < 0 or gid.max() >= len(ref["xyz"])):
            problems.append("rank %d has global ids outside the mesh" % r)
            continue
        same = np.all(part["xyz"] == ref["xyz"][gid], axis=1) & \
            np.all(part["par"] == ref["par"][gid], axis=1)
        differing += int(np.count_nonzero(~same))
        covered[gid] = True
        if not np.array_equal(part["statistics"], ref["statistics"]):
            problems.append("rank %d: quality statistics %s differ from the serial %s"
                            % (r, part["statistics"], ref["statistics"]))
        if int(part["sweeps"]) != ref["sweeps"]:
            problems.append("rank %d: %d sweeps, serial %d" % (r, part["sweeps"], ref["sweeps"]))
        if int(part["rows"]) != (int(part["sweeps"]) + 1 if r == 0 else 0):
            problems.append("rank %d: history of %d rows" % (r, part["rows"]))
        if ranks > 1 and partition != "pvtu" and int(part["cells"]) == 0:
            problems.append("rank %d has no cells: the output is not partitioned" % r)
    if differing:
        problems.append("%d points differ from the serial run" % differing)
    if not covered.all():
        problems.append("%d serial points are on no rank" % np.count_nonzero(~covered))
    total = sum(int(p["cells"]) for p in parts)
    if total != ref["cells"]:
        problems.append("%d cells over the ranks, serial %d" % (total, ref["cells"]))
    print("%-36s %s" % (name, "; ".join(problems) or "bit-identical to serial (%d points on %d "
                                                     "ranks)" % (len(ref["xyz"]), ranks)))
    return problems


failures = []
for case, partition, threads in RUNS[ranks]:
    name = "%s/%s/np%d/%dthreads" % (case, partition, ranks, threads)
    proxies = []
    mine = smooth(case, partition, threads, proxies)
    path = os.path.join(out_dir, "%s_%s_rank%d.npz" % (case, partition, rank))
    np.savez(path, **mine)
    controller.Barrier()
    if rank == 0:
        parts = [dict(np.load(os.path.join(out_dir, "%s_%s_rank%d.npz" % (case, partition, r))))
                 for r in range(ranks)]
        failures += compare(name, case, partition, threads, parts)
    controller.Barrier()
    for proxy in reversed(proxies):
        simple.Delete(proxy)

if failures:
    # Leaving before MPI is finalized makes mpiexec report the failure and exit non-zero.
    sys.exit(1)
