"""gmsh's own verdict on a volume mesh: the number of 3D elements with a non-positive Jacobian
determinant at one of their nodes (gmsh.model.mesh.getJacobians at the element's reference
nodes). Planar meshes get none ("cells": 0): gmsh's determinants of 2D elements in 3D carry no
sign. An independent reference for the inverted counts of the project's
quality filter (which certifies the sign everywhere in the cell, so it may count more, never
fewer for linear cells). Prints one JSON object.

  /usr/bin/python3 Data/Scripts/hcs_nodal_validity.py CAD MSH
"""
import json
import sys

import gmsh
import numpy as np

import hcs_mesh_common as C


def nodal_validity(cad, msh):
    C.init()
    C.reopen_step(cad)
    gmsh.merge(msh)
    result = {"cells": 0, "inverted": 0, "types": {}}
    for t in gmsh.model.mesh.getElementTypes(3):
        name, _, _, count, local, _ = gmsh.model.mesh.getElementProperties(t)
        _, det, _ = gmsh.model.mesh.getJacobians(t, local)
        det = np.array(det).reshape(-1, count)
        bad = int((det.min(axis=1) <= 0).sum())
        result["types"][name] = [int(det.shape[0]), bad]
        result["cells"] += int(det.shape[0])
        result["inverted"] += bad
    gmsh.finalize()
    return result


if __name__ == "__main__":
    print(json.dumps(nodal_validity(sys.argv[1], sys.argv[2])))
