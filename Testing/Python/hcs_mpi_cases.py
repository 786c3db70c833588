"""The meshes of the distributed tests and where their serial references live (a module, not a
test: mpi_serial_reference.py writes the references, the mpi_*.py tests read them)."""
import os

DATA = os.environ["HCS_DATA_DIR"]
REFERENCE_DIR = os.path.join(os.environ["HCS_TEST_OUTPUT_DIR"], "mpi_reference")

# name: (mesh, CAD model, sweeps; 0 = until converged, at most 100)
CASES = {
    "gear4": ("gear_half_randomized.msh", "gear_half.step", 4),
    "gear": ("gear_half_randomized.msh", "gear_half.step", 0),
    "propeller6": ("propeller.msh", "propeller.step", 6),
    "propeller": ("propeller.msh", "propeller.step", 0),
    "fig1": ("fig1_face.msh", "fig1_face.step", 0),
    # gmsh's own order-4 hexahedra: the stored Jacobians of Lagrange cells on pieces
    "toyp4": ("toy_block_p4.msh", "toy_block.step", 1),
}

# A .pvtu of the propeller in 3 pieces (the reader's pieces), for reading with any rank count.
PVTU_PIECES = 3


def mesh_path(case):
    return os.path.join(DATA, CASES[case][0])


def cad_path(case):
    return os.path.join(DATA, CASES[case][1])


def sweeps(case):
    return CASES[case][2] or 100


def reference_path(case):
    """The serial result: hcsmooth's .vtu, its points in the reader's (global id) order."""
    return os.path.join(REFERENCE_DIR, case + ".vtu")


def pvtu_path():
    return os.path.join(REFERENCE_DIR, "propeller_pieces.pvtu")
