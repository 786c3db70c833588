"""propeller: a cylindrical hub fused with three thin twisted blades; tetrahedral mesh.

Each blade is a thru-section (OCC loft) of thin ellipses placed at increasing radius, each
ellipse in the plane normal to the blade axis and rotated by a twist angle growing from root to
tip; the thin blades give the close surfaces that constrain tet quality (the paper's Fig. 3).

Writes propeller.step and propeller.msh (~100k tets). A larger mesh for benchmarks is written
elsewhere with --size/--output and is not committed, e.g. ~1M tets:
  /usr/bin/python3 Data/Scripts/make_propeller.py --size 0.0093 --output Data/generated/propeller_1M.msh
(Data/generated/ is git-ignored.) Deterministic. Usage:
  /usr/bin/python3 Data/Scripts/make_propeller.py [--size H] [--output PATH]
"""
import argparse
import math
import os

import gmsh

import hcs_mesh_common as C

HUB_RADIUS = 0.3
HUB_HEIGHT = 0.5
BLADES = 3
# (radius, chord, thickness, twist angle in degrees) of the blade sections, root to tip.
SECTIONS = [(0.2, 0.34, 0.06, 25.0), (0.5, 0.42, 0.05, 35.0), (0.8, 0.40, 0.04, 45.0),
            (1.05, 0.30, 0.03, 55.0), (1.2, 0.16, 0.02, 62.0)]


def blade(o, angle):
    wires = []
    for r, chord, thick, twist in SECTIONS:
        e = o.addEllipse(0, 0, 0, chord / 2, thick / 2)
        # Ellipse in the xy plane, major axis x: turn it into the plane x = const (normal along
        # the blade axis), twist it about that axis, move it out to radius r.
        o.rotate([(1, e)], 0, 0, 0, 0, 1, 0, math.pi / 2)
        o.rotate([(1, e)], 0, 0, 0, 1, 0, 0, math.radians(twist))
        o.translate([(1, e)], r, 0, 0)
        wires.append(o.addCurveLoop([e]))
    vol = o.addThruSections(wires, makeSolid=True, makeRuled=False)
    o.rotate(vol, 0, 0, 0, 0, 0, 1, angle)
    return vol


def build_geometry():
    o = gmsh.model.occ
    hub = o.addCylinder(0, 0, -HUB_HEIGHT / 2, 0, 0, HUB_HEIGHT, HUB_RADIUS)
    blades = []
    for b in range(BLADES):
        blades += [d for d in blade(o, 2 * math.pi * b / BLADES) if d[0] == 3]
    o.fuse([(3, hub)], blades)
    o.synchronize()
    if len(gmsh.model.getEntities(3)) != 1:
        raise C.CheckFailed("propeller is not a single solid")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=float, default=0.02, help="maximum element size")
    ap.add_argument("--output", default=None, help="mesh path (default Data/propeller.msh)")
    args = ap.parse_args()

    C.init()
    step = C.data_path("propeller.step")
    # With --output (e.g. the 1M-tet benchmark mesh) the committed STEP file is reused, not
    # rewritten: its header carries a time stamp, so rewriting would dirty the checkout.
    if args.output is None or not os.path.exists(step):
        gmsh.model.add("propeller")
        build_geometry()
        C.write_step(step)

    C.reopen_step(step)
    C.set_msh_options(binary=True)  # binary keeps the committed file small
    gmsh.option.setNumber("Mesh.MeshSizeMax", args.size)
    gmsh.option.setNumber("Mesh.MeshSizeMin", args.size / 3)
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    gmsh.option.setNumber("Mesh.Algorithm3D", 1)
    gmsh.option.setNumber("Mesh.Optimize", 1)
    gmsh.model.mesh.generate(3)
    C.check_classification()
    out = args.output or C.data_path("propeller.msh")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    gmsh.write(out)
    C.verify_mesh_file(step, out, 3, expect_inverted=lambda i, n: i == 0)
    gmsh.finalize()


if __name__ == "__main__":
    main()
