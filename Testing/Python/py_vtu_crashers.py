"""The .vtu inputs of Testing/Data/vtu_crashers (found by Testing/Fuzz) kill or hang VTK 9.2's own
vtkXMLUnstructuredGridReader (checked here, each in a child process: a signal, or still running
after VTK_HANG seconds where a good file takes a fraction of one), and hcsmooth
refuses each with exit code 1 and the error message of hcsVtuPreCheck, which names the element
and its line, before VTK's reader sees the file. The CAD file is a valid one: only the mesh is bad.
The plugin's vtkCheckedXMLUnstructuredGridReader (ParaView's "Checked VTU Reader") refuses each
too, with the same message, in a process that survives; on a valid file its output is VTK's
reader's, array for array, and a valid file with a tag a megabyte long is read."""
import os
import re
import resource
import subprocess
import sys

data = os.environ["HCS_DATA_DIR"]
binary = os.path.join(os.environ["HCS_BINARY_DIR"], "bin", "hcsmooth")
out_dir = os.environ["HCS_TEST_OUTPUT_DIR"]
crashers = os.path.join(data, "..", "Testing", "Data", "vtu_crashers")
cad = os.path.join(data, "tiny_box.step")
READ_CHECKED = ("import sys\n"
                "from hierarchicalcadsmoother import vtkCheckedXMLUnstructuredGridReader\n"
                "from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow\n"
                "window = vtkStringOutputWindow(); vtkOutputWindow.SetInstance(window)\n"
                "r = vtkCheckedXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1])\n"
                "ok = r.Update(0, None)\n"
                "said = window.GetOutput().count('vtkCheckedXMLUnstructuredGridReader.cxx')\n"
                "print(('REFUSED %d times: ' % said + window.GetOutput()) if not ok else 'READ',\n"
                "      flush=True)\n")
READ_WITH_VTK = ("import sys\n"
                 "from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader\n"
                 "r = vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.Update()\n")


def limit_memory():
    # What the fuzzer gives each child: a count of 1e11 must fail to allocate, not swap.
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))


VTK_HANG = 20


def vtk_alone(path):
    """'signal N', 'hang' or 'exit N' of VTK's reader on `path` in a child process."""
    try:
        vtk = subprocess.run(["/usr/bin/python3", "-c", READ_WITH_VTK, path],
                             capture_output=True, timeout=VTK_HANG, preexec_fn=limit_memory)
    except subprocess.TimeoutExpired:
        return "hang"
    return ("signal %d" % -vtk.returncode) if vtk.returncode < 0 else ("exit %d" % vtk.returncode)


failures = 0
files = sorted(f for f in os.listdir(crashers) if f.endswith(".vtu"))
if not files:
    print("FAILED: no regression inputs in", crashers)
    sys.exit(1)
for name in files:
    path = os.path.join(crashers, name)
    vtk = vtk_alone(path)
    if vtk.startswith("exit"):
        failures += 1
        print("FAILED: %s neither crashes nor hangs VTK's reader (%s): not a regression input"
              % (name, vtk))
    try:
        checked = subprocess.run(["/usr/bin/python3", "-c", READ_CHECKED, path],
                                 capture_output=True, text=True, timeout=120,
                                 preexec_fn=limit_memory)
        # Refused once: the information request says why, the data request after it fails
        # without repeating it.
        if checked.returncode != 0 or "REFUSED 1 times" not in checked.stdout or \
                not re.search(r"line [0-9]+", checked.stdout):
            failures += 1
            print("FAILED: %s: checked reader exit %d, %r %r" % (
                name, checked.returncode, checked.stdout[-100:], checked.stderr[-300:]))
    except subprocess.TimeoutExpired:
        failures += 1
        print("FAILED: %s: the checked reader still running after 120 s" % name)
    output = os.path.join(out_dir, "vtu_crasher_out.vtu")
    try:
        result = subprocess.run([binary, path, "--cad", cad, "-o", output], capture_output=True,
                                text=True, timeout=120, preexec_fn=limit_memory)
    except subprocess.TimeoutExpired:
        failures += 1
        print("FAILED: %s: hcsmooth still running after 120 s" % name)
        continue
    errors = [line for line in result.stderr.splitlines() if line.startswith("hcsmooth: error:")]
    # The message must be the pre-check's, naming the element and its line: an "out of memory"
    # from the handler of last resort would mean VTK's reader got the file after all.
    if result.returncode != 1 or not errors or not re.search(r"line [0-9]+", errors[0]) or \
            os.path.exists(output):
        failures += 1
        print("FAILED: %s: hcsmooth exit %d, stderr %r" % (name, result.returncode,
                                                           result.stderr[-300:]))
    else:
        print("%-45s VTK alone: %s; hcsmooth: %s" % (name, vtk, errors[0]))

# A valid file: the checked reader gives what VTK's reader gives.
from hierarchicalcadsmoother import vtkCheckedXMLUnstructuredGridReader
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

valid = os.path.join(out_dir, "vtu_checked_valid.vtu")
subprocess.run([binary, os.path.join(data, "tiny_box.msh"), "--cad", cad, "-o", valid,
                "--max-sweeps", "2"], check=True, capture_output=True)
grids = []
for reader in (vtkXMLUnstructuredGridReader(), vtkCheckedXMLUnstructuredGridReader()):
    reader.SetFileName(valid)
    reader.Update()
    grids.append(reader.GetOutput())
plain, checked = grids
same = (plain.GetNumberOfCells() == checked.GetNumberOfCells() > 0 and
        (vtk_to_numpy(plain.GetPoints().GetData()) ==
         vtk_to_numpy(checked.GetPoints().GetData())).all())
for attributes in ("GetPointData", "GetCellData"):
    a, b = getattr(plain, attributes)(), getattr(checked, attributes)()
    same = same and a.GetNumberOfArrays() == b.GetNumberOfArrays() > 0
    for k in range(a.GetNumberOfArrays()):
        x, y = a.GetArray(k), b.GetArray(a.GetArrayName(k))
        same = same and y is not None and (vtk_to_numpy(x) == vtk_to_numpy(y)).all()
if not same:
    failures += 1
    print("FAILED: the checked reader's output differs from VTK's on a valid file")

# A valid file with a tag a megabyte long (an attribute VTK ignores): the pre-check scans it
# without recursing per character (std::regex did, and overflowed the stack: SIGSEGV), and
# hcsmooth reads the file.
long_tag = os.path.join(out_dir, "vtu_long_tag.vtu")
text = open(valid, "rb").read()
at = text.index(b"<DataArray ") + len(b"<DataArray ")
open(long_tag, "wb").write(text[:at] + b'Comment="' + b"x" * (1 << 20) + b'" ' + text[at:])
result = subprocess.run([binary, long_tag, "--cad", cad, "-o",
                         os.path.join(out_dir, "vtu_long_tag_out.vtu"), "--max-sweeps", "1"],
                        capture_output=True, text=True, timeout=120)
if result.returncode != 0:
    failures += 1
    print("FAILED: a valid .vtu with a 1 MiB tag: hcsmooth exit %d, stderr %r"
          % (result.returncode, result.stderr[-300:]))

if failures:
    sys.exit(1)
print("vtu regression set: every input refused with a message (hcsmooth and the checked reader)")
