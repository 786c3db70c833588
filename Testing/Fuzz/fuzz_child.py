"""Child process of fuzz_inputs.py: reads a JSON list [[index, path, cad, kind], ...] from the
file named by its last argument and runs each input, printing 'START index' before and
'DONE index outcome message' after it.

  pvpython fuzz_child.py paraview LIST.json   the plugin's readers (Gmsh, checked .vtu) and
                                              smoother
  python3  fuzz_child.py gmsh LIST.json       gmsh.open alone (libgmsh without the pre-scan)
"""
import json
import os
import sys


def paraview_runner():
    from paraview.simple import LoadPlugin
    LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)
    from paraview import simple
    from paraview import servermanager

    def run(path, cad, kind):
        messages = []

        def watch(proxy):
            algorithm = proxy.GetClientSideObject()
            algorithm.AddObserver("ErrorEvent", lambda o, e: messages.append(e))
            return algorithm

        if kind.startswith("vtu"):
            source = simple.CheckedVTUReader(FileName=path)
        else:
            source = simple.GmshCADMeshReader(FileName=path, CADFileName=cad)
        watch(source)
        source.UpdatePipeline()
        read = servermanager.Fetch(source)
        if messages:
            simple.Delete(source)
            return "refused", "read"
        if not kind.startswith("vtu") and (read is None or read.GetNumberOfCells() == 0):
            simple.Delete(source)
            return "silent-failure", "reader output empty without an error"
        smoother = simple.HierarchicalCADSmoother(Input=source, CADFileName=cad,
                                                  MaximumSweeps=3)
        errors_before = len(messages)
        watch(smoother)
        smoother.UpdatePipeline()
        result = servermanager.Fetch(smoother)
        simple.Delete(smoother)
        simple.Delete(source)
        if len(messages) > errors_before:
            return "refused", "smooth"
        if result is None or result.GetNumberOfCells() == 0:
            return "silent-failure", "smoother output empty without an error"
        return "accepted", ""

    return run


def gmsh_runner():
    import gmsh
    gmsh.initialize(readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.AbortOnError", 0)

    def run(path, cad, kind):
        gmsh.clear()
        gmsh.logger.start()
        try:
            gmsh.open(path)
            gmsh.model.mesh.getNodes()
            for dim in range(4):
                gmsh.model.mesh.getElements(dim)
        except Exception as e:  # gmsh errors are exceptions here
            gmsh.logger.stop()
            return "refused", str(e)[:100]
        errors = [m for m in gmsh.logger.get() if m.startswith("Error")]
        gmsh.logger.stop()
        return ("refused", errors[0][:100]) if errors else ("accepted", "")

    return run


def main():
    with open(sys.argv[2]) as listing:
        items = json.load(listing)
    run = paraview_runner() if sys.argv[1] == "paraview" else gmsh_runner()
    for index, path, cad, kind in items:
        print("START %d" % index, flush=True)
        outcome, message = run(path, cad, kind)
        print("DONE %d %s %s" % (index, outcome, message.replace("\n", " ")), flush=True)


if __name__ == "__main__":
    main()
