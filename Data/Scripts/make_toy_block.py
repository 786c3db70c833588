"""toy_block: a block with a curved top face, meshed with 13 x 4 x 2 transfinite hexahedra.

The block is the extrusion (along y) of a profile in the xz plane whose top edge is a spline
with an overhanging bump. Every edge is split into intervals of equal length (as the paper's
Fig. 4(b): "the edge nodes are equi-distributed along the geometry edges"), and the transfinite
interpolation of the curved top folds some hexahedra (the paper's Table 2 mesh has 104 hexes,
12 inverted).

Writes toy_block.step, toy_block.msh (linear: 104 hexes, 12 inverted), toy_block_p4.msh (the
same mesh raised to degree 4 by gmsh: 125-node Lagrange hexes, high-order nodes on the CAD;
tangled where the linear mesh is), and toy_arch.step / toy_arch.msh / toy_arch_p4.msh: the same
block and mesh sizes with a gentle arch as top edge, which gives no inverted hex, so degree-4
code can be tested on a valid curved mesh. Deterministic. Usage:
  /usr/bin/python3 Data/Scripts/make_toy_block.py
"""
import gmsh
import numpy as np

import hcs_mesh_common as C
from make_fig1_face import equalize_arc_length

LENGTH, DEPTH, HEIGHT = 2.0, 1.0, 0.6
NX, NY, NZ = 13, 4, 2
# Interior points (x, z) of the top spline, from x = LENGTH back to x = 0: an overhanging bump
# (toy_block) and a gentle arch (toy_arch).
TOP_BUMP = [(1.6, 0.65), (1.0, 0.8), (1.2, 1.1), (0.75, 1.2), (0.5, 0.8), (0.2, 0.65)]
TOP_ARCH = [(1.5, 0.8), (1.0, 0.9), (0.5, 0.8)]


def build_geometry(top_points):
    o = gmsh.model.occ
    p = [o.addPoint(x, 0, z) for x, z in [(0, 0), (LENGTH, 0), (LENGTH, HEIGHT), (0, HEIGHT)]]
    through = [o.addPoint(x, 0, z) for x, z in top_points]
    top = o.addSpline([p[2]] + through + [p[3]])
    o.remove([(0, t) for t in through])
    curves = [o.addLine(p[0], p[1]), o.addLine(p[1], p[2]), top, o.addLine(p[3], p[0])]
    face = o.addPlaneSurface([o.addCurveLoop(curves)])
    o.extrude([(2, face)], 0, DEPTH, 0)
    o.synchronize()


def intervals(c):
    """Number of intervals of curve c from its direction: x-like curves NX, y NY, z-like NZ."""
    lo, hi = gmsh.model.getParametrizationBounds(1, c)
    a = np.array(gmsh.model.getValue(1, c, [lo[0]]))
    b = np.array(gmsh.model.getValue(1, c, [hi[0]]))
    d = np.abs(b - a)
    return [NX, NY, NZ][int(np.argmax(d))]


def mesh():
    gmsh.model.mesh.setTransfiniteAutomatic(recombine=True)
    for _, c in gmsh.model.getEntities(1):
        gmsh.model.mesh.setTransfiniteCurve(c, intervals(c) + 1)
    gmsh.model.mesh.generate(1)
    equalize_arc_length()
    gmsh.model.mesh.generate(3)


def report_node_jacobians(name):
    """Smallest Jacobian determinant of the degree-4 hexes over all their nodes (gmsh's own
    evaluation); printed for the README, and it must be > 0 for the valid toy_arch."""
    worst_valid = None
    for etype, conn, _ in C.elements_of_dim(3):
        local = gmsh.model.mesh.getElementProperties(etype)[4]
        _, dets, _ = gmsh.model.mesh.getJacobians(etype, local)
        dets = np.array(dets).reshape(len(conn), -1)
        bad = int(np.count_nonzero(dets.min(axis=1) <= 0))
        worst_valid = dets.min()
        print("  %s: min nodal Jacobian %.4g, %d hexes with a non-positive nodal Jacobian" %
              (name, worst_valid, bad))
        if name.startswith("toy_arch") and bad:
            raise C.CheckFailed("toy_arch_p4 has invalid hexes")


def main():
    C.init()
    for name, top, expect in [("toy_block", TOP_BUMP, lambda i, n: 0 < i < n),
                              ("toy_arch", TOP_ARCH, lambda i, n: i == 0)]:
        step = C.data_path(name + ".step")
        gmsh.clear()
        gmsh.model.add(name)
        build_geometry(top)
        C.write_step(step)

        C.reopen_step(step)
        C.set_msh_options()
        mesh()
        C.check_classification()
        linear = C.data_path(name + ".msh")
        gmsh.write(linear)
        # Complete 125-node hexes: VTK's Lagrange hexahedron has the same node set.
        gmsh.option.setNumber("Mesh.SecondOrderIncomplete", 0)
        gmsh.model.mesh.setOrder(4)
        C.check_classification()
        high = C.data_path(name + "_p4.msh")
        gmsh.write(high)
        C.verify_mesh_file(step, linear, 3, expect_inverted=expect)
        C.verify_mesh_file(step, high, 3)
        report_node_jacobians(name + "_p4")
    gmsh.finalize()


if __name__ == "__main__":
    main()
