"""pvpython: the Mesh Distortion Quality filter through paraview.simple on the Fig. 1 quads read
by the plugin's reader (File > Open of a .msh): per-cell arrays, the 8 inverted quads
(Data/README.md), and a statistics table on port 1 whose "All" row agrees with the cell arrays
(recomputed here with numpy)."""
import os
import sys

from paraview import servermanager, simple

simple.LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)
from paraview import simple  # noqa: E402,F811
from vtkmodules.numpy_interface import dataset_adapter as dsa  # noqa: E402
import numpy as np  # noqa: E402

failures = []


def check(condition, what):
    print(("ok: " if condition else "FAILED: ") + what)
    if not condition:
        failures.append(what)


mesh_file = os.path.join(os.environ["HCS_DATA_DIR"], "fig1_face.msh")
reader = simple.OpenDataFile(mesh_file)
check(reader is not None and reader.GetXMLName() == "GmshCADMeshReader",
      "File > Open of a .msh picks the Gmsh CAD Mesh Reader")
quality = simple.MeshDistortionQuality(Input=reader)
quality.Delta = 0.0
quality.UpdatePipeline()
grid = dsa.WrapDataObject(servermanager.Fetch(quality))
for name in ("Quality", "Distortion", "Inverted", "MinimumScaledJacobian"):
    check(grid.CellData[name] is not None, "cell array %s" % name)
q = np.asarray(grid.CellData["Quality"])
inverted = np.asarray(grid.CellData["Inverted"])
check(len(q) == 144, "144 quads")
check(int(inverted.sum()) == 8, "8 inverted quads, got %d" % int(inverted.sum()))
check(bool(np.all(q[inverted == 1] == 0)), "inverted quads have quality 0")
check(bool(np.all((q >= 0) & (q <= 1))), "quality in [0, 1]")

table = servermanager.Fetch(quality, idx=1)
rows = {table.GetValueByName(r, "CellType").ToString(): r for r in range(table.GetNumberOfRows())}
check("All" in rows and "Quadrilateral" in rows, "statistics rows %s" % sorted(rows))
if "All" in rows:
    r = rows["All"]
    value = lambda column: table.GetValueByName(r, column).ToDouble()  # noqa: E731
    check(value("Count") == 144 and value("Inverted") == 8, "count and inverted of the table")
    check(abs(value("Minimum") - q.min()) < 1e-12, "minimum")
    check(abs(value("Maximum") - q.max()) < 1e-12, "maximum")
    check(abs(value("Mean") - q.mean()) < 1e-12, "mean")
    check(abs(value("StandardDeviation") - q.std()) < 1e-12, "standard deviation")

sys.exit(1 if failures else 0)
