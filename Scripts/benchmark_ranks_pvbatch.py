"""One rank of Scripts/benchmark_ranks.py (mpiexec pvbatch --symmetric runs it on every rank):
reads HCS_BENCH_INPUT (a .pvtu of pieces), smooths it with one thread per rank and writes
HCS_BENCH_OUT-rank<r>.json (request seconds and CPU seconds, peak memory before reading, after
reading and at the end, the global history on rank 0, the colours) and .npz (this rank's points
by global id, for the bit-identity check)."""
import json
import os
import resource
import time

import numpy as np
from paraview import simple
from paraview.modules.vtkRemotingCore import vtkProcessModule

simple.LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)
from paraview import simple  # noqa: E402,F811
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkParallelCore import vtkMultiProcessController  # noqa: E402


def peak_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


module = vtkProcessModule.GetProcessModule()
rank, ranks = module.GetPartitionId(), module.GetNumberOfLocalPartitions()
controller = vtkMultiProcessController.GetGlobalController()
baseline = peak_mib()
path = os.environ["HCS_BENCH_INPUT"]
if path.endswith(".pvtu"):
    reader = simple.XMLPartitionedUnstructuredGridReader(FileName=[path])
else:
    reader = simple.XMLUnstructuredGridReader(FileName=[path])
smoother = simple.HierarchicalCADSmoother(Input=reader, CADFileName=os.environ["HCS_BENCH_CAD"],
                                          NumberOfThreads=1,
                                          MaximumSweeps=int(os.environ["HCS_BENCH_SWEEPS"]))
reader.UpdatePipeline()
read = peak_mib()
controller.Barrier()
start = time.perf_counter()
cpu = resource.getrusage(resource.RUSAGE_SELF)
smoother.UpdatePipeline()
seconds = time.perf_counter() - start
after = resource.getrusage(resource.RUSAGE_SELF)
cpu_seconds = after.ru_utime + after.ru_stime - cpu.ru_utime - cpu.ru_stime

algorithm = smoother.GetClientSideObject()
out = algorithm.GetOutputDataObject(0)
table = algorithm.GetOutputDataObject(1)
history = [{table.GetColumnName(c): table.GetValue(r, c).ToDouble()
            for c in range(table.GetNumberOfColumns())} for r in range(table.GetNumberOfRows())]
ids = out.GetPointData().GetArray("GlobalPointIds")
points = vtk_to_numpy(out.GetPoints().GetData()) if out.GetNumberOfPoints() else np.zeros((0, 3))
np.savez("%s-rank%d.npz" % (os.environ["HCS_BENCH_OUT"], rank), points=points,
         ids=vtk_to_numpy(ids) if ids is not None else np.arange(len(points)))
dimension = out.GetPointData().GetArray("CADEntityDimension")
by_dimension = np.bincount(vtk_to_numpy(dimension).astype(int), minlength=4).tolist() \
    if dimension is not None and out.GetNumberOfPoints() else [0, 0, 0, 0]
json.dump({"rank": rank, "ranks": ranks, "request_seconds": seconds, "baseline_mib": baseline,
           "read_mib": read,
           "peak_mib": peak_mib(), "cpu_seconds": cpu_seconds,
           "nodes_by_dimension": by_dimension, "history": history,
           "points": int(out.GetNumberOfPoints()), "cells": int(out.GetNumberOfCells()),
           "colours": int(out.GetFieldData().GetArray("SmootherColours").GetValue(0))},
          open("%s-rank%d.json" % (os.environ["HCS_BENCH_OUT"], rank), "w"))
