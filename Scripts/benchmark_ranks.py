"""The figures of Scripts/benchmark_ranks (run with /usr/bin/python3; the wrapper builds first).

Ranks next to threads on the ~1M-tet propeller (issue 13): hcsmooth with 1 and 2 threads, and
the smoother in ParaView's MPI engine (mpiexec pvbatch --symmetric) on 1 rank (the .vtu) and on
2 ranks (a .pvtu of the reader's two pieces, so that each rank reads only its own), one thread
per rank. For each run: wall time of the smoothing request, sweeps, seconds per sweep, peak
memory per process (ru_maxrss), and for the ranks the exchange seconds per sweep (the largest
over the ranks), the doubles exchanged per sweep and the colours of a sweep; then speed-ups,
the memory ratio, a bit-identity check of the 2-rank points against hcsmooth's, and the scaling
model of Documentation/distributed.md evaluated on the measured figures up to 64 ranks.
A benchmark: it prints, it never fails on a number.

    Scripts/benchmark_ranks [--max-sweeps N] [--keep DIR]
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "Scripts"))
import benchmark  # noqa: E402  (Scripts/benchmark.py: the 1M mesh generation)

GENERATED = os.path.join(ROOT, "Data", "generated")
VTU = os.path.join(GENERATED, "propeller_1M.vtu")
MSH = os.path.join(GENERATED, "propeller_1M.msh")
PVTU = os.path.join(GENERATED, "propeller_1M_2pieces.pvtu")
CAD = os.path.join(ROOT, "Data", "propeller.step")
HCSMOOTH = os.path.join(ROOT, "build", "bin", "hcsmooth")
PLUGIN = os.path.join(ROOT, "build", "lib", "paraview-plugins", "HierarchicalCADSmoother",
                      "HierarchicalCADSmoother.so")
PYTHONPATH = os.path.join(ROOT, "build", "lib", "python3", "dist-packages")
RANK_SCRIPT = os.path.join(ROOT, "Scripts", "benchmark_ranks_pvbatch.py")


def ensure_pieces():
    """The .pvtu of the reader's 2 pieces (GlobalPointIds = the serial point numbers)."""
    if os.path.exists(PVTU):
        return
    code = ("from hierarchicalcadsmoother import vtkGmshCADMeshReader\n"
            "from vtkmodules.vtkIOParallelXML import vtkXMLPUnstructuredGridWriter\n"
            "r = vtkGmshCADMeshReader(); r.SetFileName(%r)\n"
            "w = vtkXMLPUnstructuredGridWriter(); w.SetInputConnection(r.GetOutputPort())\n"
            "w.SetFileName(%r); w.SetNumberOfPieces(2); w.SetStartPiece(0); w.SetEndPiece(1)\n"
            "raise SystemExit(0 if w.Write() == 1 else 1)\n" % (MSH, PVTU))
    env = dict(os.environ, PYTHONPATH=PYTHONPATH)
    subprocess.run(["/usr/bin/python3", "-c", code], check=True, env=env)


def hcsmooth(threads, sweeps, out_dir):
    out = os.path.join(out_dir, "hcsmooth-t%d.vtu" % threads)
    history = out[:-4] + ".csv"
    command = [HCSMOOTH, VTU, "--cad", CAD, "-o", out, "--history", history, "--threads",
               str(threads), "--max-sweeps", str(sweeps), "-q"]
    wall, peak, _ = benchmark.run(command)
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(history))]
    return {"name": "hcsmooth, %d thread%s" % (threads, "s" if threads > 1 else ""),
            "processes": 1, "wall": wall, "smoothing": rows[-1]["Seconds"],
            "sweeps": len(rows) - 1, "peak": [peak], "history": rows, "output": out}


def pvbatch(ranks, sweeps, out_dir):
    tag = os.path.join(out_dir, "ranks%d" % ranks)
    env = dict(os.environ, HCS_PLUGIN=PLUGIN, HCS_BENCH_OUT=tag, HCS_BENCH_CAD=CAD,
               HCS_BENCH_INPUT=VTU if ranks == 1 else PVTU, HCS_BENCH_SWEEPS=str(sweeps))
    # pvpython's MPI singleton variables would make mpiexec's ranks think they are alone.
    for key in [k for k in env if k.startswith(("OMPI_", "PMIX_"))]:
        del env[key]
    command = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks),
               "pvbatch", "--symmetric", "--force-offscreen-rendering", RANK_SCRIPT]
    subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL)
    per_rank = [json.load(open("%s-rank%d.json" % (tag, r))) for r in range(ranks)]
    rows = per_rank[0]["history"]
    return {"name": "pvbatch, %d rank%s" % (ranks, "s" if ranks > 1 else ""),
            "processes": ranks, "wall": max(r["request_seconds"] for r in per_rank),
            "smoothing": rows[-1]["Seconds"], "sweeps": len(rows) - 1,
            "peak": [r["peak_mib"] for r in per_rank],
            "baseline": [r["baseline_mib"] for r in per_rank],
            "history": rows, "colours": per_rank[0]["colours"], "per_rank": per_rank,
            "points": tag}


def per_sweep(run, key):
    rows = run["history"][1:]
    return sum(r[key] for r in rows) / len(rows) if rows else float("nan")


def identical_to(serial_vtu, distributed):
    """True when every point of every rank equals hcsmooth's point of the same global id."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(serial_vtu)
    reader.Update()
    serial = vtk_to_numpy(reader.GetOutput().GetPoints().GetData())
    for r in range(distributed["processes"]):
        piece = np.load("%s-rank%d.npz" % (distributed["points"], r))
        if not np.array_equal(piece["points"], serial[piece["ids"]]):
            return False
    return True


def print_ranks(run):
    for r in run["per_rank"]:
        print("  rank %d: %d points (vertex/curve/surface/interior %s), %d cells, %.1f CPU s, "
              "peak %.0f MiB (%.0f MiB before reading)" % (
                  r["rank"], r["points"], "/".join(str(n) for n in r["nodes_by_dimension"]),
                  r["cells"], r["cpu_seconds"], r["peak_mib"], r["baseline_mib"]))


def print_runs(runs):
    print("\n%-22s %9s %9s %7s %9s %12s %12s %12s" % (
        "run", "request s", "smooth s", "sweeps", "s/sweep", "peak MiB/proc", "exchange s/sw",
        "values/sweep"))
    for run in runs:
        exchange = per_sweep(run, "ExchangeSeconds") if "colours" in run else 0.0
        values = per_sweep(run, "ExchangeValues") if "colours" in run else 0.0
        print("%-22s %9.1f %9.1f %7d %9.3f %12s %12.3f %12.0f" % (
            run["name"], run["wall"], run["smoothing"], run["sweeps"],
            run["smoothing"] / max(run["sweeps"], 1),
            "/".join("%.0f" % p for p in run["peak"]), exchange, values))


def scaling_model(one, two, cells):
    """The model of Documentation/distributed.md, evaluated on the measured figures:
    T(P) = S/P * I(P) + C * k(P) * e + C * log2(P) * r + V(P) / P / B per sweep, where S is the
    1-rank sweep time, C the colours of a sweep (one neighbour exchange and one agreement on
    progress/abort after each), e the measured exchange cost per colour and neighbour on 2 ranks
    (latency plus waiting for the slower rank), r the cost of one small reduction (taken as e),
    I(P) the load imbalance (the 2-rank CPU imbalance compounding per bisection level),
    V(P) = V(2) (P/2)^(1/3) the doubles sent per sweep (interfaces of a recursive bisection),
    B the bandwidth of one rank (1e9 doubles/s assumed for shared memory), k(P) = min(P-1, 8)
    neighbours per rank."""
    colours = two["colours"]
    sweep1 = one["smoothing"] / max(one["sweeps"], 1)
    exchange = per_sweep(two, "ExchangeSeconds")
    values2 = per_sweep(two, "ExchangeValues")
    per_colour = exchange / colours
    cpu = [r["cpu_seconds"] for r in two["per_rank"]]
    imbalance2 = max(cpu) / (sum(cpu) / len(cpu))
    bandwidth = 1e9
    print("\nScaling model per sweep: S = %.3f s (1 rank), C = %d colours, e = %.2e s per colour "
          "(2 ranks), V(2) = %.0f doubles, I(2) = %.3f (CPU seconds of the ranks %s)"
          % (sweep1, colours, per_colour, values2, imbalance2,
             ", ".join("%.1f" % c for c in cpu)))
    print("%6s %11s %11s %11s %11s %11s %9s" % ("ranks", "cells/rank", "compute s", "exchange s",
                                               "reduce s", "volume s", "speed-up"))
    for p in [1, 2, 4, 8, 16, 32, 64]:
        levels = math.log2(p)
        compute = sweep1 / p * (1 + (imbalance2 - 1) * levels)
        exchange_p = colours * min(p - 1, 8) * per_colour
        reduce_p = colours * levels * per_colour if p > 2 else 0.0
        volume = values2 * (p / 2) ** (1 / 3) / p / bandwidth if p > 1 else 0.0
        total = compute + exchange_p + reduce_p + volume
        print("%6d %11.0f %11.4f %11.4f %11.4f %11.5f %9.1f" % (
            p, cells / p, compute, exchange_p, reduce_p, volume, sweep1 / total))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--max-sweeps", type=int, default=100)
    ap.add_argument("--keep", default=None, help="keep the outputs in DIR")
    args = ap.parse_args()
    benchmark.OUT = args.keep or tempfile.mkdtemp(prefix="hcs-ranks-")
    os.makedirs(benchmark.OUT, exist_ok=True)
    benchmark.ensure_generated(["propeller-1m"])
    ensure_pieces()
    runs = [hcsmooth(1, args.max_sweeps, benchmark.OUT), hcsmooth(2, args.max_sweeps, benchmark.OUT),
            pvbatch(1, args.max_sweeps, benchmark.OUT), pvbatch(2, args.max_sweeps, benchmark.OUT)]
    print_runs(runs)
    t1, t2, r1, r2 = runs
    for run in (r1, r2):
        print(run["name"] + ":")
        print_ranks(run)
    print("\nspeed-up per sweep: 2 threads / 1 thread %.2f, 2 ranks / 1 rank %.2f (target >= 1.7)"
          % ((t1["smoothing"] / t1["sweeps"]) / (t2["smoothing"] / t2["sweeps"]),
             (r1["smoothing"] / r1["sweeps"]) / (r2["smoothing"] / r2["sweeps"])))
    print("peak memory per rank, 2 ranks / 1 rank: %.2f (target <= 0.6); pvbatch's own memory "
          "before reading: %.0f MiB per process" % (max(r2["peak"]) / r1["peak"][0],
                                                    r1["baseline"][0]))
    print("2-rank points bit-identical to hcsmooth (1 thread): %s" % identical_to(t1["output"], r2))
    scaling_model(r1, r2, r2["per_rank"][0]["cells_total"])
    if not args.keep:
        shutil.rmtree(benchmark.OUT)


if __name__ == "__main__":
    main()
