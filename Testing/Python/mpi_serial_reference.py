"""Fixture of the distributed tests: the serial results they must reproduce, computed by hcsmooth
(no MPI, no ParaView: the independent serial path), one thread, and a .pvtu of the propeller in 3
pieces written by a serial process from the reader's pieces. Run by /usr/bin/python3."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hcs_mpi_cases as cases  # noqa: E402

from hierarchicalcadsmoother import vtkGmshCADMeshReader  # noqa: E402
from vtkmodules.vtkIOParallelXML import vtkXMLPUnstructuredGridWriter  # noqa: E402

binary = os.path.join(os.environ["HCS_BINARY_DIR"], "bin", "hcsmooth")
os.makedirs(cases.REFERENCE_DIR, exist_ok=True)
failed = False
for case in cases.CASES:
    command = [binary, cases.mesh_path(case), "--cad", cases.cad_path(case),
               "-o", cases.reference_path(case), "--threads", "1",
               "--max-sweeps", str(cases.sweeps(case)), "-q"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=1200)
    print(case, "exit", result.returncode, result.stderr.strip())
    # Exit 3: cells still inverted (gmsh's order-4 block after one sweep); still a result the
    # distributed runs must reproduce.
    failed = failed or result.returncode not in (0, 3) or \
        not os.path.exists(cases.reference_path(case))

# The pieces a serial process asks the reader for, one by one.
reader = vtkGmshCADMeshReader()
reader.SetFileName(cases.mesh_path("propeller"))
writer = vtkXMLPUnstructuredGridWriter()
writer.SetInputConnection(reader.GetOutputPort())
writer.SetFileName(cases.pvtu_path())
writer.SetNumberOfPieces(cases.PVTU_PIECES)
writer.SetStartPiece(0)
writer.SetEndPiece(cases.PVTU_PIECES - 1)
failed = failed or writer.Write() != 1
sys.exit(1 if failed else 0)
