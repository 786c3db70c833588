"""The hcsmooth command line: a run on the Fig. 1 quads writes a .vtu and a history CSV, and the
table it prints agrees with the arrays of the files it wrote (recomputed here with numpy); bad
command lines exit 2, failures exit 1, with a message and no output file; inverted cells left
(--delta 0: "converged" but tangled) exit 3 with a warning, the output written. Paths are checked
before any work (FIFOs, directories, unwritable outputs, outputs that are the input or each
other) and a failed run leaves no file behind."""
import csv
import glob
import os
import shutil
import subprocess
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

binary = os.path.join(os.environ["HCS_BINARY_DIR"], "bin", "hcsmooth")
data = os.environ["HCS_DATA_DIR"]
out_dir = os.environ["HCS_TEST_OUTPUT_DIR"]
mesh = os.path.join(data, "fig1_face.msh")
step = os.path.join(data, "fig1_face.step")
output = os.path.join(out_dir, "cli_fig1.vtu")
history = os.path.join(out_dir, "cli_fig1_history.csv")
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAILED:", what)


def run(*args):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=600)


for path in (output, history):
    if os.path.exists(path):
        os.remove(path)

result = run(mesh, "--cad", step, "-o", output, "--history", history, "--max-sweeps", "30")
print(result.stdout)
check(result.returncode == 0, "exit code 0 on success, got %d: %s" % (result.returncode,
                                                                       result.stderr))
check(os.path.exists(output) and os.path.exists(history), "output and history written")

rows = {}
for line in result.stdout.splitlines():
    parts = line.rsplit(None, 2)
    if len(parts) == 3 and parts[0].strip() in ("elements", "inverted elem.", "minimum",
                                                 "maximum", "mean", "deviation"):
        rows[parts[0].strip()] = (float(parts[1]), float(parts[2]))
check(len(rows) == 6, "six table rows printed, got %s" % sorted(rows))

reader = vtkXMLUnstructuredGridReader()
reader.SetFileName(output)
reader.Update()
grid = reader.GetOutput()
quality = vtk_to_numpy(grid.GetCellData().GetArray("Quality"))
inverted = vtk_to_numpy(grid.GetCellData().GetArray("Inverted"))
check(grid.GetNumberOfCells() == 144, "144 quads written")
if len(rows) == 6:
    check(rows["elements"][1] == grid.GetNumberOfCells(), "element count")
    check(rows["inverted elem."][0] == 8, "8 inverted quads in the input (Data/README.md)")
    check(rows["inverted elem."][1] == int(inverted.sum()), "inverted count of the output")
    check(abs(rows["minimum"][1] - quality.min()) < 1e-4, "minimum quality")
    check(abs(rows["maximum"][1] - quality.max()) < 1e-4, "maximum quality")
    check(abs(rows["mean"][1] - quality.mean()) < 1e-4, "mean quality")
    check(abs(rows["deviation"][1] - quality.std()) < 1e-4, "deviation")
with open(history) as f:
    table = list(csv.DictReader(f))
check(1 <= len(table) <= 31, "history rows: %d" % len(table))
check(int(float(table[-1]["InvertedCount"])) == int(inverted.sum()),
      "last history row matches the output")
check(inverted.sum() == 0 and ", untangled," in result.stdout.splitlines()[-1],
      "untangled reported: %s" % result.stdout.splitlines()[-1:])

# delta = 0 cannot untangle (infinite objective on inverted cells): the run stops moving, but
# that is no success: exit 3, a warning naming the inverted cells, the output still written.
tangled_output = os.path.join(out_dir, "cli_fig1_delta0.vtu")
result = run(mesh, "--cad", step, "-o", tangled_output, "--delta", "0")
reader.SetFileName(tangled_output)
reader.Modified()
reader.Update()
left = int(vtk_to_numpy(reader.GetOutput().GetCellData().GetArray("Inverted")).sum())
check(result.returncode == 3 and left > 0, "--delta 0 exits 3: %d, %d inverted" %
      (result.returncode, left))
check("%d inverted cell(s) remain" % left in result.stderr, "warning: %s" % result.stderr[-300:])
check("NOT untangled" in result.stdout, "not untangled reported")

# --dry-run prints the input table only and writes nothing.
result = run(mesh, "--cad", step, "--dry-run")
check(result.returncode == 0 and "inverted elem." in result.stdout, "--dry-run")

# Bad command lines: exit 2 with usage or a message.
for args in ([], [mesh, "--cad", step], [mesh, "--cad", step, "-o", "x.vtk"],
             [mesh, "--cad", step, "-o", output, "--tolerance", "abc"],
             [mesh, "--cad", step, "-o", output, "--bogus"],
             [mesh, "--cad", step, "-o", output, "--tolerance", "0"],
             [mesh, "--cad", step, "-o", output, "--max-sweeps", "2.5"],
             [mesh, "--cad", step, "-o", output, "--threads", "-1"],
             [mesh, "--cad", step, "-o", output, "--delta", "-1"]):
    result = run(*args)
    check(result.returncode == 2 and result.stderr, "exit 2 for %s" % args)

# Failures: exit 1, message, no output written.
missing_output = os.path.join(out_dir, "cli_should_not_exist.vtu")
for args in ([os.path.join(data, "no_such.msh"), "--cad", step, "-o", missing_output],
             [mesh, "--cad", os.path.join(data, "gear_half.step"), "-o", missing_output]):
    result = run(*args)
    check(result.returncode == 1 and result.stderr, "exit 1 for %s: %d" % (args,
                                                                          result.returncode))
    check(not os.path.exists(missing_output), "no output after a failure")

# A curve node whose stored parameter is wrong: a failure that names the mismatch, or, with
# --reproject, a warning and a result (the reader must not reject it before the smoother can).
bad_mesh = os.path.join(out_dir, "cli_fig1_bad_parameter.msh")
import gmsh  # noqa: E402
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.open(mesh)
for dim, tag in gmsh.model.getEntities(1):
    nodes, coords, params = gmsh.model.mesh.getNodes(dim, tag, includeBoundary=False,
                                                     returnParametricCoord=True)
    if len(nodes):
        gmsh.model.mesh.setNode(nodes[0], list(coords[:3]), [params[0] + 0.05])
        break
gmsh.option.setNumber("Mesh.SaveParametric", 1)
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.write(bad_mesh)
gmsh.finalize()
result = run(bad_mesh, "--cad", step, "-o", missing_output)
check(result.returncode == 1 and "do not match" in result.stderr,
      "a wrong parameter fails: %d %s" % (result.returncode, result.stderr[-300:]))
result = run(bad_mesh, "--cad", step, "-o", output, "--reproject")
check(result.returncode == 0 and "recomputed by projection" in result.stderr,
      "--reproject repairs it: %d %s" % (result.returncode, result.stderr[-300:]))

# ---- checks before work, atomic writes -------------------------------------------------------
def leftovers():
    return glob.glob(os.path.join(out_dir, ".*.tmp*"))


def same_bytes(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


# --history equal to -o: refused before anything is read (it used to leave a CSV as the mesh).
clash = os.path.join(out_dir, "cli_clash.vtu")
if os.path.exists(clash):
    os.remove(clash)
result = run(mesh, "--cad", step, "-o", clash, "--history", clash)
check(result.returncode == 2 and "same file" in result.stderr,
      "--history = -o refused: %d %s" % (result.returncode, result.stderr[-200:]))
check(not os.path.exists(clash), "nothing written when --history = -o")

# -o equal to the input: refused without --force (the input is kept), replaced with it.
own = os.path.join(out_dir, "cli_own.vtu")
shutil.copy(output, own)
keep = os.path.join(out_dir, "cli_own_copy.vtu")
shutil.copy(own, keep)
result = run(own, "--cad", step, "-o", own, "--max-sweeps", "2")
check(result.returncode == 2 and "--force" in result.stderr,
      "-o = input refused: %d %s" % (result.returncode, result.stderr[-200:]))
check(same_bytes(own, keep), "the input is untouched")
result = run(own, "--cad", step, "-o", os.path.join(out_dir, ".", "cli_own.vtu"), "--force",
             "--max-sweeps", "2")
check(result.returncode == 0 and not same_bytes(own, keep),
      "--force replaces the input: %d %s" % (result.returncode, result.stderr[-200:]))

# Unwritable outputs are reported before smoothing: no table, no progress, no file.
for args, what in (([ "-o", os.path.join(out_dir, "no_such_dir", "x.vtu")], "missing directory"),
                   (["-o", os.path.join(out_dir, "a_directory.vtu")], "a directory"),
                   (["-o", missing_output, "--history",
                     os.path.join(out_dir, "no_such_dir", "h.csv")], "history directory")):
    os.makedirs(os.path.join(out_dir, "a_directory.vtu"), exist_ok=True)
    result = run(mesh, "--cad", step, *args)
    check(result.returncode == 1 and "cannot write" in result.stderr and
          "smoothed" not in result.stdout,
          "%s refused before smoothing: %d %s %s" % (what, result.returncode,
                                                    result.stderr[-200:], result.stdout[-200:]))
    check(not os.path.exists(missing_output), "no output after %s" % what)

# FIFOs as the input or the CAD file: refused at once, never opened (that would block).
fifo_mesh = os.path.join(out_dir, "cli_fifo.vtu")
fifo_cad = os.path.join(out_dir, "cli_fifo.step")
for fifo in (fifo_mesh, fifo_cad):
    if os.path.exists(fifo):
        os.remove(fifo)
    os.mkfifo(fifo)
for args, what in (([fifo_mesh, "--cad", step], "FIFO input"),
                   ([output, "--cad", fifo_cad], "FIFO CAD file (.vtu input)"),
                   ([mesh, "--cad", fifo_cad], "FIFO CAD file (.msh input)")):
    started = time.time()
    result = subprocess.run([binary, *args, "-o", missing_output], capture_output=True,
                            text=True, timeout=120)
    check(result.returncode == 1 and "not a regular file" in result.stderr,
          "%s: %d %s" % (what, result.returncode, result.stderr[-200:]))
    check(time.time() - started < 60, "%s answered at once" % what)

# Out of memory: under a shrinking address-space limit a run either completes, cannot even load
# its libraries (the loader's exit 127), or fails with "out of memory" (exit 1, no output, no
# temporary file left), while reading (libgmsh's bad_alloc) or while smoothing; never a signal. The limits span the window in which the libraries load
# but the propeller's smoothing does not fit, wherever this machine puts it.
import resource

propeller = os.path.join(data, "propeller.msh")
oom_output = os.path.join(out_dir, "cli_oom.vtu")
outcomes = []
for megabytes in range(200, 520, 20):
    if os.path.exists(oom_output):
        os.remove(oom_output)
    limit = megabytes << 20

    def limited(limit=limit):
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    result = subprocess.run([binary, propeller, "--cad", os.path.join(data, "propeller.step"),
                             "-o", oom_output, "--max-sweeps", "1"], capture_output=True,
                            text=True, timeout=600, preexec_fn=limited)
    outcomes.append((megabytes, result.returncode))
    check(result.returncode >= 0, "%d MiB: killed by signal %d" % (megabytes, -result.returncode))
    if result.returncode == 1:
        check("out of memory" in result.stderr,
              "%d MiB: exit 1 says out of memory: %s" % (megabytes, result.stderr[-300:]))
        check(not os.path.exists(oom_output), "%d MiB: no output after out of memory" % megabytes)
    if result.returncode == 0:
        break  # larger limits succeed as well
print("address-space limit (MiB) -> exit code:", outcomes)
check(any(code == 1 for _, code in outcomes),
      "some limit between 200 and 500 MiB runs out of memory: %s" % outcomes)

check(not leftovers(), "no temporary files left: %s" % leftovers())

if failures:
    sys.exit(1)
print("hcsmooth command line: all checks passed")
