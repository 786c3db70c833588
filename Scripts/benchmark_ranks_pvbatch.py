"""One rank of Scripts/benchmark_ranks.py (mpiexec pvbatch --symmetric runs it on every rank):
reads HCS_BENCH_INPUT (a .pvtu of pieces), smooths it with one thread per rank and writes
HCS_BENCH_OUT-rank<r>.json (request seconds and CPU seconds, peak memory before reading, after
reading and at the end, the peak of the anonymous resident memory, the global history on rank 0,
the colours) and .npz (this rank's points by global id, for the bit-identity check)."""
import json
import os
import resource
import subprocess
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


# The peak of the anonymous resident memory (heap and the like: what this rank's piece needs),
# sampled every 10 ms by a child, since the kernel keeps only the peak of the whole resident
# set, whose file-backed part (the libraries' pages, ~300 MiB of a pvbatch) is the same on
# every rank and shared by the processes of a node.
ANON_SAMPLER = """
import signal, sys, time
peak = 0
def report(*_):
    print(peak / 1024.0, flush=True)
    sys.exit(0)
signal.signal(signal.SIGTERM, report)
while True:
    try:
        for line in open("/proc/%d/status"):
            if line.startswith("RssAnon:"):
                peak = max(peak, int(line.split()[1]))
    except OSError:
        report()
    time.sleep(0.01)
"""


def start_anon_sampler():
    return subprocess.Popen(["/usr/bin/python3", "-c", ANON_SAMPLER % os.getpid()],
                            stdout=subprocess.PIPE, text=True)


def stop_anon_sampler(sampler):
    sampler.terminate()
    return float(sampler.communicate()[0])


module = vtkProcessModule.GetProcessModule()
rank, ranks = module.GetPartitionId(), module.GetNumberOfLocalPartitions()
controller = vtkMultiProcessController.GetGlobalController()
baseline = peak_mib()
anon_sampler = start_anon_sampler()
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
anon_peak = stop_anon_sampler(anon_sampler)
json.dump({"rank": rank, "ranks": ranks, "request_seconds": seconds, "baseline_mib": baseline,
           "read_mib": read,
           "peak_mib": peak_mib(), "anon_peak_mib": anon_peak, "cpu_seconds": cpu_seconds,
           "nodes_by_dimension": by_dimension, "history": history,
           "points": int(out.GetNumberOfPoints()), "cells": int(out.GetNumberOfCells()),
           "colours": int(out.GetFieldData().GetArray("SmootherColours").GetValue(0))},
          open("%s-rank%d.json" % (os.environ["HCS_BENCH_OUT"], rank), "w"))
