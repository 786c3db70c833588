"""Regression set of the reader: MSH files on which libgmsh 4.8 alone crashes or corrupts its
heap (checked with Testing/Fuzz/fuzz_inputs.py --replay THIS_DIR --target gmsh), each derived
from Data/tiny_box.msh by one edit. The reader must refuse every one with a message naming the
section and the line (or byte) before gmsh reads it; expected.txt lists what each message must
contain (TestGmshCADMeshReader.RegressionSetOfGmshCrashers).

Usage: /usr/bin/python3 Testing/Data/msh_crashers/make_crashers.py   (rewrites this folder)
"""
import os
import struct

import gmsh

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "..", "..", "Data")


def lines_of(path):
    with open(path) as f:
        return f.read().split("\n")


def write(name, lines):
    with open(os.path.join(HERE, name), "w") as f:
        f.write("\n".join(lines))


def edit_token(lines, row, column, value):
    tokens = lines[row].split()
    tokens[column] = value
    lines[row] = " ".join(tokens)
    return lines


def ascii_41():
    """Edits of the ASCII 4.1 file: node references, block counts, header totals."""
    base = lines_of(os.path.join(DATA, "tiny_box.msh"))
    nodes, elements = base.index("$Nodes"), base.index("$Elements")
    last_element = base.index("$EndElements") - 1
    cases = {
        # SIGSEGV in GModel::getMeshVertexByTag (the tag indexes its node vector as an int).
        "element_node_int_min.msh": (last_element, 1, "-2147483648"),
        "element_node_int64_max.msh": (last_element, 1, "9223372036854775807"),
        # Element block sizes -5 (read as 2^64 - 5) and 1e11: writes past gmsh's element table.
        "element_block_size_minus5.msh": (elements + 2, 3, "-5"),
        "element_block_size_1e11.msh": (elements + 2, 3, "100000000000"),
        # 1e11 elements announced: gmsh's table allocation throws out of gmsh::open, which then
        # ignores every later open (its "busy" flag stays set).
        "element_total_1e11.msh": (elements + 1, 1, "100000000000"),
        # The blocks hold more nodes than the header's total: writes past gmsh's node table.
        "nodes_total_too_small.msh": (nodes + 1, 1, "20"),
    }
    for name, (row, column, value) in cases.items():
        write(name, edit_token(list(base), row, column, value))
    # $PhysicalNames with dimension 7: gmsh indexes an array of four with it.
    names = ["$PhysicalNames", "1", '7 1 "seven"', "$EndPhysicalNames"]
    write("physical_name_dimension_7.msh", base[:3] + names + base[3:])


def binary(version, stem):
    gmsh.clear()
    gmsh.open(os.path.join(DATA, "tiny_box.msh"))
    gmsh.option.setNumber("Mesh.MshFileVersion", version)
    gmsh.option.setNumber("Mesh.Binary", 1)
    gmsh.option.setNumber("Mesh.SaveAll", 1)
    gmsh.option.setNumber("Mesh.SaveParametric", 1)
    path = os.path.join(HERE, stem + ".tmp.msh")
    gmsh.write(path)
    with open(path, "rb") as f:
        data = bytearray(f.read())
    os.remove(path)
    return data


def binary_41():
    data = binary(4.1, "b41")
    at = data.index(b"$Elements\n") + len(b"$Elements\n")
    # Header: numBlocks, numElements, minTag, maxTag (size_t); first block: dim, tag, type
    # (int), numElementsInBlock (size_t), then tag and node tags (size_t).
    node = at + 32 + 12 + 8 + 8
    mutated = bytearray(data)
    mutated[node:node + 8] = struct.pack("<q", -1)
    with open(os.path.join(HERE, "binary41_element_node_minus1.msh"), "wb") as f:
        f.write(mutated)
    at = data.index(b"$Nodes\n") + len(b"$Nodes\n")
    mutated = bytearray(data)
    mutated[at + 8:at + 16] = struct.pack("<Q", 3)  # 3 nodes announced, 27 in the blocks
    with open(os.path.join(HERE, "binary41_nodes_total_3.msh"), "wb") as f:
        f.write(mutated)


def msh22():
    data = binary(2.2, "b22")
    gmsh.option.setNumber("Mesh.Binary", 0)
    gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
    path = os.path.join(HERE, "a22.tmp.msh")
    gmsh.write(path)
    base = lines_of(path)
    os.remove(path)
    nodes = [i for i, l in enumerate(base) if l.startswith("$") and "Nodes" in l][0]
    count = int(base[nodes + 1])
    last_element = base.index("$EndElements") - 1
    # A node just past the dense numbering 1..N: gmsh's bound check lets N + 1 through.
    write("msh22_element_node_past_end.msh", edit_token(list(base), last_element, -1,
                                                        str(count + 1)))
    # A $ParametricNodes entity dimension of 9: gmsh keeps a null node and uses it.
    write("msh22_parametric_dimension_9.msh", edit_token(list(base), nodes + 2, 4, "9"))
    del data


def main():
    gmsh.initialize(readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    ascii_41()
    binary_41()
    msh22()
    gmsh.finalize()


if __name__ == "__main__":
    main()
