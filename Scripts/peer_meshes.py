"""Mesh conversions for Scripts/benchmark's side-by-side peer runs (run with /usr/bin/python3,
which has ParaView's vtkmodules). The peers are built outside the project and read other formats:

  peer_meshes.py to-vtk   IN.vtu OUT.vtk          legacy ASCII VTK (Mesquite's MeshImpl::read_vtk)
  peer_meshes.py to-medit IN.vtu OUT.mesh         Medit .mesh, tetrahedra only (untangle3d)
  peer_meshes.py back     TEMPLATE.vtu PEER OUT.vtu
      TEMPLATE with its points replaced by those of PEER (.vtk or .mesh, same nodes in the same
      order), so that `hcsmooth OUT.vtu --dry-run` measures the peer's result with our quality.

Only the cells of the highest dimension are exported: the peers smooth volume meshes, and the
lower-dimensional cells a .vtu may carry along would be taken for elements.
"""
import sys

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkCellTypes, vtkUnstructuredGrid
from vtkmodules.vtkIOLegacy import vtkUnstructuredGridReader, vtkUnstructuredGridWriter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter

VTK_TETRA = 10


def read_vtu(path):
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    if grid.GetNumberOfPoints() == 0:
        sys.exit("peer_meshes: cannot read %s" % path)
    return grid


def volume_cells(grid):
    """(types, connectivity rows) of the cells of the highest dimension."""
    types = numpy_support.vtk_to_numpy(grid.GetCellTypesArray())
    offsets = numpy_support.vtk_to_numpy(grid.GetCells().GetOffsetsArray())
    connectivity = numpy_support.vtk_to_numpy(grid.GetCells().GetConnectivityArray())
    dims = np.array([vtkCellTypes.GetDimension(int(t)) for t in np.unique(types)])
    top = dims.max()
    keep = [i for i, t in enumerate(types) if vtkCellTypes.GetDimension(int(t)) == top]
    return types[keep], [connectivity[offsets[i]:offsets[i + 1]] for i in keep]


def points(grid):
    return numpy_support.vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)


def to_vtk(source, target):
    grid = read_vtu(source)
    types, cells = volume_cells(grid)
    P = points(grid)
    with open(target, "w") as f:
        f.write("# vtk DataFile Version 3.0\nhcs benchmark\nASCII\nDATASET UNSTRUCTURED_GRID\n")
        f.write("POINTS %d double\n" % len(P))
        np.savetxt(f, P, fmt="%.17g")
        f.write("CELLS %d %d\n" % (len(cells), sum(len(c) + 1 for c in cells)))
        for c in cells:
            f.write("%d %s\n" % (len(c), " ".join(str(int(n)) for n in c)))
        f.write("CELL_TYPES %d\n" % len(cells))
        np.savetxt(f, types, fmt="%d")


def to_medit(source, target):
    grid = read_vtu(source)
    types, cells = volume_cells(grid)
    if np.any(types != VTK_TETRA):
        sys.exit("peer_meshes: untangle3d takes tetrahedra only (%s)" % source)
    P = points(grid)
    with open(target, "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 3\nVertices\n%d\n" % len(P))
        np.savetxt(f, np.hstack([P, np.zeros((len(P), 1))]), fmt="%.17g %.17g %.17g %d")
        f.write("Tetrahedra\n%d\n" % len(cells))
        T = np.array(cells, dtype=np.int64) + 1
        np.savetxt(f, np.hstack([T, np.zeros((len(T), 1), dtype=np.int64)]), fmt="%d")
        f.write("End\n")


def read_medit_points(path):
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while lines[i].strip() != "Vertices":
        i += 1
    count = int(lines[i + 1])
    return np.array([[float(x) for x in line.split()[:3]] for line in lines[i + 2:i + 2 + count]])


def read_vtk_points(path):
    reader = vtkUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    return points(reader.GetOutput())


def back(template, peer, target):
    grid = read_vtu(template)
    P = read_medit_points(peer) if peer.endswith(".mesh") else read_vtk_points(peer)
    if len(P) != grid.GetNumberOfPoints():
        sys.exit("peer_meshes: %s has %d points, %s %d" %
                 (peer, len(P), template, grid.GetNumberOfPoints()))
    result = vtkUnstructuredGrid()
    result.DeepCopy(grid)
    result.GetPoints().SetData(numpy_support.numpy_to_vtk(P, deep=True))
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetInputData(result)
    writer.SetFileName(target)
    writer.SetDataModeToAppended()
    if writer.Write() != 1:
        sys.exit("peer_meshes: cannot write %s" % target)


def main():
    commands = {"to-vtk": (to_vtk, 2), "to-medit": (to_medit, 2), "back": (back, 3)}
    if len(sys.argv) < 2 or sys.argv[1] not in commands or \
            len(sys.argv) != 2 + commands[sys.argv[1]][1]:
        sys.exit(__doc__)
    function, _ = commands[sys.argv[1]]
    function(*sys.argv[2:])


if __name__ == "__main__":
    main()
