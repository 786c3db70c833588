"""tiny_box: the unit cube [0,1]^3 with a 2x2x2 hex mesh (tiny_box.msh) and a coarse tet mesh
(tiny_box_tet.msh), for fast plumbing tests. Deterministic (no randomness).

Usage: /usr/bin/python3 Data/Scripts/make_tiny_box.py
"""
import gmsh

import hcs_mesh_common as C


def main():
    C.init()
    step = C.data_path("tiny_box.step")
    gmsh.model.add("tiny_box")
    gmsh.model.occ.addBox(0, 0, 0, 1, 1, 1)
    gmsh.model.occ.synchronize()
    C.write_step(step)

    # Hexes: transfinite everywhere, two intervals per edge (3 nodes per edge).
    C.reopen_step(step)
    C.set_msh_options()
    gmsh.model.mesh.setTransfiniteAutomatic(recombine=True)
    for _, c in gmsh.model.getEntities(1):
        gmsh.model.mesh.setTransfiniteCurve(c, 3)
    gmsh.model.mesh.generate(3)
    C.check_classification()
    hexes = C.data_path("tiny_box.msh")
    gmsh.write(hexes)

    # Tets: a coarse unstructured mesh.
    C.reopen_step(step)
    C.set_msh_options()
    gmsh.option.setNumber("Mesh.MeshSizeMin", 1.0)
    gmsh.option.setNumber("Mesh.MeshSizeMax", 1.0)
    gmsh.model.mesh.generate(3)
    C.check_classification()
    tets = C.data_path("tiny_box_tet.msh")
    gmsh.write(tets)

    C.verify_mesh_file(step, hexes, 3, expect_inverted=lambda i, n: i == 0 and n == 8)
    C.verify_mesh_file(step, tets, 3, expect_inverted=lambda i, n: i == 0 and n > 0)
    gmsh.finalize()


if __name__ == "__main__":
    main()
