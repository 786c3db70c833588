"""The project's shared libraries export their public API and nothing of their dependencies'
insides: `nm -D --defined-only` on libhcsFilters.so, the ParaView plugin and the Python module
lists no Eigen, TBB or OpenCASCADE symbol and no private hcs:: helper. Exported Eigen template
instances used to capture libgmsh's own Eigen calls (an ODR hazard, a bad free under ASan).
The public VTK classes must be there, so the check cannot pass on an empty list."""
import glob
import os
import re
import subprocess
import sys

build = os.environ["HCS_BINARY_DIR"]
libraries = {
    "libhcsFilters.so": os.path.join(build, "lib", "libhcsFilters.so"),
    "plugin": os.environ.get("HCS_PLUGIN", ""),
    "python module": next(iter(glob.glob(os.path.join(
        build, "lib", "python3", "dist-packages", "hierarchicalcadsmoother", "hcsFilters*.so"))),
        ""),
}
# What must never be exported: the dependencies' namespaces and OpenCASCADE's classes (their
# names start with a package prefix and an underscore, or live in namespace opencascade).
FORBIDDEN = [
    ("Eigen", re.compile(r"\bEigen::")),
    ("TBB", re.compile(r"\btbb::")),
    ("OpenCASCADE", re.compile(
        r"\bopencascade::|\b(Standard|NCollection|TopoDS|TopExp|TopTools|TopAbs|TopLoc|BRep\w*|"
        r"Geom\w*|gp|Bnd|TColStd|TColgp|Extrema|IntTools|ShapeAnalysis|ShapeFix|STEPControl|"
        r"IGESControl|XSControl|Adaptor2d|Adaptor3d|math|Message|Precision|BOPAlgo|GeomAPI|"
        r"GCPnts|Poly|TopOpeBRep\w*)_\w")),
    ("gmsh", re.compile(r"\bgmsh::")),
    # A function, variable or class of namespace hcs (methods of the exported VTK classes may
    # take hcs:: types, and libstdc++'s default-visibility templates may be instantiated on them).
    ("private hcs:: helper", re.compile(
        r"^(?:(?:typeinfo (?:name )?|vtable |VTT |guard variable )for )?(?:\S+ )?hcs::")),
]
REQUIRED = {
    "libhcsFilters.so": ["vtkHierarchicalCADSmoother::New()", "vtkGmshCADMeshReader::New()",
                         "vtkMeshDistortionQuality::New()"],
}

failures = 0
for name, path in libraries.items():
    if not path or not os.path.exists(path):
        print("FAILED: %s not found (%r)" % (name, path))
        failures += 1
        continue
    listing = subprocess.run(["nm", "-D", "--defined-only", "-C", path], capture_output=True,
                             text=True, check=True).stdout.splitlines()
    symbols = [line.split(" ", 2)[2] for line in listing if line.count(" ") >= 2]
    print("%s: %d exported symbols" % (name, len(symbols)))
    for what, pattern in FORBIDDEN:
        bad = [s for s in symbols if pattern.search(s)]
        if bad:
            failures += 1
            print("FAILED: %s exports %d %s symbols, e.g.:\n  %s"
                  % (name, len(bad), what, "\n  ".join(bad[:5])))
    for symbol in REQUIRED.get(name, []):
        if symbol not in symbols:
            failures += 1
            print("FAILED: %s does not export %s" % (name, symbol))

if failures:
    sys.exit(1)
print("exported symbols: only the public API")
