"""Randomized tangles of a classified mesh, for the stress campaign (Testing/Stress/).

Every node except the CAD-vertex ones moves on its own CAD entity, in parameter space, by up to
`amplitude` times its local element size h (the mean length of the mesh edges at the node):
  - curve nodes: t += U(-1, 1) * amplitude * h / |C'(t)|, kept in the edge's range (wrapped on a
    closed circle or ellipse; clamped 1e-9 of the range inside its ends, so that the 16 digits
    of the file cannot round it outside);
  - surface nodes: (u, v) moves in a random direction by a random length (uniform in a disk of
    radius amplitude * h in space, mapped by |S_u| and |S_v|), wrapped on periodic directions, and
    halved until gmsh says the point is inside the trimmed face (20 halvings at most, then the node
    stays);
  - interior nodes: a random vector uniform in the ball of radius amplitude * h (xyz is their
    parameter space; they may leave the solid, which is a tangle like any other).
Curve and surface positions are re-evaluated from the new parameters, so every node stays
exactly on its entity. High-order nodes move like the others. Deterministic for a seed.

  /usr/bin/python3 Data/Scripts/hcs_randomize.py CAD MSH --seeds S... --amplitudes A... \
      -o 'OUT_s{seed}_a{amplitude}.msh'
writes one file per (seed, amplitude) in one gmsh session; from Python,
randomize(cad, msh, [(seed, amplitude, out), ...]) does the same.
"""
import argparse
import math
import sys

import gmsh
import numpy as np

import hcs_mesh_common as C

PERIODIC_U = ("Cylinder", "Cone", "Sphere", "Torus", "Surface of Revolution")
# Clamped parameters stay this share of the range inside its ends (see Entity.into_range).
RANGE_INSET = 1e-9


def local_sizes(node_index, count):
    """Mean length of the primary (corner-to-corner) edges of the highest-dimensional elements
    at each node; nodes on no such edge get the mean edge length."""
    tags, coord, _ = gmsh.model.mesh.getNodes()
    xyz = np.zeros((count, 3))
    xyz[[node_index[int(t)] for t in tags]] = np.array(coord).reshape(-1, 3)
    total = np.zeros(count)
    seen = np.zeros(count)
    for dim in (3, 2):
        types = gmsh.model.mesh.getElementTypes(dim)
        if len(types) == 0:
            continue
        for t in types:
            pairs = np.array(gmsh.model.mesh.getElementEdgeNodes(t, -1, True)).reshape(-1, 2)
            a = np.array([node_index[int(n)] for n in pairs[:, 0]])
            b = np.array([node_index[int(n)] for n in pairs[:, 1]])
            length = np.linalg.norm(xyz[a] - xyz[b], axis=1)
            np.add.at(total, a, length)
            np.add.at(total, b, length)
            np.add.at(seen, a, 1)
            np.add.at(seen, b, 1)
        break
    mean = total[seen > 0].sum() / max(seen[seen > 0].sum(), 1)
    return np.where(seen > 0, total / np.maximum(seen, 1), mean)


def periodic_directions(dim, tag):
    """Per parametric direction: the period if the entity wraps in it, else 0."""
    lo, hi = gmsh.model.getParametrizationBounds(dim, tag)
    kind = gmsh.model.getType(dim, tag)
    periods = [0.0] * dim
    if dim == 1 and kind in ("Circle", "Ellipse"):
        a = np.array(gmsh.model.getValue(1, tag, [lo[0]]))
        b = np.array(gmsh.model.getValue(1, tag, [hi[0]]))
        if np.linalg.norm(a - b) < 1e-9 * max(1.0, np.linalg.norm(a)):
            periods[0] = hi[0] - lo[0]
    if dim == 2:
        if kind in PERIODIC_U and abs(hi[0] - lo[0] - 2 * math.pi) < 1e-9:
            periods[0] = 2 * math.pi
        if kind == "Torus" and abs(hi[1] - lo[1] - 2 * math.pi) < 1e-9:
            periods[1] = 2 * math.pi
    return np.array(lo), np.array(hi), np.array(periods)


class Entity:
    def __init__(self, dim, tag):
        self.dim, self.tag = dim, tag
        self.nodes, xyz, par = gmsh.model.mesh.getNodes(dim, tag, False, True)
        self.xyz = np.array(xyz).reshape(-1, 3)
        self.par = np.array(par).reshape(len(self.nodes), dim) if dim in (1, 2) else None
        if dim in (1, 2):
            self.lo, self.hi, self.period = periodic_directions(dim, tag)
            # |C'| or (|S_u|, |S_v|) at every node, once.
            d = np.array(gmsh.model.getDerivative(dim, tag, list(self.par.ravel())))
            self.speed = np.linalg.norm(d.reshape(len(self.nodes), dim, 3), axis=2)

    def into_range(self, q):
        for k in range(self.dim):
            if self.period[k] > 0:
                q[k] = self.lo[k] + (q[k] - self.lo[k]) % self.period[k]
            else:
                # Strictly inside, by more than the file's 16 digits can round: a node clamped
                # onto an end (-pi/2) would be written just outside it (-1.570796326794897).
                inset = RANGE_INSET * (self.hi[k] - self.lo[k])
                q[k] = min(self.hi[k] - inset, max(self.lo[k] + inset, q[k]))
        return q

    def moved(self, rng, amplitude, h):
        """New (xyz, parameters) of this entity's nodes."""
        n = len(self.nodes)
        if self.dim == 3:
            step = rng.normal(size=(n, 3))
            step *= (amplitude * h[:, None] * rng.uniform(size=(n, 1)) ** (1 / 3)
                     / np.linalg.norm(step, axis=1, keepdims=True))
            return self.xyz + step, None
        par = self.par.copy()
        span = self.hi - self.lo
        for i in range(n):
            if self.dim == 1:
                step = np.array([rng.uniform(-1, 1)])
            else:
                angle = rng.uniform(0, 2 * math.pi)
                step = math.sqrt(rng.uniform()) * np.array([math.cos(angle), math.sin(angle)])
            # A collapsed direction (a pole) would turn the step into many periods: cap it.
            step = step * amplitude * h[i] / np.maximum(self.speed[i], 1e-300)
            step = np.clip(step, -0.5 * span, 0.5 * span)
            for halving in range(21):
                candidate = self.into_range(par[i] + step * 0.5 ** halving)
                if self.dim == 1 or gmsh.model.isInside(2, self.tag, list(candidate)):
                    par[i] = candidate
                    break
        xyz = np.array(gmsh.model.getValue(self.dim, self.tag, list(par.ravel()))).reshape(-1, 3)
        return xyz, par


def randomize(cad, msh, variants):
    """Writes one randomized copy of `msh` (classified on `cad`) per (seed, amplitude, path)."""
    C.init()
    C.reopen_step(cad)
    gmsh.merge(msh)
    C.set_msh_options()
    entities = [Entity(d, t) for d in (1, 2, 3) for _, t in gmsh.model.getEntities(d)]
    tags, _, _ = gmsh.model.mesh.getNodes()
    index = {int(t): i for i, t in enumerate(tags)}
    h = local_sizes(index, len(tags))
    for seed, amplitude, path in variants:
        rng = np.random.default_rng(seed)
        for e in entities:
            if len(e.nodes) == 0:
                continue
            xyz, par = e.moved(rng, amplitude, h[[index[int(t)] for t in e.nodes]])
            for k, t in enumerate(e.nodes):
                gmsh.model.mesh.setNode(int(t), list(xyz[k]), [] if par is None else list(par[k]))
        gmsh.write(path)
    gmsh.finalize()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cad")
    ap.add_argument("msh")
    ap.add_argument("--seeds", type=int, nargs="+", required=True)
    ap.add_argument("--amplitudes", type=float, nargs="+", required=True)
    ap.add_argument("-o", "--output", required=True,
                    help="path pattern with {seed} and {amplitude} (e.g. out_s{seed}_a{amplitude}.msh)")
    args = ap.parse_args()
    randomize(args.cad, args.msh, [(s, a, args.output.format(seed=s, amplitude=a))
                                   for s in args.seeds for a in args.amplitudes])


if __name__ == "__main__":
    sys.exit(main())
