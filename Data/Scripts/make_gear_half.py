"""gear_half: half of a 16-tooth spur gear with a hub hole, meshed with extruded hexahedra.

Geometry (OCC kernel): the planar half-gear face (teeth with spline flanks and circular tip and
root arcs, cut along the x axis, with a semicircular hub hole) extruded through the thickness H.

Mesh: the re-opened STEP model's bottom face (z = 0) gets an unstructured all-quad mesh; the
script then builds the hexahedra itself by copying that 2D mesh to LAYERS+1 levels in z (gmsh's
extrusion constraints do not survive the STEP round trip). Each copied node is classified on the
entity it lies on: bottom/top face copies of face nodes, side faces for the layer copies of
bottom-curve nodes, vertical edges for copies of bottom vertices, the volume for the rest; its
parametric coordinates come from gmsh.model.getParametrization and are verified by evaluation.

Writes gear_half.step, gear_half.msh (valid hexes) and gear_half_randomized.msh (same node
tags, every non-vertex node moved at random on its entity so most hexes are inverted, like the
paper's Table 1). Deterministic (seeded). Usage:
  /usr/bin/python3 Data/Scripts/make_gear_half.py [--size H] [--layers L] [--amplitude A]
"""
import argparse
import math

import gmsh
import numpy as np

import hcs_mesh_common as C

TEETH = 16
R_ROOT = 0.9
R_TIP = 1.1
R_HUB = 0.3
THICKNESS = 0.25
SEED = 20240611


def tooth_flank(o, theta_c, side, a_root, a_tip, npts=5):
    """Points of one flank from root to tip; side = -1 (leading) or +1 (trailing) flank. The
    angular half-width shrinks faster near the tip, giving a convex, involute-like flank."""
    pts = []
    for i in range(npts):
        s = i / (npts - 1)
        r = R_ROOT + (R_TIP - R_ROOT) * s
        a = a_root - (a_root - a_tip) * s ** 1.6
        th = theta_c + side * a
        pts.append((r * math.cos(th), r * math.sin(th)))
    return pts


def build_geometry():
    o = gmsh.model.occ
    pitch = 2 * math.pi / TEETH
    a_root, a_tip = 0.27 * pitch, 0.13 * pitch

    def pt(x, y):
        return o.addPoint(x, y, 0)

    def spline(a, b, inner):
        through = [pt(x, y) for x, y in inner]
        c = o.addSpline([a] + through + [b])
        o.remove([(0, p) for p in through])  # construction points only
        return c

    center = pt(0, 0)
    curves = []
    start = pt(R_HUB, 0)
    prev = pt(R_ROOT, 0)
    curves.append(o.addLine(start, prev))
    for k in range(TEETH // 2):
        theta = (k + 0.5) * pitch
        lead = tooth_flank(o, theta, -1, a_root, a_tip)
        trail = list(reversed(tooth_flank(o, theta, +1, a_root, a_tip)))
        p_root0, p_tip0 = pt(*lead[0]), pt(*lead[-1])
        p_tip1, p_root1 = pt(*trail[0]), pt(*trail[-1])
        curves.append(o.addCircleArc(prev, center, p_root0))
        curves.append(spline(p_root0, p_tip0, lead[1:-1]))
        curves.append(o.addCircleArc(p_tip0, center, p_tip1))
        curves.append(spline(p_tip1, p_root1, trail[1:-1]))
        prev = p_root1
    end_root = pt(-R_ROOT, 0)
    curves.append(o.addCircleArc(prev, center, end_root))
    end_hub = pt(-R_HUB, 0)
    curves.append(o.addLine(end_root, end_hub))
    top_hub = pt(0, R_HUB)
    curves.append(o.addCircleArc(end_hub, center, top_hub))
    curves.append(o.addCircleArc(top_hub, center, start))
    face = o.addPlaneSurface([o.addCurveLoop(curves)])
    o.remove([(0, center)])
    o.extrude([(2, face)], 0, 0, THICKNESS)
    o.synchronize()


def z_range(dim, tag):
    """z extent of an entity from sampled points (OCC bounding boxes are padded)."""
    if dim == 0:
        z = gmsh.model.getValue(0, tag, [])[2]
        return z, z
    lo, hi = gmsh.model.getParametrizationBounds(dim, tag)
    if dim == 1:
        par = list(np.linspace(lo[0], hi[0], 7))
    else:
        g = np.linspace(0, 1, 5)
        par = [lo[i] + (hi[i] - lo[i]) * w for a in g for b in g for i, w in ((0, a), (1, b))]
    z = np.array(gmsh.model.getValue(dim, tag, par)).reshape(-1, 3)[:, 2]
    return z.min(), z.max()


def find_faces():
    eps = 1e-7
    bottom = top = None
    for _, s in gmsh.model.getEntities(2):
        z0, z1 = z_range(2, s)
        if z1 < eps:
            bottom = s
        elif z0 > THICKNESS - eps:
            top = s
    if bottom is None or top is None:
        raise C.CheckFailed("bottom/top face not found")
    return bottom, top


def entity_maps(bottom, top):
    """Maps bottom curves to (side face, top curve) and bottom vertices to (vertical edge, top
    vertex), using the model's adjacencies and z extents."""
    eps = 1e-7
    curve_map, vertex_map = {}, {}
    bottom_curves = [abs(c) for c in gmsh.model.getAdjacencies(2, bottom)[1]]
    vertical = [c for _, c in gmsh.model.getEntities(1)
                if abs(z_range(1, c)[0]) < eps and abs(z_range(1, c)[1] - THICKNESS) < eps]
    for c in bottom_curves:
        faces = [s for s in gmsh.model.getAdjacencies(1, c)[0] if s != bottom]
        if len(faces) != 1:
            raise C.CheckFailed("curve %d: %d side faces" % (c, len(faces)))
        side = faces[0]
        tops = [abs(x) for x in gmsh.model.getAdjacencies(2, side)[1]
                if z_range(1, abs(x))[0] > THICKNESS - eps]
        if len(tops) != 1:
            raise C.CheckFailed("side face %d: %d top curves" % (side, len(tops)))
        curve_map[c] = (side, tops[0])
    for v in set(abs(x) for c in bottom_curves for x in gmsh.model.getAdjacencies(1, c)[1]):
        ups = [c for c in gmsh.model.getAdjacencies(0, v)[0] if c in vertical]
        if len(ups) != 1:
            raise C.CheckFailed("vertex %d: %d vertical edges" % (v, len(ups)))
        ends = [abs(x) for x in gmsh.model.getAdjacencies(1, ups[0])[1] if abs(x) != v]
        vertex_map[v] = (ups[0], ends[0])
    return curve_map, vertex_map


def parametrize(dim, tag, xyz, size):
    """Parametric coordinates of points on an entity, checked by evaluation; returns (par, xyz
    evaluated from par) so the stored node is exactly the CAD point of its parameters."""
    par = np.array(gmsh.model.getParametrization(dim, tag, list(xyz.ravel())))
    ev = np.array(gmsh.model.getValue(dim, tag, list(par))).reshape(-1, 3)
    err = np.linalg.norm(ev - xyz, axis=1).max() / size
    if err > 1e-9:
        raise C.CheckFailed("entity (%d,%d): parametrisation error %.3g" % (dim, tag, err))
    return par, ev


def build_hex_mesh(layers):
    """Returns nodes {(dim, tag): (node tags, xyz (n x 3), par)} and the hex connectivity."""
    size = C.model_size()
    bottom, top = find_faces()
    curve_map, vertex_map = entity_maps(bottom, top)
    volume = gmsh.model.getEntities(3)[0][1]

    # 2D mesh of the bottom face (with its boundary nodes), all quads.
    types, _, enodes = gmsh.model.mesh.getElements(2, bottom)
    if list(types) != [3]:
        raise C.CheckFailed("bottom face mesh is not all-quad: element types %s" % list(types))
    quads = np.array(enodes[0], dtype=np.int64).reshape(-1, 4)
    base = {}  # bottom node tag -> (dim, tag, xyz)
    for dim in (0, 1, 2):
        ents = [bottom] if dim == 2 else (
            list(curve_map) if dim == 1 else list(vertex_map))
        for e in ents:
            tags, xyz, _ = gmsh.model.mesh.getNodes(dim, e, includeBoundary=False)
            xyz = np.array(xyz).reshape(-1, 3)
            for t, p in zip(tags, xyz):
                base[int(t)] = (dim, e, p)
    used = set(int(t) for t in quads.ravel())
    if used != set(base):
        raise C.CheckFailed("bottom face nodes and quad nodes differ")

    # Orient the quads counter-clockwise seen from +z, so that (bottom quad, top quad) is a
    # positive hexahedron in VTK/gmsh ordering.
    P = np.array([[base[int(n)][2] for n in q] for q in quads])
    area = C.quad_corner_areas(P)
    flip = area.min(axis=1) < 0
    if np.any(area[~flip].min(axis=1) <= 0) or np.any(area[flip].max(axis=1) >= 0):
        raise C.CheckFailed("bottom quad mesh has inverted quads")
    quads[flip] = quads[flip][:, ::-1]

    order = sorted(base)
    index = {t: i for i, t in enumerate(order)}
    nb = len(order)
    dz = THICKNESS / layers
    groups = {}  # (dim, tag) -> [node tags], [xyz]

    def target(dim, e, k):
        if k == 0:
            return dim, e
        if dim == 2:
            return (2, top) if k == layers else (3, volume)
        if dim == 1:
            side, topc = curve_map[e]
            return (1, topc) if k == layers else (2, side)
        edge, topv = vertex_map[e]
        return (0, topv) if k == layers else (1, edge)

    for k in range(layers + 1):
        for t in order:
            dim, e, p = base[t]
            tag = k * nb + index[t] + 1
            q = p.copy()
            q[2] = 0.0 if k == 0 else (THICKNESS if k == layers else k * dz)
            groups.setdefault(target(dim, e, k), ([], []))
            groups[target(dim, e, k)][0].append(tag)
            groups[target(dim, e, k)][1].append(q)

    nodes = {}
    for (dim, e), (tags, xyz) in groups.items():
        xyz = np.array(xyz)
        if dim in (1, 2):
            par, xyz = parametrize(dim, e, xyz, size)
        else:
            if dim == 0:
                v = np.array(gmsh.model.getValue(0, e, []))
                if np.linalg.norm(xyz - v, axis=1).max() / size > 1e-9:
                    raise C.CheckFailed("vertex %d copy is off the vertex" % e)
                xyz = np.tile(v, (len(tags), 1))
            par = np.zeros(0)
        nodes[(dim, e)] = (np.array(tags, dtype=np.int64), xyz, par)

    hexes = []
    for k in range(layers):
        lo = np.vectorize(lambda t: k * nb + index[int(t)] + 1)(quads)
        hexes.append(np.hstack([lo, lo + nb]))
    return nodes, np.vstack(hexes), volume


def write_mesh(nodes, hexes, volume, path):
    gmsh.model.mesh.clear()
    for dim in range(4):
        for (d, e), (tags, xyz, par) in sorted(nodes.items()):
            if d == dim:
                gmsh.model.mesh.addNodes(d, e, list(tags), list(xyz.ravel()), list(par))
    etags = list(range(1, len(hexes) + 1))
    gmsh.model.mesh.addElementsByType(volume, 5, etags, list(hexes.ravel()))
    gmsh.write(path)


def randomize(nodes, amplitude, h, rng):
    """Every node except the vertex ones moves: curve nodes along the curve (t), surface nodes
    in (u, v) staying inside their face, interior nodes in xyz; the step length is about
    amplitude * h in space. Boundary node positions are recomputed from the new parameters."""
    out = {}
    for (dim, e), (tags, xyz, par) in sorted(nodes.items()):
        n = len(tags)
        if dim == 0:
            out[(dim, e)] = (tags, xyz, par)
            continue
        if dim == 3:
            step = rng.normal(size=(n, 3))
            step *= (amplitude * h * rng.uniform(size=(n, 1)) ** (1 / 3)
                     / np.linalg.norm(step, axis=1, keepdims=True))
            out[(dim, e)] = (tags, xyz + step, par)
            continue
        lo, hi = [np.array(b) for b in gmsh.model.getParametrizationBounds(dim, e)]
        par = par.reshape(n, dim).copy()
        for i in range(n):
            d = np.array(gmsh.model.getDerivative(dim, e, list(par[i]))).reshape(dim, 3)
            speed = np.linalg.norm(d, axis=1)
            for attempt in range(20):
                shrink = 0.5 ** attempt
                cand = par[i] + rng.uniform(-1, 1, size=dim) * amplitude * h * shrink / speed
                cand = np.clip(cand, lo, hi)
                if dim == 1 or gmsh.model.isInside(dim, e, list(cand)):
                    par[i] = cand
                    break
        newxyz = np.array(gmsh.model.getValue(dim, e, list(par.ravel()))).reshape(-1, 3)
        out[(dim, e)] = (tags, newxyz, par.ravel())
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=float, default=0.037, help="target quad size on the bottom face")
    ap.add_argument("--layers", type=int, default=9)
    ap.add_argument("--amplitude", type=float, default=0.75,
                    help="random step length of the randomized mesh, in units of --size")
    args = ap.parse_args()

    C.init()
    step = C.data_path("gear_half.step")
    gmsh.model.add("gear_half")
    build_geometry()
    C.write_step(step)

    C.reopen_step(step)
    C.set_msh_options()
    gmsh.option.setNumber("Mesh.MeshSizeMin", args.size)
    gmsh.option.setNumber("Mesh.MeshSizeMax", args.size)
    # Frontal-Delaunay for quads (8) crashes in the Debian gmsh 4.8; Frontal-Delaunay + blossom
    # recombination gives all quads here (checked in build_hex_mesh).
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    gmsh.option.setNumber("Mesh.RecombineAll", 1)
    gmsh.option.setNumber("Mesh.RecombinationAlgorithm", 1)
    gmsh.option.setNumber("Mesh.Smoothing", 10)
    bottom, _ = find_faces()
    gmsh.model.mesh.generate(2)
    nodes, hexes, volume = build_hex_mesh(args.layers)
    print("  %d hexes, %d nodes" % (len(hexes), sum(len(v[0]) for v in nodes.values())))

    msh = C.data_path("gear_half.msh")
    write_mesh(nodes, hexes, volume, msh)
    rng = np.random.default_rng(SEED)
    rnodes = randomize(nodes, args.amplitude, args.size, rng)
    rmsh = C.data_path("gear_half_randomized.msh")
    write_mesh(rnodes, hexes, volume, rmsh)

    C.verify_mesh_file(step, msh, 3, expect_inverted=lambda i, n: i == 0)
    C.verify_mesh_file(step, rmsh, 3, expect_inverted=lambda i, n: i > n // 2)
    gmsh.finalize()


if __name__ == "__main__":
    main()
