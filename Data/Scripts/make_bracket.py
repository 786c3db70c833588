"""bracket: an L-shaped mounting bracket with bolt holes and a gusset, tetrahedral mesh, and a copy
with its interior nodes tangled (for benchmarks; written to Data/generated/, never committed).

Geometry (OCC kernel): a base plate and an upright plate joined along one edge, a triangular
gusset between them, two bolt holes through the base and one through the upright, the outer
corner rounded. Mesh: gmsh tetrahedra of maximum size --size (about 47k tets at the default).

Writes OUTDIR/bracket.step, OUTDIR/bracket.msh (valid) and OUTDIR/bracket_tangled.msh: the same
nodes and tags with every interior (volume) node moved by a random vector of length up to
--amplitude mesh sizes, so many tets are inverted while the boundary stays on the CAD model.
Deterministic (seeded). Usage:
  /usr/bin/python3 Data/Scripts/make_bracket.py [--size H] [--amplitude A] [--output-dir DIR]
"""
import argparse
import math
import os

import gmsh
import numpy as np

import hcs_mesh_common as C

SEED = 20240612
BASE = (1.2, 0.7, 0.12)      # length (x), depth (y), thickness (z)
UPRIGHT = (0.12, 0.7, 0.8)   # thickness (x), depth (y), height (z)
HOLE_RADIUS = 0.09


def build_geometry():
    o = gmsh.model.occ
    base = o.addBox(0, 0, 0, *BASE)
    upright = o.addBox(0, 0, 0, *UPRIGHT)
    # Gusset: a triangular prism in the middle of the depth, from the upright to the base.
    t = 0.08
    y0 = BASE[1] / 2 - t / 2
    p = [o.addPoint(UPRIGHT[0], y0, BASE[2]), o.addPoint(0.75, y0, BASE[2]),
         o.addPoint(UPRIGHT[0], y0, 0.6)]
    lines = [o.addLine(p[0], p[1]), o.addLine(p[1], p[2]), o.addLine(p[2], p[0])]
    face = o.addPlaneSurface([o.addCurveLoop(lines)])
    gusset = [d for d in o.extrude([(2, face)], 0, t, 0) if d[0] == 3]
    body, _ = o.fuse([(3, base)], [(3, upright)] + gusset)
    holes = [o.addCylinder(x, y, -0.1, 0, 0, BASE[2] + 0.2, HOLE_RADIUS)
             for x, y in ((0.85, 0.17), (0.85, 0.53))]
    holes.append(o.addCylinder(-0.1, 0.35, 0.55, UPRIGHT[0] + 0.2, 0, 0, HOLE_RADIUS))
    body, _ = o.cut(body, [(3, h) for h in holes])
    o.synchronize()
    # Round the outer heel edge (the one along y at x = 0, z = 0).
    heel = [tag for dim, tag in gmsh.model.getEntities(1)
            if _is_heel(gmsh.model.getBoundingBox(dim, tag))]
    if heel:
        o.fillet([b[1] for b in body], heel, [0.06])
        o.synchronize()
    if len(gmsh.model.getEntities(3)) != 1:
        raise C.CheckFailed("bracket is not a single solid")


def _is_heel(box):
    xmin, ymin, zmin, xmax, ymax, zmax = box
    return (abs(xmin) < 1e-7 and abs(xmax) < 1e-7 and abs(zmin) < 1e-7 and abs(zmax) < 1e-7 and
            ymax - ymin > 0.5 * BASE[1])


def tangle_interior(amplitude, size, rng):
    """Moves every volume node by a random vector of length <= amplitude * size."""
    moved = 0
    for _, tag in gmsh.model.getEntities(3):
        tags, xyz, _ = gmsh.model.mesh.getNodes(3, tag, includeBoundary=False)
        xyz = np.array(xyz).reshape(-1, 3)
        direction = rng.normal(size=xyz.shape)
        direction /= np.linalg.norm(direction, axis=1)[:, None]
        length = amplitude * size * rng.uniform(size=(len(tags), 1)) ** (1 / 3)
        xyz += direction * length
        for t, p in zip(tags, xyz):
            gmsh.model.mesh.setNode(int(t), list(p), [])
        moved += len(tags)
    return moved


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=float, default=0.026, help="maximum element size")
    ap.add_argument("--amplitude", type=float, default=0.9,
                    help="largest random move of an interior node, in units of --size")
    ap.add_argument("--output-dir", default=C.data_path("generated"))
    args = ap.parse_args()
    os.makedirs(args.output_dir, exist_ok=True)
    step = os.path.join(args.output_dir, "bracket.step")
    msh = os.path.join(args.output_dir, "bracket.msh")
    tangled = os.path.join(args.output_dir, "bracket_tangled.msh")

    C.init()
    gmsh.model.add("bracket")
    build_geometry()
    C.write_step(step)
    C.reopen_step(step)
    C.set_msh_options(binary=True)
    gmsh.option.setNumber("Mesh.MeshSizeMax", args.size)
    gmsh.option.setNumber("Mesh.MeshSizeMin", args.size / 3)
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    gmsh.option.setNumber("Mesh.Algorithm3D", 1)
    gmsh.option.setNumber("Mesh.Optimize", 1)
    gmsh.model.mesh.generate(3)
    C.check_classification()
    gmsh.write(msh)
    moved = tangle_interior(args.amplitude, args.size, np.random.default_rng(SEED))
    print("  moved %d interior nodes by up to %.2f sizes" % (moved, args.amplitude))
    gmsh.write(tangled)
    C.verify_mesh_file(step, msh, 3, expect_inverted=lambda i, n: i == 0)
    C.verify_mesh_file(step, tangled, 3, expect_inverted=lambda i, n: i > 0)
    gmsh.finalize()


if __name__ == "__main__":
    main()
