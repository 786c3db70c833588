"""The figures of Scripts/benchmark (run with /usr/bin/python3; Scripts/benchmark builds first).

For every case it runs hcsmooth one process at a time and prints wall time (reading, smoothing
and writing), smoothing time, sweeps, node visits (and full-sweep equivalents), visits per
second, minimum and mean quality, inverted cells and peak memory; with 1 and 2 threads it checks
that the nodes are bit-identical and prints the speed-up. With --peers it runs Mesquite's shape
improver and untangle3d (built outside the project, see /work/shared/peers/README.md or any
build of trilinos/mesquite with a ShapeImprover driver and of ssloy/invertible-maps) on the same
meshes and prints their figures and our time ratios. With --propeller-1m the last line gives the
1M-tet targets (wall time, peak memory over the input grid's). A benchmark: it prints, it never
fails on a number.

    Scripts/benchmark [--propeller-1m] [--peers] [--cases gear,bracket,...] [--threads 1,2]
                      [--repeat N] [--capacity] [--variants NAME=FLAGS;...] [--plot] [--keep DIR]
    capacity: two 1-thread runs of each case side by side give the cores the machine gives us
    (2 when idle): what the 2-thread speed-up can reach at that moment, one sample of the load
    variants: each case once per set of hcsmooth flags (at the largest thread count), side by
    side with ratios to the first, e.g. --variants "paper=--active-set 0;default=;p6=--exponent 6"
    plot: Documentation/pictures/sweeps_<case>.png of the variants' histories (plot_history.py)
    peers: MSQ_DRIVER=/path/msq_driver UNTANGLE3D=/path/untangle3d Scripts/benchmark --peers
    baseline: --baseline /path/to/other/hcsmooth runs that binary (an earlier build) alternately
    with this one on every case and thread count and prints before/after CPU ratios, with
    whether the nodes are bit-identical; with --variants, on every flag set. The load average is printed at the start and the end:
    on a shared machine compare the ratios of one run, not figures of different runs.
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "Data")
GENERATED = os.path.join(DATA, "generated")
HCSMOOTH = os.environ.get("HCSMOOTH", os.path.join(ROOT, "build", "bin", "hcsmooth"))
PEER_MESHES = os.path.join(ROOT, "Scripts", "peer_meshes.py")

# name: (mesh, CAD, extra hcsmooth flags, untangled reference mesh for untangle3d or None)
CASES = {
    "gear": ("gear_half_randomized.msh", "gear_half.step", [], None),
    "bracket": ("generated/bracket_tangled.msh", "generated/bracket.step", [],
                "generated/bracket.msh"),
    "propeller": ("propeller.msh", "propeller.step", [], "propeller.msh"),
    "propeller-fixed": ("propeller.msh", "propeller.step", ["--fixed-boundary"], "propeller.msh"),
    "propeller-1m": ("generated/propeller_1M.vtu", "propeller.step", [],
                     "generated/propeller_1M.vtu"),
}
DEFAULT_CASES = ["gear", "bracket", "propeller", "propeller-fixed"]


def run(command, env=None, capture=True):
    """Runs command under /usr/bin/time; returns (wall seconds, peak MiB, stdout)."""
    timing = os.path.join(OUT, "time.txt")
    full = ["/usr/bin/time", "-f", "%e %M %U %S", "-o", timing] + command
    result = subprocess.run(full, stdout=subprocess.PIPE if capture else None,
                            stderr=subprocess.PIPE, text=True, env=env)
    if result.returncode != 0:
        sys.stderr.write(result.stderr)
        raise RuntimeError("failed: %s" % " ".join(command))
    global LAST_CPU
    with open(timing) as f:
        seconds, kib, user, system = f.read().split()[-4:]
    LAST_CPU = float(user) + float(system)
    return float(seconds), float(kib) / 1024, (result.stdout or "") + result.stderr


def history(path):
    rows = list(csv.DictReader(open(path)))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def ensure_generated(names):
    """Writes the benchmark meshes that are not committed (Data/generated/)."""
    os.makedirs(GENERATED, exist_ok=True)
    if "bracket" in names and not os.path.exists(os.path.join(GENERATED, "bracket_tangled.msh")):
        subprocess.run(["/usr/bin/python3", os.path.join(DATA, "Scripts", "make_bracket.py")],
                       check=True, stdout=subprocess.DEVNULL)
    if "propeller-1m" in names:
        msh = os.path.join(GENERATED, "propeller_1M.msh")
        vtu = os.path.join(GENERATED, "propeller_1M.vtu")
        if not os.path.exists(msh):
            subprocess.run(["/usr/bin/python3", os.path.join(DATA, "Scripts", "make_propeller.py"),
                            "--size", "0.0093", "--output", msh], check=True,
                           stdout=subprocess.DEVNULL)
        if not os.path.exists(vtu):
            # The 1M case reads a .vtu (as the issue measured it): hcsmooth with no sweep writes
            # the mesh with its classification arrays.
            subprocess.run([HCSMOOTH, msh, "--cad", os.path.join(DATA, "propeller.step"), "-o",
                            vtu, "--max-sweeps", "0", "-q"], check=True, stderr=subprocess.DEVNULL)


def grid_mebibytes(path):
    """vtkUnstructuredGrid::GetActualMemorySize of the mesh as read (the issue's 'input grid')."""
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput().GetActualMemorySize() / 1024.0


def read_points(vtu):
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(vtu)
    reader.Update()
    return numpy_support.vtk_to_numpy(reader.GetOutput().GetPoints().GetData()).copy()


def smooth(name, threads, extra=(), tag="", binary=None):
    mesh, cad, flags, _ = CASES[name]
    out = os.path.join(OUT, "%s-t%d%s.vtu" % (name, threads, tag))
    csv_path = out[:-4] + ".csv"
    command = [binary or HCSMOOTH, os.path.join(DATA, mesh), "--cad", os.path.join(DATA, cad), "-o", out,
               "--history", csv_path, "--threads", str(threads), "-q"] + flags + list(extra)
    wall, peak, _ = run(command)
    h = history(csv_path)
    visits = sum(r["NodeVisits"] for r in h[1:])
    full = max(r["NodeVisits"] for r in h[1:]) if len(h) > 1 else 0
    return {"case": name, "threads": threads, "wall": wall, "peak": peak, "cpu": LAST_CPU,
            "smoothing": h[-1]["Seconds"], "sweeps": len(h) - 1, "visits": visits,
            "sweep_equivalents": visits / full if full else 0.0,
            "rate": visits / h[-1]["Seconds"] if h[-1]["Seconds"] > 0 else float("nan"),
            "min": h[-1]["MinimumQuality"], "mean": h[-1]["MeanQuality"],
            "inverted": int(h[-1]["InvertedCount"]), "output": out, "history": h}


def capacity(name, solo):
    """Cores the machine gives a run of ours, measured: two 1-thread runs of case `name` side by
    side, 2 x (smoothing seconds alone) / (their mean smoothing seconds). 2 on an idle 2-core
    machine; less when other work takes CPU from ours or the two runs contend for memory. What
    the 2-thread speed-up can reach at that moment; a single sample of a changing load, so the
    ratio of the speed-up to it (the threads' own efficiency) can exceed 1."""
    mesh, cad, flags, _ = CASES[name]
    runs = []
    for k in range(2):
        out = os.path.join(OUT, "%s-pair%d.vtu" % (name, k))
        command = [HCSMOOTH, os.path.join(DATA, mesh), "--cad", os.path.join(DATA, cad), "-o",
                   out, "--history", out[:-4] + ".csv", "--threads", "1", "-q"] + flags
        runs.append((subprocess.Popen(command, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL), out[:-4] + ".csv"))
    seconds = []
    for process, csv_path in runs:
        if process.wait() not in (0, 3):
            raise RuntimeError("failed: the side-by-side runs of %s" % name)
        seconds.append(history(csv_path)[-1]["Seconds"])
    return 2.0 * solo / (sum(seconds) / 2.0)


STAGES = ["CurveSeconds", "SurfaceSeconds", "VolumeSeconds", "EvaluationSeconds"]


def stage_seconds(result, key):
    """Wall seconds of one stage summed over the sweeps of a run (nan when it took none)."""
    total = sum(r.get(key, 0.0) for r in result["history"][1:])
    return total if total > 0 else float("nan")


def quality_of(vtu, cad):
    """(minimum, mean, inverted) of a mesh by `hcsmooth --dry-run` (the project's measure)."""
    text = subprocess.run([HCSMOOTH, vtu, "--cad", cad, "--dry-run"], check=True,
                          stdout=subprocess.PIPE, text=True).stdout
    value = lambda key: float(re.search(r"^%s\s+(\S+)" % key, text, re.M).group(1))
    return value("minimum"), value("mean"), int(value("inverted elem."))


def peer_runs(name, template):
    """Mesquite's shape improver and untangle3d on the mesh of case `name` (template: the .vtu
    hcsmooth wrote with no sweep, i.e. the input with its arrays). Returns result rows."""
    mesh, cad, flags, reference = CASES[name]
    cad = os.path.join(DATA, cad)
    rows = []
    msq = os.environ.get("MSQ_DRIVER")
    if msq and os.path.exists(msq):
        vtk_in = os.path.join(OUT, name + "-in.vtk")
        vtk_out = os.path.join(OUT, name + "-msq.vtk")
        subprocess.run(["/usr/bin/python3", PEER_MESHES, "to-vtk", template, vtk_in], check=True)
        wall, peak, text = run([msq, vtk_in, vtk_out, "--shape"])
        solve = float(re.search(r"TIMES read \S+ untangle \S+ shape (\S+)", text).group(1))
        back = os.path.join(OUT, name + "-msq.vtu")
        subprocess.run(["/usr/bin/python3", PEER_MESHES, "back", template, vtk_out, back],
                       check=True)
        rows.append(("Mesquite shape", wall, solve, peak) + quality_of(back, cad))
    untangle = os.environ.get("UNTANGLE3D")
    if untangle and os.path.exists(untangle) and reference is not None:
        init = os.path.join(OUT, name + "-init.mesh")
        ref = os.path.join(OUT, name + "-ref.mesh")
        result = os.path.join(OUT, name + "-untangle.mesh")
        subprocess.run(["/usr/bin/python3", PEER_MESHES, "to-medit", template, init], check=True)
        ref_vtu = reference_vtu(name, reference, cad)
        subprocess.run(["/usr/bin/python3", PEER_MESHES, "to-medit", ref_vtu, ref], check=True)
        env = dict(os.environ, OMP_NUM_THREADS="2")
        wall, peak, text = run([untangle, init, ref, result], env=env)
        found = re.search(r"running time: (\S+) s", text)
        solve = float(found.group(1)) if found else float("nan")
        back = os.path.join(OUT, name + "-untangle.vtu")
        subprocess.run(["/usr/bin/python3", PEER_MESHES, "back", template, result, back],
                       check=True)
        rows.append(("untangle3d (2 threads)", wall, solve, peak) + quality_of(back, cad))
    return rows


def reference_vtu(name, reference, cad):
    if reference.endswith(".vtu"):
        return os.path.join(DATA, reference)
    out = os.path.join(OUT, name + "-reference.vtu")
    write_unsmoothed(os.path.join(DATA, reference), cad, out)
    return out


def input_vtu(name):
    mesh, cad, _, _ = CASES[name]
    if mesh.endswith(".vtu"):
        return os.path.join(DATA, mesh)
    out = os.path.join(OUT, name + "-input.vtu")
    write_unsmoothed(os.path.join(DATA, mesh), os.path.join(DATA, cad), out)
    return out


def write_unsmoothed(mesh, cad, out):
    """The mesh with its classification arrays as a .vtu: hcsmooth with no sweep. Exit status 3
    (written, inverted cells remain) is what a tangled input gives."""
    result = subprocess.run([HCSMOOTH, mesh, "--cad", cad, "-o", out, "--max-sweeps", "0", "-q"],
                            stderr=subprocess.PIPE, text=True)
    if result.returncode not in (0, 3):
        sys.stderr.write(result.stderr)
        raise RuntimeError("hcsmooth could not write %s" % out)


def process_mebibytes(binary):
    """Peak memory of hcsmooth on a tiny mesh: the libraries it maps (VTK, OpenCASCADE, gmsh,
    MPI), part of every peak figure whatever the mesh."""
    out = os.path.join(OUT, "tiny.vtu")
    _, peak, _ = run([binary, os.path.join(DATA, "tiny_box_tet.msh"), "--cad",
                      os.path.join(DATA, "tiny_box.step"), "-o", out, "-q"])
    return peak


def load_average():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def flag_sets(spec):
    """[(label, flags)] of a --variants spec; [("", [])] without one."""
    if not spec:
        return [("", [])]
    sets = []
    for item in spec.split(";"):
        label, _, flags = item.partition("=")
        sets.append((label.strip(), flags.split()))
    return sets


def baseline_runs(names, threads, baseline, repeat, spec=None):
    """Each case, thread count (and --variants flag set) with the baseline binary and with this
    build, alternately."""
    rows = []
    for name in names:
        for t in threads:
            for label, flags in flag_sets(spec):
                before, after = [], []
                suffix = "-" + label if label else ""
                for _ in range(repeat):
                    before.append(smooth(name, t, flags, tag=suffix + "-baseline", binary=baseline))
                    after.append(smooth(name, t, flags, tag=suffix))
                b = min(before, key=lambda r: r["cpu"])
                a = min(after, key=lambda r: r["cpu"])
                same = np.array_equal(read_points(b["output"]), read_points(a["output"]))
                rows.append(((name + " " + label).strip(), t, b["cpu"], a["cpu"],
                             a["cpu"] / b["cpu"], b["wall"], a["wall"], b["smoothing"],
                             a["smoothing"], b["sweeps"], a["sweeps"], b["sweep_equivalents"],
                             a["sweep_equivalents"], b["min"], a["min"], b["mean"], a["mean"],
                             b["peak"], a["peak"], "identical" if same else "DIFFERENT"))
    print_table("before (--baseline) / after (this build), alternately; CPU: user + system of the "
                "whole run, best of --repeat",
                ["case", "threads", "CPU before", "CPU after", "ratio", "wall before",
                 "wall after", "smooth b.", "smooth a.", "sweeps b.", "sweeps a.", "sw. eq. b.",
                 "sw. eq. a.", "min q b.", "min q a.", "mean q b.", "mean q a.", "MiB before",
                 "MiB after", "nodes"],
                rows, ["%s", "%d", "%.2f", "%.2f", "%.3f", "%.2f", "%.2f", "%.2f", "%.2f", "%d",
                       "%d", "%.1f", "%.1f", "%.4f", "%.4f", "%.4f", "%.4f", "%.0f", "%.0f",
                       "%s"])


def print_table(title, header, rows, formats):
    print("\n" + title)
    widths = [max(len(h), 10) for h in header]
    print("  ".join(h.rjust(w) if i else h.ljust(24) for i, (h, w) in enumerate(zip(header, widths))))
    for row in rows:
        cells = []
        for i, (value, fmt, w) in enumerate(zip(row, formats, widths)):
            text = fmt % value if not isinstance(value, str) else value
            cells.append(text.ljust(24) if i == 0 else text.rjust(w))
        print("  ".join(cells))


def variants(names, threads, spec, plot):
    """Each case once per flag set, printed side by side with ratios to the first set."""
    sets = flag_sets(spec)
    rows = []
    for name in names:
        runs = [smooth(name, threads, flags, tag="-" + label) for label, flags in sets]
        first = runs[0]
        for (label, _), r in zip(sets, runs):
            rows.append(("%s %s" % (name, label), r["sweeps"], r["sweep_equivalents"], r["wall"],
                         r["smoothing"], r["cpu"], r["cpu"] / first["cpu"], r["min"], r["mean"],
                         r["min"] - first["min"], r["mean"] - first["mean"], r["inverted"],
                         r["peak"]))
        if plot:
            picture = os.path.join(ROOT, "Documentation", "pictures", "sweeps_%s.png" % name)
            subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "Scripts", "plot_history.py"),
                            picture] + ["%s=%s" % (label, r["output"][:-4] + ".csv")
                                        for (label, _), r in zip(sets, runs)], check=True)
            print("wrote", picture)
    print_table("variants (%d threads; CPU: user + system seconds of the whole hcsmooth run, the "
                "steadier figure on a shared machine; ratio and differences to the first)" %
                threads,
                ["case / flags", "sweeps", "sweep eq.", "wall s", "smooth s", "CPU s",
                 "CPU ratio", "min q", "mean q", "d min", "d mean", "inverted", "peak MiB"], rows,
                ["%s", "%d", "%.1f", "%.2f", "%.2f", "%.2f", "%.2f", "%.4f", "%.4f", "%+.4f",
                 "%+.4f", "%d", "%.0f"])


def main():
    global OUT
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--propeller-1m", action="store_true", help="add the ~1M-tet propeller")
    ap.add_argument("--peers", action="store_true", help="run MSQ_DRIVER and UNTANGLE3D too")
    ap.add_argument("--cases", default=None, help="comma-separated case names")
    ap.add_argument("--threads", default="1,2", help="thread counts to run (default 1,2)")
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs per thread count, alternating between the counts (best kept)")
    ap.add_argument("--capacity", action="store_true",
                    help="also run two 1-thread runs side by side: the cores the machine gives")
    ap.add_argument("--variants", default=None,
                    help="NAME=FLAGS;... hcsmooth flag sets to compare (see the module doc)")
    ap.add_argument("--only-variants", action="store_true",
                    help="with --variants: skip the thread-scaling runs")
    ap.add_argument("--plot", action="store_true",
                    help="plot the variants' histories into Documentation/pictures")
    ap.add_argument("--baseline", default=None,
                    help="another hcsmooth binary to compare with, run alternately (see above)")
    ap.add_argument("--keep", default=os.path.join(ROOT, "build", "benchmark"),
                    help="folder for outputs (default build/benchmark)")
    args = ap.parse_args()
    OUT = args.keep
    os.makedirs(OUT, exist_ok=True)
    names = args.cases.split(",") if args.cases else list(DEFAULT_CASES)
    if args.propeller_1m and "propeller-1m" not in names:
        names.append("propeller-1m")
    threads = [int(t) for t in args.threads.split(",")]
    ensure_generated(names)
    print("load average at the start: %s (%d cores)" % (load_average(), os.cpu_count()))
    if args.baseline:
        baseline_runs(names, threads, os.path.abspath(args.baseline), args.repeat, args.variants)
        print("load average at the end: %s" % load_average())
        return

    # Repeats alternate between the thread counts (1, 2, 1, 2, ...), so that a change of the
    # machine's load falls on both; each repeat's speed-up is printed besides the best's.
    results, repeats = {}, {}
    for name in names:
        for _ in range(args.repeat):
            for t in ([] if args.only_variants else threads):
                r = smooth(name, t)
                repeats.setdefault((name, t), []).append(r)
                best = results.get((name, t))
                results[(name, t)] = r if best is None or r["smoothing"] < best["smoothing"] else best
    rows = []
    for (name, t), r in results.items():  # empty with --only-variants
        rows.append((name, t, r["wall"], r["smoothing"], r["cpu"], r["sweeps"],
                     r["sweep_equivalents"], r["rate"], r["min"], r["mean"], r["inverted"],
                     r["peak"]))
    print_table("hcsmooth (wall: reading + smoothing + writing; CPU: user + system of the run; "
                "visits/s over the smoothing time)",
                ["case", "threads", "wall s", "smooth s", "CPU s", "sweeps", "sweep eq.",
                 "visits/s", "min q", "mean q", "inverted", "peak MiB"],
                rows, ["%s", "%d", "%.2f", "%.2f", "%.2f", "%d", "%.1f", "%.0f", "%.4f", "%.4f",
                       "%d", "%.0f"])

    if results and 1 in threads and len(threads) > 1:
        scaling = []
        for name in names:
            base = results[(name, 1)]
            for t in threads[1:]:
                r = results[(name, t)]
                same = np.array_equal(read_points(base["output"]), read_points(r["output"]))
                each = [a["smoothing"] / b["smoothing"]
                        for a, b in zip(repeats[(name, 1)], repeats[(name, t)])]
                stages = [stage_seconds(base, k) / stage_seconds(r, k) for k in STAGES]
                cores = capacity(name, base["smoothing"]) if args.capacity and t == 2 else None
                scaling.append((name, t, base["smoothing"] / r["smoothing"],
                                " ".join("%.2f" % x for x in each), min(each)) +
                               tuple(stages) +
                               ("%.2f" % cores if cores else "",
                                "%.2f" % (base["smoothing"] / r["smoothing"] / cores)
                                if cores else "",
                                "identical" if same else "DIFFERENT"))
        print_table("thread scaling (smoothing time with 1 thread / with N threads: of the best "
                    "runs, of each repeat (1 and N threads alternately), and per stage of the "
                    "best runs, from the history's stage seconds; with --capacity the cores two "
                    "1-thread runs side by side got, and the speed-up over it)",
                    ["case", "threads", "speed-up", "each repeat", "worst"] +
                    ["%s" % k.replace("Seconds", "").lower() for k in STAGES] +
                    ["capacity", "efficiency", "nodes vs 1 thread"], scaling,
                    ["%s", "%d", "%.2f", "%s", "%.2f"] + ["%.2f"] * len(STAGES) +
                    ["%s", "%s", "%s"])

    if args.peers and results:
        peer_rows = []
        for name in names:
            ours = results[(name, max(threads))]
            peer_rows.append(("hcsmooth %s (%d thr.)" % (name, ours["threads"]), ours["wall"],
                              ours["smoothing"], ours["peak"], ours["min"], ours["mean"],
                              ours["inverted"], "", ""))
            for label, wall, solve, peak, qmin, qmean, inv in peer_runs(name, input_vtu(name)):
                peer_rows.append(("  " + label, wall, solve, peak, qmin, qmean, inv,
                                  "%.2f" % (solve / ours["smoothing"]),
                                  "%.2f" % (wall / ours["wall"])))
        print_table("peers on the same meshes (solve: the optimizer's own time; ratio = peer / "
                    "hcsmooth, > 1: hcsmooth faster)",
                    ["mesh / tool", "wall s", "solve s", "peak MiB", "min q", "mean q",
                     "inverted", "solve ratio", "wall ratio"], peer_rows,
                    ["%s", "%.2f", "%.2f", "%.0f", "%.4f", "%.4f", "%d", "%s", "%s"])

    if args.variants:
        variants(names, max(threads), args.variants, args.plot)

    if "propeller-1m" in names and results:
        r = results[("propeller-1m", max(threads))]
        grid = grid_mebibytes(os.path.join(DATA, CASES["propeller-1m"][0]))
        libraries = process_mebibytes(HCSMOOTH)
        print("\n1M-tet propeller: %.2f s wall (target <= 15 s), peak %.0f MiB = %.2f x the input "
              "grid's %.0f MiB (target <= 2); without the %.0f MiB hcsmooth takes on a tiny mesh "
              "(its libraries): %.0f MiB = %.2f x" % (r["wall"], r["peak"], r["peak"] / grid, grid,
                                                      libraries, r["peak"] - libraries,
                                                      (r["peak"] - libraries) / grid))
    print("load average at the end: %s" % load_average())


if __name__ == "__main__":
    main()
