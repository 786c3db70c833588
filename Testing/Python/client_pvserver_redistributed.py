"""The GUI's way: pvpython starts `mpiexec -np 2 pvserver`, Connect()s to it, loads the plugin on
the server, and smooths the gear read in pieces and redistributed by Redistribute DataSet. Both
ranks hold points (coloured by ProcessIdScalars), and the fetched mesh is the serial run's bit for bit
(every point, matched by its global id)."""
import os
import socket
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hcs_mpi_cases as cases  # noqa: E402

from paraview import servermanager, simple  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader  # noqa: E402


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


port = free_port()
log_path = os.path.join(os.environ["HCS_TEST_OUTPUT_DIR"], "client_pvserver.log")
log = open(log_path, "w")
server = subprocess.Popen(
    [os.environ["HCS_MPIEXEC"], "--allow-run-as-root", "--oversubscribe", "-np", "2",
     os.environ["HCS_PVSERVER"], "--server-port=%d" % port, "--force-offscreen-rendering"],
    stdout=log, stderr=subprocess.STDOUT,
    # pvpython is itself an MPI singleton; its launcher variables would confuse mpiexec.
    env={k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))})
failures = []
try:
    # pvserver says when it listens.
    deadline = time.time() + 180
    while "Accepting connection" not in open(log_path).read():
        if time.time() > deadline or server.poll() is not None:
            raise RuntimeError("pvserver did not start: " + open(log_path).read())
        time.sleep(0.5)
    simple.Connect("localhost", port)
    simple.LoadPlugin(os.environ["HCS_PLUGIN"], remote=True)
    from paraview import simple  # noqa: F811  (the server's proxies)

    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    reader = simple.GmshCADMeshReader(FileName=cases.mesh_path("gear4"))
    redistributed = simple.RedistributeDataSet(Input=reader)
    smoother = simple.HierarchicalCADSmoother(Input=redistributed,
                                              CADFileName=cases.cad_path("gear4"),
                                              NumberOfThreads=1,
                                              MaximumSweeps=cases.sweeps("gear4"))
    ids = simple.ProcessIdScalars(Input=smoother)
    ids.UpdatePipeline()
    # The pieces of both ranks, appended on rank 0 and sent to the client. (Fetch(ids) alone
    # brings rank 0's piece only with ParaView 5.11's unstructured grids.)
    gather = servermanager.filters.ReductionFilter(Input=ids, PostGatherHelperName="vtkAppendFilter")
    result = servermanager.Fetch(gather, 0)

    reference = vtkXMLUnstructuredGridReader()
    reference.SetFileName(cases.reference_path("gear4"))
    reference.Update()
    ref = reference.GetOutput()
    ref_xyz = vtk_to_numpy(ref.GetPoints().GetData())
    ref_par = vtk_to_numpy(ref.GetPointData().GetArray("CADParametricCoordinates"))
    gid = vtk_to_numpy(result.GetPointData().GetGlobalIds())
    xyz = vtk_to_numpy(result.GetPoints().GetData())
    par = vtk_to_numpy(result.GetPointData().GetArray("CADParametricCoordinates"))
    process = vtk_to_numpy(result.GetPointData().GetArray("ProcessId"))
    differing = np.count_nonzero(~(np.all(xyz == ref_xyz[gid], axis=1) &
                                   np.all(par == ref_par[gid], axis=1)))
    if ranks != 2:
        failures.append("the server has %d ranks, expected 2" % ranks)
    if set(np.unique(process)) != {0, 1}:
        failures.append("points on ranks %s, expected both" % np.unique(process))
    if differing:
        failures.append("%d points differ from the serial run" % differing)
    if len(np.unique(gid)) != ref.GetNumberOfPoints():
        failures.append("%d distinct points fetched, serial %d"
                        % (len(np.unique(gid)), ref.GetNumberOfPoints()))
    if result.GetNumberOfCells() != ref.GetNumberOfCells():
        failures.append("%d cells fetched, serial %d" % (result.GetNumberOfCells(),
                                                         ref.GetNumberOfCells()))
    print("pvserver with %d ranks: points per rank %s; %s" % (
        ranks, np.bincount(process.astype(int)),
        "; ".join(failures) or "bit-identical to serial"))
    simple.Disconnect()
finally:
    log.close()
    server.terminate()
    try:
        server.wait(timeout=30)
    except subprocess.TimeoutExpired:
        server.kill()
sys.exit(1 if failures else 0)
