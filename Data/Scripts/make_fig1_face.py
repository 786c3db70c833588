"""fig1_face: the planar face of the paper's Fig. 1 analogue.

A face in the plane z = 0 bounded by four spline edges; the bottom edge has an overhanging bump.
Each edge is split into N intervals of equal length (gmsh's transfinite curve mesh already is
uniform in arc length; equalize_arc_length enforces it explicitly so the data do not depend on
that) and the face gets a transfinite (structured) mesh. The equal-length
boundary discretisation of the curved edges folds the transfinite interpolation: the quad mesh
has inverted quads, which a smoother with fixed boundary nodes cannot repair (the point of Fig. 1).

Writes Data/fig1_face.step, fig1_face.msh (quads) and fig1_face_tri.msh (the same transfinite
grid with triangles). Deterministic. Usage: /usr/bin/python3 Data/Scripts/make_fig1_face.py [N]
"""
import sys

import gmsh
import numpy as np

import hcs_mesh_common as C

BOTTOM = [(0.35, 0.02), (0.6, 0.2), (0.45, 0.4), (0.6, 0.55), (0.8, 0.3)]
RIGHT = [(1.05, 0.5)]
TOP = [(0.5, 1.05)]
LEFT = [(-0.05, 0.5)]


def build_geometry():
    o = gmsh.model.occ
    corners = [o.addPoint(x, y, 0) for x, y in [(0, 0), (1, 0), (1, 1), (0, 1)]]

    def spline(a, b, pts):
        # The through-points are only construction aids: remove them, or they would stay in the
        # STEP file as free vertices.
        through = [o.addPoint(x, y, 0) for x, y in pts]
        c = o.addSpline([a] + through + [b])
        o.remove([(0, p) for p in through])
        return c

    curves = [spline(corners[0], corners[1], BOTTOM), spline(corners[1], corners[2], RIGHT),
              spline(corners[2], corners[3], TOP), spline(corners[3], corners[0], LEFT)]
    o.addPlaneSurface([o.addCurveLoop(curves)])
    o.synchronize()


def mesh(n, recombine):
    for _, c in gmsh.model.getEntities(1):
        gmsh.model.mesh.setTransfiniteCurve(c, n + 1)
    s = gmsh.model.getEntities(2)[0][1]
    gmsh.model.mesh.setTransfiniteSurface(s)
    if recombine:
        gmsh.model.mesh.setRecombine(2, s)
    gmsh.model.mesh.generate(1)
    equalize_arc_length()
    gmsh.model.mesh.generate(2)


def equalize_arc_length():
    """Puts the curve nodes at equal arc-length positions (recomputing xyz from t), so the
    intervals have the same length whatever the curve's parametrisation speed."""
    for _, c in gmsh.model.getEntities(1):
        tags, _, par = gmsh.model.mesh.getNodes(1, c, includeBoundary=False)
        t0, t1 = [b[0] for b in gmsh.model.getParametrizationBounds(1, c)]
        ts = np.linspace(t0, t1, 4001)
        pts = np.array(gmsh.model.getValue(1, c, list(ts))).reshape(-1, 3)
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
        order = np.argsort(par)
        k = len(tags)
        target = np.interp(np.arange(1, k + 1) / (k + 1) * s[-1], s, ts)
        newpar = np.empty(k)
        newpar[order] = target
        xyz = gmsh.model.getValue(1, c, list(newpar))
        for i, t in enumerate(tags):
            gmsh.model.mesh.setNode(t, xyz[3 * i:3 * i + 3], [newpar[i]])


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 12
    C.init()
    step = C.data_path("fig1_face.step")
    gmsh.model.add("fig1_face")
    build_geometry()
    C.write_step(step)

    results = {}
    for name, recombine in [("fig1_face.msh", True), ("fig1_face_tri.msh", False)]:
        C.reopen_step(step)
        C.set_msh_options()
        mesh(n, recombine)
        s = gmsh.model.getEntities(2)[0][1]
        normal = gmsh.model.getNormal(s, [0.5, 0.5])
        print("  face normal", normal)
        C.check_classification()
        path = C.data_path(name)
        gmsh.write(path)
        results[name] = C.verify_mesh_file(step, path, 2, normal=normal,
                                           expect_inverted=lambda i, m: 0 < i < m)
    gmsh.finalize()


if __name__ == "__main__":
    main()
