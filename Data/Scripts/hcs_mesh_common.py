"""Shared helpers of the Data/ generation scripts (run with /usr/bin/python3, the gmsh 4.8 API).

Every script follows the same recipe so that the mesh entity tags are gmsh's numbering of the
STEP file (which is the TopExp::MapShapes order the C++ side uses):
  1. build the geometry with the OCC kernel and write the .step,
  2. gmsh.clear() + gmsh.open(step) and mesh THAT model,
  3. write the .msh (4.1, parametric coordinates saved),
  4. re-open the .step, merge the .msh and verify every node against the CAD (verify_mesh_file):
     the node's parametric coordinates, evaluated on its entity, must give its position.
Any failed check raises, so a script never silently writes a wrong mesh.
"""

import math
import os
import sys

import gmsh
import numpy as np

DATA_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


class CheckFailed(RuntimeError):
    pass


def init():
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.Verbosity", 2)


def set_msh_options(binary=False):
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.SaveParametric", 1)
    gmsh.option.setNumber("Mesh.Binary", 1 if binary else 0)
    # Keep only the mesh entities (no physical groups in these files): save everything.
    gmsh.option.setNumber("Mesh.SaveAll", 1)


def write_step(path):
    gmsh.write(path)


def reopen_step(path):
    """Fresh model from the STEP file: its entity tags are the ones the mesh must carry."""
    gmsh.clear()
    gmsh.open(path)
    gmsh.model.occ.synchronize()


def model_size():
    xmin, ymin, zmin, xmax, ymax, zmax = gmsh.model.getBoundingBox(-1, -1)
    return math.sqrt((xmax - xmin) ** 2 + (ymax - ymin) ** 2 + (zmax - zmin) ** 2)


def check_classification(rel_tol=1e-9, verbose=True):
    """Checks the nodes of the current model entity by entity.

    Each node must belong to exactly one entity (its lowest-dimensional one: gmsh stores every
    node once, on the entity it is classified on), and curve/surface nodes must sit where their
    parametric coordinates put them on the CAD entity. Returns per-dimension node counts."""
    size = model_size()
    seen = {}
    counts = [0, 0, 0, 0]
    worst = 0.0
    for dim in range(4):
        for _, tag in gmsh.model.getEntities(dim):
            tags, xyz, par = gmsh.model.mesh.getNodes(dim, tag, includeBoundary=False,
                                                      returnParametricCoord=True)
            n = len(tags)
            counts[dim] += n
            for t in tags:
                if t in seen:
                    raise CheckFailed("node %d on entities %s and %s" % (t, seen[t], (dim, tag)))
                seen[t] = (dim, tag)
            if n == 0 or dim == 3:
                continue
            if dim == 0:
                if n != 1:
                    raise CheckFailed("vertex %d carries %d nodes" % (tag, n))
                err = np.linalg.norm(np.array(gmsh.model.getValue(0, tag, [])) -
                                     np.array(xyz)) / size
                worst = max(worst, err)
                if err > rel_tol:
                    raise CheckFailed("vertex %d: node off the CAD vertex by %.3g" % (tag, err))
                continue
            if len(par) != n * dim:
                raise CheckFailed("entity (%d,%d): %d parametric values for %d nodes" %
                                  (dim, tag, len(par), n))
            ev = np.array(gmsh.model.getValue(dim, tag, list(par))).reshape(-1, 3)
            err = np.linalg.norm(ev - np.array(xyz).reshape(-1, 3), axis=1).max() / size
            worst = max(worst, err)
            if err > rel_tol:
                raise CheckFailed("entity (%d,%d): node off its parametric position by %.3g "
                                  "(relative to model size)" % (dim, tag, err))
    all_tags, _, _ = gmsh.model.mesh.getNodes()
    if len(set(all_tags)) != len(seen):
        raise CheckFailed("%d nodes in the mesh but %d classified" % (len(set(all_tags)), len(seen)))
    if verbose:
        print("  classification ok: nodes on vertices/curves/surfaces/volumes = %s, "
              "worst parametric error %.2e" % (counts, worst))
    return counts


def nodes_dict():
    tags, xyz, _ = gmsh.model.mesh.getNodes()
    xyz = np.array(xyz).reshape(-1, 3)
    return {int(t): xyz[i] for i, t in enumerate(tags)}


def elements_of_dim(dim):
    """[(gmsh element type, connectivity array (n_elem x n_nodes), element tags)] of dimension dim."""
    out = []
    types, etags, enodes = gmsh.model.mesh.getElements(dim)
    for t, et, en in zip(types, etags, enodes):
        props = gmsh.model.mesh.getElementProperties(t)
        nn = props[3]
        out.append((int(t), np.array(en, dtype=np.int64).reshape(-1, nn), np.array(et)))
    return out


def coords_array(conn, node_map):
    return np.array([[node_map[int(n)] for n in row] for row in conn])


def quad_corner_areas(P, normal=(0.0, 0.0, 1.0)):
    """Signed corner areas of quads (P: m x 4 x 3) measured against the face normal."""
    nrm = np.asarray(normal)
    res = []
    for i in range(4):
        a = P[:, (i + 1) % 4] - P[:, i]
        b = P[:, (i + 3) % 4] - P[:, i]
        res.append(np.cross(a, b) @ nrm)
    return np.stack(res, axis=1)


def tri_areas(P, normal=(0.0, 0.0, 1.0)):
    return (np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]) @ np.asarray(normal))[:, None]


# Corner i of a hexahedron (gmsh = VTK ordering for the 8 vertices) with its three edge neighbours
# ordered so that the triple product is positive for a valid element.
HEX_CORNERS = [(0, 1, 3, 4), (1, 2, 0, 5), (2, 3, 1, 6), (3, 0, 2, 7),
               (4, 7, 5, 0), (5, 4, 6, 1), (6, 5, 7, 2), (7, 6, 4, 3)]


def hex_corner_jacobians(P):
    """Corner Jacobian determinants of linear hexes (P: m x 8 x 3); a hex is valid iff all > 0."""
    res = []
    for c, a, b, d in HEX_CORNERS:
        e1 = P[:, a] - P[:, c]
        e2 = P[:, b] - P[:, c]
        e3 = P[:, d] - P[:, c]
        res.append(np.einsum("ij,ij->i", np.cross(e1, e2), e3))
    return np.stack(res, axis=1)


def tet_volumes(P):
    return np.einsum("ij,ij->i", np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]),
                     P[:, 3] - P[:, 0])[:, None]


def count_inverted(dim, normal=(0.0, 0.0, 1.0)):
    """Number of inverted linear(-vertex) elements of dimension dim in the current model, judged
    on the element's corner vertices (quads/hexes: all corner Jacobians must be > 0)."""
    nodes = nodes_dict()
    total = 0
    inverted = 0
    for etype, conn, _ in elements_of_dim(dim):
        name = gmsh.model.mesh.getElementProperties(etype)[0]
        if dim == 2 and name.startswith("Quadrilateral"):
            J = quad_corner_areas(coords_array(conn[:, :4], nodes), normal)
        elif dim == 2 and name.startswith("Triangle"):
            J = tri_areas(coords_array(conn[:, :3], nodes), normal)
        elif dim == 3 and name.startswith("Hexahedron"):
            J = hex_corner_jacobians(coords_array(conn[:, :8], nodes))
        elif dim == 3 and name.startswith("Tetrahedron"):
            J = tet_volumes(coords_array(conn[:, :4], nodes))
        else:
            raise CheckFailed("count_inverted: unsupported element %s" % name)
        total += len(conn)
        inverted += int(np.count_nonzero(J.min(axis=1) <= 0.0))
    return total, inverted


def verify_mesh_file(step_path, msh_path, dim, normal=(0.0, 0.0, 1.0), expect_inverted=None):
    """Re-reads the written files the way a consumer does (CAD from the STEP, mesh merged onto
    it by entity tag) and re-runs the checks. Returns (cells, inverted, node counts)."""
    reopen_step(step_path)
    gmsh.merge(msh_path)
    counts = check_classification()
    total, inverted = count_inverted(dim, normal)
    print("  %s: %d nodes, %d cells of dim %d, %d inverted" %
          (os.path.basename(msh_path), sum(counts), total, dim, inverted))
    if expect_inverted is not None and not expect_inverted(inverted, total):
        raise CheckFailed("%s: unexpected inverted count %d of %d" % (msh_path, inverted, total))
    return total, inverted, counts


def data_path(name):
    return os.path.join(DATA_DIR, name)


def fail(msg):
    print("ERROR: " + msg, file=sys.stderr)
    sys.exit(1)
