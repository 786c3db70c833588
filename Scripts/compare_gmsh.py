"""Compares hcsmooth with the mesh optimizers of Gmsh 4.8 on the bundled meshes.

For every case, each Gmsh optimizer runs on the mesh merged onto its STEP model (so Gmsh knows
the geometry), and hcsmooth runs hierarchically and with fixed boundary. The quality of every
result is measured the same way, by `hcsmooth --dry-run` (the quality filter of this project:
1 / distortion, inverted cells count as 0; for Lagrange cells "inverted" means not proved valid
by the Bezier certificate). Prints a table; a benchmark, it never fails on a number. Run with
Debian's /usr/bin/python3 (it has the gmsh module):

    /usr/bin/python3 Scripts/compare_gmsh.py [--build build] [--cases fig1_face,gear]
        [--time-limit SECONDS]

The high-order case (toy_block_p4: gmsh's own degree-4 mesh of the tangled toy block) runs
Gmsh's high-order optimizer ("HighOrder") and hcsmooth with a bounded number of sweeps. Every
run is a child process killed after --time-limit seconds (default 600): Gmsh's optimizer ran
for more than 15 minutes on this block. A killed run is printed as "timed out after N s".
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "Data")

# name: (mesh, STEP model, Gmsh optimizers that apply to its cells)
CASES = {
    "fig1_face": ("fig1_face.msh", "fig1_face.step", ["Laplace2D", "Relocate2D"]),
    "fig1_face_tri": ("fig1_face_tri.msh", "fig1_face.step", ["Laplace2D", "Relocate2D"]),
    "toy_block": ("toy_block.msh", "toy_block.step", ["Relocate3D"]),
    "gear": ("gear_half_randomized.msh", "gear_half.step", ["Relocate3D"]),
    "propeller": ("propeller.msh", "propeller.step", ["", "Relocate3D"]),
    "toy_block_p4": ("toy_block_p4.msh", "toy_block.step", ["HighOrder"]),
}

# Extra hcsmooth flags per case: an order-4 sweep costs tens of seconds, so the high-order case
# runs a bounded number of sweeps.
HCSMOOTH_FLAGS = {"toy_block_p4": ["--max-sweeps", "10"]}

# Runs in a child process: Gmsh is a process-wide singleton, and an optimizer may abort.
GMSH_CHILD = r"""
import sys, time, gmsh
step, mesh, method, iterations, out = sys.argv[1:6]
gmsh.initialize(["gmsh", "-nopopup"])
gmsh.option.setNumber("General.Terminal", 0)
gmsh.open(step)
gmsh.merge(mesh)
start = time.time()
gmsh.model.mesh.optimize(method, force=True, niter=int(iterations))
print("SECONDS %.3f" % (time.time() - start))
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.option.setNumber("Mesh.SaveParametric", 1)
gmsh.option.setNumber("Mesh.SaveAll", 1)
gmsh.write(out)
"""


def table_rows(text):
    """The rows of hcsmooth's quality table (last column: the result)."""
    rows = {}
    for line in text.splitlines():
        m = re.match(r"^(elements|inverted elem\.|minimum|maximum|mean|deviation)\s+(.*)$",
                     line)
        if m:
            rows[m.group(1)] = float(m.group(2).split()[-1])
    return rows


def quality_of(hcsmooth, mesh, step):
    run = subprocess.run([hcsmooth, mesh, "--cad", step, "--dry-run"], capture_output=True,
                         text=True)
    return table_rows(run.stdout) if run.returncode == 0 else None


def run_limited(command, limit):
    """subprocess.run with a time limit; returns (completed process or None, wall seconds)."""
    start = time.time()
    try:
        return subprocess.run(command, capture_output=True, text=True, timeout=limit), \
            time.time() - start
    except subprocess.TimeoutExpired:
        return None, time.time() - start


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--gmsh-iterations", type=int, default=5)
    ap.add_argument("--time-limit", type=float, default=600.0,
                    help="seconds after which a run (Gmsh or hcsmooth) is killed")
    args = ap.parse_args()
    hcsmooth = os.path.join(args.build, "bin", "hcsmooth")
    if not os.path.exists(hcsmooth):
        sys.exit("compare_gmsh: build first (Scripts/build): no " + hcsmooth)

    print("%-14s %-26s %8s %9s %8s %8s %9s" % ("mesh", "method", "cells", "inverted", "minimum",
                                                "mean", "seconds"))
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.cases.split(","):
            mesh_file, step_file, optimizers = CASES[name]
            mesh, step = os.path.join(DATA, mesh_file), os.path.join(DATA, step_file)

            def show(method, rows, seconds):
                if rows is None:
                    print("%-14s %-26s %s" % (name, method, "failed"))
                    return
                print("%-14s %-26s %8d %9d %8.4f %8.4f %9s" % (
                    name, method, rows["elements"], rows["inverted elem."], rows["minimum"],
                    rows["mean"], "%.2f" % seconds if seconds is not None else "-"))

            show("input", quality_of(hcsmooth, mesh, step), None)
            for optimizer in optimizers:
                out = os.path.join(tmp, "%s_%s.msh" % (name, optimizer or "default"))
                run, wall = run_limited([sys.executable, "-c", GMSH_CHILD, step, mesh, optimizer,
                                         str(args.gmsh_iterations), out], args.time_limit)
                label = "gmsh %s x%d" % (optimizer or "(default tet)", args.gmsh_iterations)
                if run is None:
                    print("%-14s %-26s timed out after %.0f s" % (name, label, wall))
                    continue
                seconds = re.search(r"SECONDS ([0-9.]+)", run.stdout)
                rows = quality_of(hcsmooth, out, step) if run.returncode == 0 else None
                show(label, rows, float(seconds.group(1)) if seconds else None)
            for label, flags in (("hcsmooth fixed boundary", ["--fixed-boundary"]),
                                 ("hcsmooth hierarchical", [])):
                out = os.path.join(tmp, "%s.vtu" % name)
                history = os.path.join(tmp, "%s.csv" % name)
                run, wall = run_limited([hcsmooth, mesh, "--cad", step, "-o", out, "--history",
                                         history, "-q"] + flags + HCSMOOTH_FLAGS.get(name, []),
                                        args.time_limit)
                if run is None:
                    print("%-14s %-26s timed out after %.0f s" % (name, label, wall))
                    continue
                rows, seconds = None, None
                # Exit code 3: written, but some cells are still inverted (the table says how
                # many).
                if run.returncode in (0, 3):
                    rows = quality_of(hcsmooth, out, step)
                    # Smoothing time only (the Seconds column of the last sweep), like Gmsh's.
                    with open(history) as f:
                        seconds = float(list(csv.DictReader(f))[-1]["Seconds"])
                show(label, rows, seconds)


if __name__ == "__main__":
    main()
