"""The figures of Scripts/benchmark_ranks (run with /usr/bin/python3; the wrapper builds first).

Ranks next to threads on the ~1M-tet propeller (issue 13): hcsmooth with 1 and 2 threads, and
the smoother in ParaView's MPI engine (mpiexec pvbatch --symmetric) on 1 rank and on 2 ranks,
each reading a .pvtu of the reader's pieces (1 piece, 2 pieces: each rank reads only its own,
and both read the same arrays), one thread per rank (mpiexec --bind-to none: the ranks float
over the cores as hcsmooth's threads do). For each run: wall time of the smoothing request, the
smoother's set-up (history row 0: checks, renumbering, colouring, first evaluation), sweeps,
seconds per sweep after the set-up, peak memory per process (ru_maxrss), and for the ranks the
exchange seconds per sweep (the largest over the ranks), the doubles exchanged per sweep and the
colours of a sweep; then speed-ups and the memory ratio within each repeat (the machine is
shared: compare ratios of one repeat, the load average is printed before every run), a
bit-identity check of the 2-rank points against hcsmooth's, and the scaling model of
Documentation/distributed.md evaluated on the measured figures up to 64 ranks. A benchmark: it
prints, it never fails on a number.

    Scripts/benchmark_ranks [--max-sweeps N] [--repeats N] [--keep DIR] [--yield]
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
PVTU = {1: os.path.join(GENERATED, "propeller_1M_1piece.pvtu"),
        2: os.path.join(GENERATED, "propeller_1M_2pieces.pvtu")}
CAD = os.path.join(ROOT, "Data", "propeller.step")
HCSMOOTH = os.path.join(ROOT, "build", "bin", "hcsmooth")
PLUGIN = os.path.join(ROOT, "build", "lib", "paraview-plugins", "HierarchicalCADSmoother",
                      "HierarchicalCADSmoother.so")
PYTHONPATH = os.path.join(ROOT, "build", "lib", "python3", "dist-packages")
RANK_SCRIPT = os.path.join(ROOT, "Scripts", "benchmark_ranks_pvbatch.py")
YIELD = False  # --yield


def ensure_pieces():
    """.pvtu files of the reader's pieces, 1 and 2 (GlobalPointIds = the serial point numbers on
    the 2 pieces): both rank counts read the same arrays, written the same way."""
    for ranks, path in PVTU.items():
        if os.path.exists(path):
            continue
        code = ("from hierarchicalcadsmoother import vtkGmshCADMeshReader\n"
                "from vtkmodules.vtkIOParallelXML import vtkXMLPUnstructuredGridWriter\n"
                "r = vtkGmshCADMeshReader(); r.SetFileName(%r)\n"
                "w = vtkXMLPUnstructuredGridWriter(); w.SetInputConnection(r.GetOutputPort())\n"
                "w.SetFileName(%r); w.SetNumberOfPieces(%d); w.SetStartPiece(0)\n"
                "w.SetEndPiece(%d)\n"
                "raise SystemExit(0 if w.Write() == 1 else 1)\n" % (MSH, path, ranks, ranks - 1))
        env = dict(os.environ, PYTHONPATH=PYTHONPATH)
        subprocess.run(["/usr/bin/python3", "-c", code], check=True, env=env)


def load():
    return "load %.2f %.2f %.2f" % os.getloadavg()


def hcsmooth(threads, sweeps, out_dir):
    out = os.path.join(out_dir, "hcsmooth-t%d.vtu" % threads)
    history = out[:-4] + ".csv"
    command = [HCSMOOTH, VTU, "--cad", CAD, "-o", out, "--history", history, "--threads",
               str(threads), "--max-sweeps", str(sweeps), "-q"]
    wall, peak, _ = benchmark.run(command)
    cpu = benchmark.LAST_CPU
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(history))]
    return {"name": "hcsmooth, %d thread%s" % (threads, "s" if threads > 1 else ""),
            "processes": 1, "wall": wall, "smoothing": rows[-1]["Seconds"],
            "setup": rows[0]["Seconds"], "cpu": [cpu],
            "sweeps": len(rows) - 1, "peak": [peak], "history": rows, "output": out}


def pvbatch(ranks, sweeps, out_dir):
    tag = os.path.join(out_dir, "ranks%d" % ranks)
    env = dict(os.environ, HCS_PLUGIN=PLUGIN, HCS_BENCH_OUT=tag, HCS_BENCH_CAD=CAD,
               HCS_BENCH_INPUT=PVTU[ranks], HCS_BENCH_SWEEPS=str(sweeps))
    # pvpython's MPI singleton variables would make mpiexec's ranks think they are alone.
    for key in [k for k in env if k.startswith(("OMPI_", "PMIX_"))]:
        del env[key]
    # By default a rank waiting for its neighbour polls: on cores of its own that is the fastest
    # exchange. --yield makes it give the core away while it waits (for a machine shared with
    # other work: the time slice it then waits for costs milliseconds a message, seconds over
    # the colouring's many rounds, but the other work no longer eats into the polling rank).
    yield_option = ["--mca", "mpi_yield_when_idle", "1"] if YIELD else []
    command = (["mpiexec", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none"] +
               yield_option + ["-np", str(ranks), "pvbatch", "--symmetric",
                               "--force-offscreen-rendering", RANK_SCRIPT])
    subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL)
    per_rank = [json.load(open("%s-rank%d.json" % (tag, r))) for r in range(ranks)]
    rows = per_rank[0]["history"]
    return {"name": "pvbatch, %d rank%s" % (ranks, "s" if ranks > 1 else ""),
            "processes": ranks, "wall": max(r["request_seconds"] for r in per_rank),
            "smoothing": rows[-1]["Seconds"], "setup": rows[0]["Seconds"],
            "sweeps": len(rows) - 1, "peak": [r["peak_mib"] for r in per_rank],
            "baseline": [r["baseline_mib"] for r in per_rank],
            "anon": [r["anon_peak_mib"] for r in per_rank],
            "cpu": [r["cpu_seconds"] for r in per_rank],
            "history": rows, "colours": per_rank[0]["colours"], "per_rank": per_rank,
            "points": tag}


def sweep_seconds(run):
    """Seconds per sweep after the set-up."""
    return (run["smoothing"] - run["setup"]) / max(run["sweeps"], 1)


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
              "peak %.0f MiB (%.0f MiB before reading, %.0f after)" % (
                  r["rank"], r["points"], "/".join(str(n) for n in r["nodes_by_dimension"]),
                  r["cells"], r["cpu_seconds"], r["peak_mib"], r["baseline_mib"],
                  r["read_mib"]))


def print_runs(runs):
    print("\n%-22s %9s %11s %9s %8s %7s %9s %13s %13s %12s  %s" % (
        "run", "request s", "CPU s/proc", "smooth s", "set-up s", "sweeps", "s/sweep",
        "peak MiB/proc", "exchange s/sw", "values/sweep", "load before"))
    for run in runs:
        exchange = per_sweep(run, "ExchangeSeconds") if "colours" in run else 0.0
        values = per_sweep(run, "ExchangeValues") if "colours" in run else 0.0
        print("%-22s %9.1f %11s %9.1f %8.1f %7d %9.3f %13s %13.3f %12.0f  %s" % (
            run["name"], run["wall"], "/".join("%.1f" % c for c in run["cpu"]),
            run["smoothing"], run["setup"], run["sweeps"],
            sweep_seconds(run), "/".join("%.0f" % p for p in run["peak"]), exchange, values,
            run["load"]))


# Machine figures the scaling model assumes (not measured here): the latency of one small
# message or of one step of a reduction tree, and the bandwidth of one rank's link.
LATENCY = 5e-6
BANDWIDTH = 1e9  # bytes per second


def interface_growth(p):
    """Interface of a recursive bisection into p pieces over that into 2: each level doubles
    the cuts, each cut's area shrinks by 2^(-2/3), so sum over the levels of 2^(l/3)."""
    return sum(2 ** (level / 3) for level in range(int(math.log2(p)))) if p > 1 else 0.0


def hops(p):
    """Latencies of one colour's end on p ranks: a message to each neighbour (at most 12 for a
    bisection of a 3D mesh) and a reduction up and down a tree."""
    return (min(p - 1, 12) + 2 * math.log2(p)) if p > 1 else 0.0


def scaling_model(one, two, cells):
    """The model of Documentation/distributed.md, evaluated on the measured figures. Per sweep
    on P ranks: T(P) = S / P + C (k(P) + 2 log2 P) a + 8 V(P) / P / B, where S is the 1-rank
    sweep time, C the colours of a sweep (each ends in one exchange with the k(P) = min(P - 1,
    12) neighbours and one reduction on progress and abort), a the latency, V(P) = V(2)
    interface_growth(P) the doubles sent per sweep by all ranks (V(2) measured) and B the
    bandwidth. The second column of times puts the latency measured on 2 ranks per colour in a
    (on a shared machine: mostly waiting for the other rank to be scheduled)."""
    colours = two["colours"]
    sweep1 = sweep_seconds(one)
    values2 = per_sweep(two, "ExchangeValues")
    measured = per_sweep(two, "ExchangeSeconds") / colours
    print("\nScaling model per sweep: S = %.3f s (1 rank), C = %d colours, V(2) = %.0f doubles a "
          "sweep (%.0f a colour), measured exchange time per colour on 2 ranks %.2e s; assumed "
          "latency %.0e s, bandwidth %.0e B/s" % (sweep1, colours, values2, values2 / colours,
                                                  measured, LATENCY, BANDWIDTH))
    print("%6s %11s %11s %13s %13s %11s %10s %10s" % (
        "ranks", "cells/rank", "compute s", "doubles/rank", "latency s", "volume s", "speed-up",
        "(measured)"))
    for p in [1, 2, 4, 8, 16, 32, 64]:
        per_rank = values2 * interface_growth(p) / p
        volume = 8 * per_rank / BANDWIDTH
        compute = sweep1 / p
        latency = colours * hops(p) * LATENCY
        slow = colours * hops(p) * measured / hops(2)
        print("%6d %11.0f %11.4f %13.0f %13.5f %11.5f %10.1f %10.1f" % (
            p, cells / p, compute, per_rank, latency, volume, sweep1 / (compute + latency + volume),
            sweep1 / (compute + slow + volume)))


def repeat(args):
    """One round of the four runs, the load average noted before each; its ratios."""
    runs = []
    for make, count in ((hcsmooth, 1), (hcsmooth, 2), (pvbatch, 1), (pvbatch, 2)):
        before = load()
        runs.append(make(count, args.max_sweeps, benchmark.OUT))
        runs[-1]["load"] = before
    print_runs(runs)
    t1, t2, r1, r2 = runs
    for run in (r1, r2):
        print(run["name"] + ":")
        print_ranks(run)
    # The cores the runs got: CPU seconds over wall seconds. Other work on the machine takes its
    # share unless it runs at a lower priority (and, with the kernel's autogroup on, priorities
    # count only within a session: every session gets its share of the cores).
    print("\ncores the runs got (CPU s / wall s): %s" % ", ".join(
        "%s %.2f" % (run["name"], sum(run["cpu"]) / run["wall"]) for run in runs))
    ratios = {"threads": sweep_seconds(t1) / sweep_seconds(t2),
              "ranks_cpu": r1["cpu"][0] / max(r2["cpu"]),
              "ranks": sweep_seconds(r1) / sweep_seconds(r2),
              "ranks_request": r1["wall"] / r2["wall"],
              "memory": max(r2["peak"]) / r1["peak"][0],
              "above": max(p - b for p, b in zip(r2["peak"], r2["baseline"])) /
              (r1["peak"][0] - r1["baseline"][0]),
              "anon": max(r2["anon"]) / r1["anon"][0]}
    print("\nspeed-up per sweep: 2 threads / 1 thread %.2f, 2 ranks / 1 rank %.2f (target >= 1.7);"
          " whole request, 2 ranks / 1 rank %.2f; CPU s of the request, 1 rank / busiest of 2 "
          "ranks %.2f (the wall-time speed-up on 2 idle cores, at most)"
          % (ratios["threads"], ratios["ranks"], ratios["ranks_request"], ratios["ranks_cpu"]))
    print("peak memory per rank, 2 ranks / 1 rank: %.2f (target <= 0.6); pvbatch's own memory "
          "before reading: %.0f MiB per process; above it, 2 ranks / 1 rank: %.2f; peak of the "
          "anonymous memory (%s MiB on 2 ranks, %.0f on 1; the rest is mostly the libraries' "
          "pages), 2 ranks / 1 rank: %.2f"
          % (ratios["memory"], r1["baseline"][0], ratios["above"],
             "/".join("%.0f" % a for a in r2["anon"]), r1["anon"][0], ratios["anon"]))
    print("2-rank points bit-identical to hcsmooth (1 thread): %s" % identical_to(t1["output"], r2))
    return runs, ratios


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--max-sweeps", type=int, default=100)
    ap.add_argument("--repeats", type=int, default=1, help="rounds of the four runs")
    ap.add_argument("--keep", default=None, help="keep the outputs in DIR")
    ap.add_argument("--yield", dest="yield_", action="store_true",
                    help="waiting ranks yield their core (mpi_yield_when_idle 1)")
    args = ap.parse_args()
    global YIELD
    YIELD = args.yield_
    benchmark.OUT = args.keep or tempfile.mkdtemp(prefix="hcs-ranks-")
    os.makedirs(benchmark.OUT, exist_ok=True)
    benchmark.ensure_generated(["propeller-1m"])
    ensure_pieces()
    rounds = []
    for r in range(args.repeats):
        print("\n=== repeat %d of %d (%s)" % (r + 1, args.repeats, load()))
        rounds.append(repeat(args))
    if args.repeats > 1:
        print("\nratios per repeat (speed-up of 2 threads, of 2 ranks per sweep, of 2 ranks per "
              "request, CPU 1 rank / busiest of 2; memory per rank 2 ranks / 1 rank: peak, above "
              "pvbatch's own, anonymous):")
        for r, (_, ratios) in enumerate(rounds):
            print("  repeat %d: %.2f %.2f %.2f %.2f %.2f %.2f %.2f" % (
                r + 1, ratios["threads"], ratios["ranks"], ratios["ranks_request"],
                ratios["ranks_cpu"], ratios["memory"], ratios["above"], ratios["anon"]))
    runs = rounds[-1][0]
    scaling_model(runs[2], runs[3], sum(r["cells"] for r in runs[3]["per_rank"]))
    if not args.keep:
        shutil.rmtree(benchmark.OUT)


if __name__ == "__main__":
    main()
