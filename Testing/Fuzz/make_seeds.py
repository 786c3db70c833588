"""Seed corpus of the input fuzzer: small meshes of Data/ rewritten by gmsh in every MSH flavour
the reader accepts (4.1 ASCII and binary, 2.2 ASCII and binary, with parametric coordinates), a
periodic box with physical groups (the $Periodic and $PhysicalNames sections), and .vtu files
written by one-sweep hcsmooth runs (appended binary and ASCII XML).

Usage: /usr/bin/python3 Testing/Fuzz/make_seeds.py SEED_DIR [HCSMOOTH]
Writes SEED_DIR/seeds.json: [{"file", "cad", "format"}]. Deterministic.
"""
import json
import os
import subprocess
import sys

import gmsh

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "..", "Data")
MESHES = ["tiny_box.msh", "tiny_box_tet.msh", "fig1_face.msh", "fig1_face_tri.msh",
          "toy_block.msh"]
FLAVOURS = [("msh41", 4.1, 0), ("msh41b", 4.1, 1), ("msh22", 2.2, 0), ("msh22b", 2.2, 1)]


def write_flavours(stem, cad, out_dir, seeds):
    gmsh.option.setNumber("Mesh.SaveParametric", 1)
    gmsh.option.setNumber("Mesh.SaveAll", 1)
    for name, version, binary in FLAVOURS:
        gmsh.option.setNumber("Mesh.MshFileVersion", version)
        gmsh.option.setNumber("Mesh.Binary", binary)
        path = os.path.join(out_dir, "%s_%s.msh" % (stem, name))
        gmsh.write(path)
        seeds.append({"file": path, "cad": cad, "format": name})
    gmsh.option.setNumber("Mesh.Binary", 0)


def periodic_box(out_dir, seeds):
    """A unit box meshed with tets, faces x=0 and x=1 periodic, with physical groups."""
    step = os.path.join(out_dir, "periodic_box.step")
    gmsh.model.add("periodic")
    gmsh.model.occ.addBox(0, 0, 0, 1, 1, 1)
    gmsh.model.occ.synchronize()
    gmsh.write(step)
    gmsh.clear()
    gmsh.open(step)
    faces = gmsh.model.getEntities(2)
    left = right = None
    for dim, tag in faces:
        x0, _, _, x1, _, _ = gmsh.model.getBoundingBox(dim, tag)
        if abs(x0) < 1e-6 and abs(x1) < 1e-6:
            left = tag
        if abs(x0 - 1) < 1e-6 and abs(x1 - 1) < 1e-6:
            right = tag
    translation = [1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
    gmsh.model.mesh.setPeriodic(2, [right], [left], translation)
    gmsh.model.addPhysicalGroup(3, [1], 7)
    gmsh.model.setPhysicalName(3, 7, "solid")
    gmsh.model.addPhysicalGroup(2, [left, right], 8)
    gmsh.model.setPhysicalName(2, 8, "periodic faces")
    gmsh.option.setNumber("Mesh.MeshSizeMax", 0.5)
    gmsh.model.mesh.generate(3)
    write_flavours("periodic_box", step, out_dir, seeds)


def vtu_seeds(hcsmooth, msh_seeds, out_dir, seeds):
    """hcsmooth output of a few ASCII seeds, appended (default) and ASCII XML."""
    for seed in msh_seeds:
        if seed["format"] != "msh41" or "periodic" in seed["file"]:
            continue
        stem = os.path.splitext(os.path.basename(seed["file"]))[0]
        path = os.path.join(out_dir, stem + ".vtu")
        subprocess.run([hcsmooth, seed["file"], "--cad", seed["cad"], "-o", path,
                        "--max-sweeps", "1", "-q"], check=False, timeout=120)
        if os.path.exists(path):
            seeds.append({"file": path, "cad": seed["cad"], "format": "vtu"})
            ascii_path = os.path.join(out_dir, stem + "_ascii.vtu")
            write_ascii_vtu(path, ascii_path)
            seeds.append({"file": ascii_path, "cad": seed["cad"], "format": "vtu-ascii"})


def write_ascii_vtu(source, target):
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(source)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetInputConnection(reader.GetOutputPort())
    writer.SetDataModeToAscii()
    writer.SetFileName(target)
    writer.Write()


def main():
    out_dir = os.path.abspath(sys.argv[1])
    hcsmooth = sys.argv[2] if len(sys.argv) > 2 else None
    os.makedirs(out_dir, exist_ok=True)
    gmsh.initialize(readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    seeds = []
    for mesh in MESHES:
        stem = os.path.splitext(mesh)[0]
        cad = os.path.abspath(os.path.join(DATA, stem.replace("_tet", "").replace("_tri", "")
                                           + ".step"))
        gmsh.clear()
        gmsh.open(os.path.join(DATA, mesh))
        write_flavours(stem, cad, out_dir, seeds)
    gmsh.clear()
    periodic_box(out_dir, seeds)
    gmsh.finalize()
    if hcsmooth:
        vtu_seeds(hcsmooth, list(seeds), out_dir, seeds)
    with open(os.path.join(out_dir, "seeds.json"), "w") as f:
        json.dump(seeds, f, indent=1)
    print("%d seeds in %s" % (len(seeds), out_dir))


if __name__ == "__main__":
    main()
