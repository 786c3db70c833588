"""Mesh families of the stress campaign (Testing/Stress/stress_campaign.py, results in
Documentation/stress-campaign.md): small valid meshes of hard geometries, which the campaign then
randomizes (Data/Scripts/hcs_randomize.py) and smooths.

  graded     graded_tet       box with a tiny spherical cavity, tet sizes 1e-4 .. 1 (ratio 1e4)
             graded_hex       transfinite hexes with a geometric progression, sizes 8e-5 .. 1.5
  layers     layer_hex        slab on a doubly curved B-spline wall, 8 hex layers growing 1.8x
             layer_prism      the same with prisms (triangulated wall)
  shells     shell_cyl_hex    quarter of a cylindrical shell, radius 1, thickness 0.02, 2 hex layers
             shell_sphere_tet spherical cap shell, thickness 0.03 (one tet layer)
  seams      cylinder_tet     full cylinder (periodic lateral face with a seam)
             torus_tet        torus (periodic in u and v, two seams)
  poles      sphere_tet       full sphere (two poles, seam)
             hemisphere_hex   hemisphere, hexes by subdividing tets (the pole inside the dome)
  bspline    bspline_slab_tet slab between two B-spline patches with a hole (trimmed B-spline faces)
  loft       loft_hex         the lofted block of issue 8: B-spline sides with an overhang, planes
                              trimmed by splines; 13 x 4 x 2 transfinite hexes (some inverted)
             loft_tet         the same solid with tets
  mixed      mixed            hexes | tets | prisms in three glued boxes (BREP: the STEP writer
                              unglues the shared faces)

Each case follows the recipe of hcs_mesh_common: the geometry is written as STEP (or BREP),
re-opened, meshed, written as MSH 4.1 with parametric coordinates, and every node's
classification is checked against the CAD (the script raises otherwise). The outputs are not
committed: the campaign generates them into its build folder. Deterministic. Usage:
  /usr/bin/python3 Data/Scripts/make_stress_meshes.py --output-dir DIR [--only NAME ...] [--list]
Writes DIR/<name>.step|.brep, DIR/<name>.msh and DIR/manifest.json.
"""
import argparse
import json
import math
import os
import sys

import gmsh
import numpy as np

import hcs_mesh_common as C

occ = gmsh.model.occ


# ---- meshing helpers --------------------------------------------------------------------------

def curve_axis(c):
    """Main direction (0 x, 1 y, 2 z) of curve c and the sign of its travel along it."""
    lo, hi = gmsh.model.getParametrizationBounds(1, c)
    a = np.array(gmsh.model.getValue(1, c, [lo[0]]))
    b = np.array(gmsh.model.getValue(1, c, [hi[0]]))
    axis = int(np.argmax(np.abs(b - a)))
    return axis, 1.0 if b[axis] > a[axis] else -1.0


def transfinite_curves(counts, progression=(1.0, 1.0, 1.0)):
    """Every curve transfinite with counts[axis] intervals, growing by progression[axis] along +axis."""
    for _, c in gmsh.model.getEntities(1):
        axis, sign = curve_axis(c)
        coef = progression[axis] if sign > 0 else 1.0 / progression[axis]
        gmsh.model.mesh.setTransfiniteCurve(c, counts[axis] + 1, "Progression", coef)


def transfinite_all(recombine=lambda face: True):
    for _, f in gmsh.model.getEntities(2):
        gmsh.model.mesh.setTransfiniteSurface(f)
        if recombine(f):
            gmsh.model.mesh.setRecombine(2, f)
    for _, v in gmsh.model.getEntities(3):
        gmsh.model.mesh.setTransfiniteVolume(v)


def uniform_size(h):
    gmsh.option.setNumber("Mesh.MeshSizeMin", h)
    gmsh.option.setNumber("Mesh.MeshSizeMax", h)


def flat_in(face, axis):
    """True when the face's bounding box is flat in `axis` (a face normal to that axis)."""
    box = gmsh.model.getBoundingBox(2, face)
    return box[axis + 3] - box[axis] < 1e-6


def bspline_patch(nx, ny, dx, dy, z0, amplitude):
    """A cubic B-spline patch over [0, (nx-1) dx] x [0, (ny-1) dy] with a doubly curved bump;
    the control points are removed (they would stay as free vertices)."""
    points = []
    for j in range(ny):
        for i in range(nx):
            z = z0 + amplitude * math.sin(1.3 * i) * math.cos(0.9 * j)
            points.append(occ.addPoint(i * dx, j * dy, z))
    patch = occ.addBSplineSurface(points, nx)
    occ.remove([(0, p) for p in points])
    return patch


# ---- the cases --------------------------------------------------------------------------------

def graded_tet_geometry():
    box = occ.addBox(-3, -3, -3, 6, 6, 6)
    occ.cut([(3, box)], [(3, occ.addSphere(0, 0, 0, 2e-4))])


def graded_tet_mesh():
    field = gmsh.model.mesh.field
    f = field.add("MathEval")
    field.setString(f, "F", "min(1e-4 + 0.7 * sqrt(x * x + y * y + z * z), 1.0)")
    field.setAsBackgroundMesh(f)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
    gmsh.model.mesh.generate(3)


def graded_hex_geometry():
    occ.addBox(0, 0, 0, 3, 1, 1)


def graded_hex_mesh():
    # 14 intervals growing 2.05x along x: first 8e-5 of the length 3, last 1.5 (ratio 1.1e4).
    transfinite_curves((14, 3, 3), progression=(2.05, 1.0, 1.0))
    transfinite_all()
    gmsh.model.mesh.generate(3)


def layer_geometry():
    patch = bspline_patch(5, 4, 0.5, 0.5, 0.0, 0.15)
    occ.extrude([(2, patch)], 0, 0, 0.3)


def layer_mesh(prisms):
    # 8 layers growing 1.8x away from the wall: first 1.1e-3 thick under 0.25 x 0.25 in plane.
    transfinite_curves((8, 6, 8), progression=(1.0, 1.0, 1.8))
    transfinite_all(lambda f: not prisms or not wall_or_top(f))
    gmsh.model.mesh.generate(3)


def wall_or_top(face):
    """The wall and the top of the slab (the faces that are not vertical sides)."""
    box = gmsh.model.getBoundingBox(2, face)
    return not (box[3] - box[0] < 1e-6 or box[4] - box[1] < 1e-6)


def shell_cyl_geometry():
    outer = occ.addCylinder(0, 0, 0, 0, 0, 1, 1.0, angle=math.pi / 2)
    inner = occ.addCylinder(0, 0, 0, 0, 0, 1, 0.98, angle=math.pi / 2)
    occ.cut([(3, outer)], [(3, inner)])


def shell_cyl_mesh():
    for _, c in gmsh.model.getEntities(1):
        box = gmsh.model.getBoundingBox(1, c)
        thick = max(box[3] - box[0], box[4] - box[1], box[5] - box[2]) < 0.05
        gmsh.model.mesh.setTransfiniteCurve(c, (2 if thick else 16) + 1)
    transfinite_all()
    gmsh.model.mesh.generate(3)


def shell_sphere_geometry():
    outer = occ.addSphere(0, 0, 0, 1.0)
    inner = occ.addSphere(0, 0, 0, 0.97)
    below = occ.addBox(-2, -2, -2, 4, 4, 2.4)
    occ.cut([(3, outer)], [(3, inner), (3, below)])


def sized_mesh(h):
    def mesh():
        uniform_size(h)
        gmsh.model.mesh.generate(3)
    return mesh


def hemisphere_geometry():
    sphere = occ.addSphere(0, 0, 0, 1.0)
    occ.cut([(3, sphere)], [(3, occ.addBox(-2, -2, -2, 4, 4, 2))])


def hemisphere_mesh():
    # A transfinite hemisphere would need corners; Frontal-Delaunay quads on every face, then the
    # volume recombined to hexes is not robust in gmsh 4.8. Subdivision of a tet mesh into hexes
    # (SubdivisionAlgorithm 2) gives an all-hex mesh whose pole lies inside the dome face.
    uniform_size(0.4)
    gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 2)
    gmsh.model.mesh.generate(3)


def bspline_slab_geometry():
    patch = bspline_patch(5, 4, 1.0, 1.0, 0.0, 0.4)
    out = occ.extrude([(2, patch)], 0, 0, -0.4)
    volume = [e for e in out if e[0] == 3]
    occ.cut(volume, [(3, occ.addCylinder(2.1, 1.4, -3, 0, 0, 6, 0.6))])


def loft_geometry():
    """A loft through three four-edge sections (a spline bottom, an overhanging spline top that
    changes from section to section): four B-spline side faces and two planes trimmed by
    splines, the lofted block of issue 8. Only the solid and its boundary are kept."""
    wires = []
    for j in range(3):
        y, s = 0.5 * j, (1.15 if j == 1 else 1.0)
        p0, p1 = occ.addPoint(0, y, 0), occ.addPoint(2 * s, y, 0)
        p2, p3 = occ.addPoint(2 * s, y, 0.6), occ.addPoint(0, y, 0.6)
        top = [p2] + [occ.addPoint(x * s, y, z + 0.1 * j) for x, z in
                      ((1.6, 0.65), (1.0, 0.8), (1.2, 1.1), (0.75, 1.2), (0.5, 0.8), (0.2, 0.65))]
        middle = occ.addPoint(s, y, -0.1 - 0.05 * j)
        wires.append(occ.addWire([occ.addSpline([p0, middle, p1]), occ.addLine(p1, p2),
                                  occ.addSpline(top + [p3]), occ.addLine(p3, p0)]))
    loft = occ.addThruSections(wires, makeSolid=True, makeRuled=False)
    occ.synchronize()
    keep, frontier = set(loft), [e for e in loft if e[0] == 3]
    while frontier:
        boundary = gmsh.model.getBoundary(frontier, combined=False, oriented=False)
        frontier = [(d, abs(t)) for d, t in boundary if (d, abs(t)) not in keep and d > 0]
        keep.update((d, abs(t)) for d, t in boundary)
    occ.remove([e for d in (2, 1, 0) for e in gmsh.model.getEntities(d) if e not in keep])


def loft_hex_mesh():
    # The block of issue 8: 13 x 4 x 2 transfinite hexes, some inverted under the overhang.
    transfinite_curves((13, 4, 2))
    transfinite_all()
    gmsh.model.mesh.generate(3)


def mixed_geometry():
    boxes = [occ.addBox(x, 0, 0, 1, 1, 1) for x in (0, 1, 2)]
    occ.fragment([(3, boxes[0])], [(3, boxes[1]), (3, boxes[2])])


def mixed_mesh():
    volumes = sorted((gmsh.model.getBoundingBox(3, v)[0], v) for _, v in gmsh.model.getEntities(3))
    hexes, _, prisms = [v for _, v in volumes]

    def faces(v):
        return [abs(t) for _, t in gmsh.model.getBoundary([(3, v)], oriented=False)]

    structured = faces(hexes) + faces(prisms)
    for c in {abs(t) for f in structured for _, t in gmsh.model.getBoundary([(2, f)], oriented=False)}:
        gmsh.model.mesh.setTransfiniteCurve(c, 6)
    for f in structured:
        gmsh.model.mesh.setTransfiniteSurface(f)
        # Prisms: the two faces normal to y are triangulated, every other face is quads.
        if f in faces(hexes) or not flat_in(f, 1):
            gmsh.model.mesh.setRecombine(2, f)
    gmsh.model.mesh.setTransfiniteVolume(hexes)
    gmsh.model.mesh.setTransfiniteVolume(prisms)
    gmsh.option.setNumber("Mesh.MeshSizeMax", 0.2)
    gmsh.model.mesh.generate(3)


CASES = [
    # name, family, geometry, mesh, CAD extension
    ("graded_tet", "graded", graded_tet_geometry, graded_tet_mesh, "step"),
    ("graded_hex", "graded", graded_hex_geometry, graded_hex_mesh, "step"),
    ("layer_hex", "layers", layer_geometry, lambda: layer_mesh(False), "step"),
    ("layer_prism", "layers", layer_geometry, lambda: layer_mesh(True), "step"),
    ("shell_cyl_hex", "shells", shell_cyl_geometry, shell_cyl_mesh, "step"),
    ("shell_sphere_tet", "shells", shell_sphere_geometry, sized_mesh(0.09), "step"),
    ("cylinder_tet", "seams", lambda: occ.addCylinder(0, 0, 0, 0, 0, 2, 1), sized_mesh(0.25),
     "step"),
    ("torus_tet", "seams", lambda: occ.addTorus(0, 0, 0, 2, 0.6), sized_mesh(0.3), "step"),
    ("sphere_tet", "poles", lambda: occ.addSphere(0, 0, 0, 1), sized_mesh(0.2), "step"),
    ("hemisphere_hex", "poles", hemisphere_geometry, hemisphere_mesh, "step"),
    ("bspline_slab_tet", "bspline", bspline_slab_geometry, sized_mesh(0.22), "step"),
    ("loft_hex", "loft", loft_geometry, loft_hex_mesh, "step"),
    ("loft_tet", "loft", loft_geometry, sized_mesh(0.12), "step"),
    ("mixed", "mixed", mixed_geometry, mixed_mesh, "brep"),
]


def cell_counts():
    counts = {}
    for dim in (3, 2):
        types, tags, _ = gmsh.model.mesh.getElements(dim)
        for t, x in zip(types, tags):
            counts[gmsh.model.mesh.getElementProperties(t)[0].split()[0].lower()] = len(x)
        if counts:
            return dim, counts
    return 0, counts


def make(name, family, geometry, mesh, ext, out_dir):
    cad = os.path.join(out_dir, name + "." + ext)
    msh = os.path.join(out_dir, name + ".msh")
    # A fresh gmsh per case: options (sizes, subdivision) and fields must not carry over.
    C.init()
    gmsh.model.add(name)
    geometry()
    occ.synchronize()
    gmsh.write(cad)
    C.reopen_step(cad)
    C.set_msh_options()
    mesh()
    counts = C.check_classification(verbose=False)
    gmsh.write(msh)
    dim, cells = cell_counts()
    # The file as a consumer reads it: CAD re-opened, mesh merged, every node checked again.
    C.reopen_step(cad)
    gmsh.merge(msh)
    C.check_classification(verbose=False)
    gmsh.finalize()
    print("  %-18s %-8s %s, nodes V/C/S/I %s" % (name, family, cells, counts))
    return {"name": name, "family": family, "cad": os.path.basename(cad),
            "msh": os.path.basename(msh), "dimension": dim, "cells": cells,
            "nodes": int(sum(counts))}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--output-dir", required=False)
    ap.add_argument("--only", nargs="*", help="case names (default: all)")
    ap.add_argument("--list", action="store_true", help="print the case names and families")
    args = ap.parse_args()
    if args.list:
        for name, family, *_ in CASES:
            print(name, family)
        return
    if not args.output_dir:
        ap.error("--output-dir is required")
    os.makedirs(args.output_dir, exist_ok=True)
    manifest = []
    for name, family, geometry, mesh, ext in CASES:
        if args.only and name not in args.only:
            continue
        manifest.append(make(name, family, geometry, mesh, ext, args.output_dir))
    with open(os.path.join(args.output_dir, "manifest.json"), "w") as out:
        json.dump(manifest, out, indent=1)


if __name__ == "__main__":
    sys.exit(main())
