"""The stress campaign of issue 8: randomized tangles of many mesh families, smoothed by hcsmooth,
with the results table of Documentation/stress-campaign.md. A benchmark, not a test: it prints and
writes a report, and its exit status says only whether it ran.

  Scripts/stress_campaign [--quick] [--jobs N] [--work DIR] [--resume] [--hcsmooth PATH]
                         [--only BASE|FAMILY ...] [--amplitudes A ...] [--report-only]

Cases: every base mesh (the small meshes of Data/, the families of
Data/Scripts/make_stress_meshes.py, among them the lofted block of issue 8) smoothed as it is,
and randomized (Data/Scripts/hcs_randomize.py) with several seeds at amplitudes 0.5 .. 2.0 local
element sizes. Each case is one `hcsmooth IN --cad CAD -o OUT.vtu
--threads 1` run (jobs in parallel); the input statistics come from hcsmooth's table, the output
ones from the quality filter's AllCellsQualityStatistics and Inverted array in OUT.vtu.

Targets checked: 100% untangled up to 1.2 element sizes; never more inverted cells than the input;
no crash, error or NaN; every valid (unrandomized) input stays valid and its minimum quality does
not drop. Generated files go to the work folder (default build/stress, git-ignored).
"""
import argparse
import concurrent.futures
import json
import math
import os
import re
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.path.join(ROOT, "Data")
SCRIPTS = os.path.join(DATA, "Scripts")
PYTHON = "/usr/bin/python3"

AMPLITUDES = [0.5, 0.8, 1.0, 1.2, 1.5, 2.0]
QUICK_AMPLITUDES = [0.5, 1.2, 2.0]
UNTANGLE_TARGET = 1.2  # 100% untangled up to this amplitude

# Base meshes of Data/: (name, family, CAD, mesh, seeds per amplitude; 0 = smoothed as it is only)
DATA_BASES = [
    ("tiny_box", "data", "tiny_box.step", "tiny_box.msh", 10),
    ("tiny_box_tet", "data", "tiny_box.step", "tiny_box_tet.msh", 10),
    ("fig1_face", "data", "fig1_face.step", "fig1_face.msh", 10),
    ("fig1_face_tri", "data", "fig1_face.step", "fig1_face_tri.msh", 10),
    ("toy_block", "data", "toy_block.step", "toy_block.msh", 10),
    ("toy_arch", "data", "toy_arch.step", "toy_arch.msh", 10),
    ("toy_arch_p4", "data", "toy_arch.step", "toy_arch_p4.msh", 0),
    ("toy_block_p4", "data", "toy_block.step", "toy_block_p4.msh", 0),
    ("gear_half", "data", "gear_half.step", "gear_half.msh", 1),
    ("gear_half_randomized", "data", "gear_half.step", "gear_half_randomized.msh", 0),
]
FULL_ONLY = {"gear_half", "gear_half_randomized"}
SLOW_BASES = FULL_ONLY | {"toy_arch_p4", "toy_block_p4"}
# Seeds of the generated families by size (a few thousand cells at most).
# 8 seeds each; the slowest (graded_hex: ~15 s per case, 100 sweeps un-grading it) gets 4.
GENERATED_SEEDS = {"graded_hex": 4}
GENERATED_DEFAULT_SEEDS = 8
DEFAULT_SEEDS = 10
QUICK_SEEDS = 2
QUICK_BASES = {"tiny_box_tet", "fig1_face", "toy_block", "graded_tet", "layer_hex",
               "layer_prism", "shell_cyl_hex", "cylinder_tet", "sphere_tet", "bspline_slab_tet",
               "mixed", "loft_hex"}


def log(*args):
    print(*args, flush=True)


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


# ---- the case list ----------------------------------------------------------------------------

def generate_families(work):
    """The generated families (cached: regenerated when the generator is newer)."""
    out = os.path.join(work, "meshes")
    manifest = os.path.join(out, "manifest.json")
    generator = os.path.join(SCRIPTS, "make_stress_meshes.py")
    if not os.path.exists(manifest) or os.path.getmtime(manifest) < os.path.getmtime(generator):
        log("generating the mesh families into %s" % out)
        r = run([PYTHON, generator, "--output-dir", out])
        if r.returncode != 0:
            sys.exit("make_stress_meshes.py failed:\n" + r.stdout[-2000:] + r.stderr[-2000:])
    bases = []
    for m in json.load(open(manifest)):
        bases.append((m["name"], m["family"], os.path.join(out, m["cad"]),
                      os.path.join(out, m["msh"]), GENERATED_SEEDS.get(m["name"], GENERATED_DEFAULT_SEEDS)))
    return bases


def case_list(work, quick, only=None, amplitudes=None):
    bases = [(n, f, os.path.join(DATA, c), os.path.join(DATA, m), s)
             for n, f, c, m, s in DATA_BASES if not (quick and n in FULL_ONLY)]
    bases += generate_families(work)
    if only:
        unknown = set(only) - {b[0] for b in bases} - {b[1] for b in bases}
        if unknown:
            sys.exit("unknown base or family: %s" % ", ".join(sorted(unknown)))
        bases = [b for b in bases if b[0] in only or b[1] in only]
    # The slow cases last (the gear's 16k hexes, the order-4 meshes): a run cut short still
    # covers every family.
    bases.sort(key=lambda b: b[0] in SLOW_BASES)
    if quick:
        bases = [b for b in bases if b[0] in QUICK_BASES]
    amplitudes = amplitudes or (QUICK_AMPLITUDES if quick else AMPLITUDES)
    cases, randomize = [], []
    for name, family, cad, msh, seeds in bases:
        cases.append({"id": name + "/input", "base": name, "family": family, "cad": cad,
                      "msh": msh, "seed": None, "amplitude": 0.0})
        if seeds == 0:
            continue
        n = QUICK_SEEDS if quick else seeds
        # The gear (16k hexes) gets one seed at the extreme and middle amplitudes only.
        amps = [a for a in ([0.5, 1.2, 2.0] if name == "gear_half" else amplitudes)
                if a in amplitudes]
        folder = os.path.join(work, "cases", name)
        pattern = os.path.join(folder, "s{seed}_a{amplitude}.msh")
        variants = []
        for seed in range(1, n + 1):
            for a in amps:
                path = pattern.format(seed=seed, amplitude=a)
                variants.append((seed, a, path))
                cases.append({"id": "%s/s%d_a%g" % (name, seed, a), "base": name,
                              "family": family, "cad": cad, "msh": path, "seed": seed,
                              "amplitude": a})
        randomize.append((cad, msh, folder, pattern, sorted({v[0] for v in variants}),
                          sorted({v[1] for v in variants})))
    return cases, randomize


def gmsh_validity(jobs, cases, work):
    """gmsh's nodal-Jacobian verdict on every unrandomized input (cached next to the results)."""
    def one(case):
        cache = os.path.join(work, "validity", case["base"] + ".json")
        if os.path.exists(cache) and os.path.getmtime(cache) >= os.path.getmtime(case["msh"]):
            return case["base"], json.load(open(cache))
        r = run([PYTHON, os.path.join(SCRIPTS, "hcs_nodal_validity.py"), case["cad"], case["msh"]])
        try:
            value = json.loads(r.stdout.strip().splitlines()[-1])
        except (ValueError, IndexError):
            value = {"cells": 0, "inverted": None}
        os.makedirs(os.path.dirname(cache), exist_ok=True)
        json.dump(value, open(cache, "w"))
        return case["base"], value
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        return dict(pool.map(one, [c for c in cases if c["amplitude"] == 0.0]))


def randomize_all(jobs, tasks):
    def one(task):
        cad, msh, folder, pattern, seeds, amps = task
        os.makedirs(folder, exist_ok=True)
        wanted = [pattern.format(seed=s, amplitude=a) for s in seeds for a in amps]
        # Regenerated when the mesh or the randomizer is newer than a copy.
        newest = max(os.path.getmtime(msh), os.path.getmtime(os.path.join(SCRIPTS, "hcs_randomize.py")))
        if all(os.path.exists(w) and os.path.getmtime(w) >= newest for w in wanted):
            return None
        r = run([PYTHON, os.path.join(SCRIPTS, "hcs_randomize.py"), cad, msh, "--seeds"] +
                [str(s) for s in seeds] + ["--amplitudes"] + [str(a) for a in amps] +
                ["-o", pattern])
        return None if r.returncode == 0 else "%s: %s" % (msh, r.stderr[-1000:])
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        for error in pool.map(one, tasks):
            if error:
                sys.exit("randomization failed: " + error)


# ---- one case ---------------------------------------------------------------------------------

TABLE_ROW = re.compile(r"^\s*(inverted elem\.|minimum|mean|elements)\s+(\S+)\s+(\S+)\s*$")
SWEEPS = re.compile(r"sweeps:\s*(\d+),\s*(converged|not converged)")


def read_output(path):
    """AllCellsQualityStatistics, the Inverted array and a NaN scan of OUT.vtu."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    stats = grid.GetFieldData().GetArray("AllCellsQualityStatistics")
    names = [stats.GetComponentName(k) for k in range(stats.GetNumberOfComponents())]
    values = dict(zip(names, stats.GetTuple(0)))
    inverted = grid.GetCellData().GetArray("Inverted")
    points = vtk_to_numpy(grid.GetPoints().GetData())
    quality = grid.GetCellData().GetArray("Quality")
    nan = not np.isfinite(points).all() or any(not math.isfinite(v) for v in values.values())
    if quality is not None:
        nan = nan or not np.isfinite(vtk_to_numpy(quality)).all()
    sweeps = grid.GetFieldData().GetArray("SmootherSweeps")
    return {"cells": int(values.get("Count", 0)),
            "inverted": int(vtk_to_numpy(inverted).astype(bool).sum()) if inverted else None,
            "inverted_stat": int(values.get("Inverted", -1)),
            "q_min": values.get("Minimum"), "q_mean": values.get("Mean"),
            "sweeps": int(sweeps.GetValue(0)) if sweeps else None, "nan": bool(nan)}


def run_case(case, hcsmooth, work, timeout):
    out_dir = os.path.join(work, "out", case["base"])
    os.makedirs(out_dir, exist_ok=True)
    stem = os.path.join(out_dir, case["id"].split("/")[1])
    out = stem + ".vtu"
    if os.path.exists(out):
        os.remove(out)
    cmd = [hcsmooth, case["msh"], "--cad", case["cad"], "-o", out, "--history", stem + ".csv",
           "--threads", "1"]
    start = time.time()
    try:
        r = run(cmd, timeout=timeout)
        status, rc, stdout, stderr = None, r.returncode, r.stdout, r.stderr
    except subprocess.TimeoutExpired as e:
        status, rc, stdout, stderr = "timeout", None, e.stdout or "", e.stderr or ""
    result = dict(case, seconds=round(time.time() - start, 3), rc=rc,
                  command=" ".join(os.path.relpath(c, ROOT) if os.path.isabs(c) else c for c in cmd))
    table = {}
    for line in (stdout if isinstance(stdout, str) else stdout.decode()).splitlines():
        m = TABLE_ROW.match(line)
        if m:
            table[m.group(1)] = (m.group(2), m.group(3))
        m = SWEEPS.search(line)
        if m:
            result["converged"] = m.group(2) == "converged"
    try:
        result["inverted_in"] = int(table["inverted elem."][0])
        result["q_min_in"] = float(table["minimum"][0])
        result["q_mean_in"] = float(table["mean"][0])
    except (KeyError, ValueError):
        pass
    if status is None:
        if rc is not None and rc < 0:
            status = "crash"  # killed by a signal
        elif os.path.exists(out):
            status = "ok"
        else:
            status = "error"
    result["status"] = status
    if status == "ok":
        try:
            result.update(read_output(out))
        except Exception as e:  # an unreadable output is an error of the run
            result["status"], result["detail"] = "error", "output unreadable: %s" % e
    if result["status"] != "ok" and not result.get("detail"):
        result["detail"] = error_lines(stderr if isinstance(stderr, str) else stderr.decode())
    if result["status"] == "error" and unsupported(result.get("detail", "")):
        # A documented refusal (e.g. high-order cells before the smoother supports them), with a
        # clear message: not a crash; reported, not counted against the targets.
        result["status"] = "unsupported"
    return result


def unsupported(detail):
    """A documented refusal of the smoother (not an input error such as a boundary node
    classified as interior, which counts as an error of the case)."""
    return "cannot run on this mesh" in detail and "classified as interior" not in detail


ANSI = re.compile(r"\x1b\[[0-9;]*m")


def error_lines(text):
    """The messages of a failed run: hcsmooth's own lines and the text of VTK errors (the line
    after "ERROR: In file, line n"), without colours and pipeline dumps."""
    lines = [ANSI.sub("", l).strip() for l in text.splitlines()]
    keep = []
    for k, line in enumerate(lines):
        if line.startswith("hcsmooth:") and "ERROR: In" not in line:
            keep.append(line)
        elif "ERROR: In" in line and k + 1 < len(lines):
            keep.append(re.sub(r"^\S+ \(0x[0-9a-f]+\): ", "", lines[k + 1]))
    return " | ".join(dict.fromkeys(keep))[:400]


# ---- the report -------------------------------------------------------------------------------

def verdicts(r):
    """The targets a result misses (empty list: it meets them all)."""
    bad = []
    if r["status"] == "unsupported":
        return bad
    if r["status"] != "ok":
        bad.append(r["status"])
        return bad
    if r.get("nan"):
        bad.append("NaN")
    inv_in, inv_out = r.get("inverted_in"), r.get("inverted")
    if inv_in is not None and inv_out is not None and inv_out > inv_in:
        bad.append("more inverted than the input (%d > %d)" % (inv_out, inv_in))
    if r["amplitude"] == 0.0 and inv_in == 0:
        if inv_out:
            bad.append("valid input came back with %d inverted" % inv_out)
        elif r.get("q_min") is not None and r["q_min"] < r.get("q_min_in", 0.0) - 5e-5:
            bad.append("minimum quality dropped %.4f -> %.4f" % (r["q_min_in"], r["q_min"]))
    if 0.0 < r["amplitude"] <= UNTANGLE_TARGET + 1e-9 and inv_out:
        bad.append("%d inverted left at amplitude %g" % (inv_out, r["amplitude"]))
    return bad


def fmt(x, digits=3):
    return "-" if x is None else ("%.*f" % (digits, x))


def family_table(results):
    rows = ["| family | amplitude | cases | untangled | inverted in (mean) | inverted out "
            "(mean / max) | worse than input | min quality | mean quality | sweeps (mean / max) "
            "| time s (mean / max) | crash / error / NaN |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    groups = {}
    for r in results:
        if r["amplitude"] > 0:
            groups.setdefault((r["family"], r["amplitude"]), []).append(r)
    for (family, amplitude), rs in sorted(groups.items()):
        ok = [r for r in rs if r["status"] == "ok" and r.get("inverted") is not None]
        untangled = sum(1 for r in ok if r["inverted"] == 0)
        worse = sum(1 for r in ok if r.get("inverted_in") is not None and
                    r["inverted"] > r["inverted_in"])
        bad = [sum(1 for r in rs if r["status"] in ("crash", "timeout")),
               sum(1 for r in rs if r["status"] == "error"), sum(1 for r in ok if r.get("nan"))]

        def mean(key):
            v = [r[key] for r in ok if r.get(key) is not None]
            return sum(v) / len(v) if v else None

        def top(key):
            v = [r[key] for r in ok if r.get(key) is not None]
            return max(v) if v else None
        qmin = min((r["q_min"] for r in ok if r.get("q_min") is not None), default=None)
        rows.append("| %s | %g | %d | %d (%.0f%%) | %s | %s / %s | %d | %s | %s | %s / %s | %s / %s "
                    "| %d / %d / %d |" % (
                        family, amplitude, len(rs), untangled, 100.0 * untangled / max(len(rs), 1),
                        fmt(mean("inverted_in"), 1), fmt(mean("inverted"), 1),
                        "-" if top("inverted") is None else "%d" % top("inverted"), worse,
                        fmt(qmin), fmt(mean("q_mean")), fmt(mean("sweeps"), 1),
                        "-" if top("sweeps") is None else "%d" % top("sweeps"),
                        fmt(mean("seconds"), 2), fmt(top("seconds"), 1), bad[0], bad[1], bad[2]))
    return "\n".join(rows)


def input_table(results):
    rows = ["| mesh | family | cells | inverted by gmsh | inverted in -> out | min quality in -> "
            "out | mean quality in -> out | sweeps | time s | verdict |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted((r for r in results if r["amplitude"] == 0.0),
                    key=lambda r: (r["family"], r["base"])):
        v = verdicts(r)
        gmsh_inv, inv_in = r.get("gmsh_inverted"), r.get("inverted_in")
        if gmsh_inv is not None and inv_in is not None and inv_in > gmsh_inv:
            # Not a target, but worth a look: more cells than gmsh's nodal check is possible for
            # trilinear cells inverted between their nodes, not for a valid mesh counted all
            # inverted (a node-order convention).
            v.append("note: counted %d inverted, gmsh's nodal Jacobians %d" % (inv_in, gmsh_inv))
        rows.append("| %s | %s | %s | %s | %s -> %s | %s -> %s | %s -> %s | %s | %s | %s |" % (
            r["base"], r["family"], r.get("cells", "-"), r.get("gmsh_inverted", "-"),
            r.get("inverted_in", "-"),
            r.get("inverted", "-"), fmt(r.get("q_min_in")), fmt(r.get("q_min")),
            fmt(r.get("q_mean_in")), fmt(r.get("q_mean")), r.get("sweeps", "-"),
            fmt(r["seconds"], 1),
            "unsupported: " + r.get("detail", "") if r["status"] == "unsupported"
            else ("ok" if not v else "; ".join(v))))
    return "\n".join(rows)


def summary(results):
    randomized = [r for r in results if r["amplitude"] > 0]
    valid_inputs = [r for r in results if r["amplitude"] == 0.0 and r.get("inverted_in") == 0]
    low = [r for r in randomized if r["amplitude"] <= UNTANGLE_TARGET + 1e-9]
    lines = []

    def target(name, failing, total):
        lines.append("- %s: %s (%d of %d cases fail)" % (name, "met" if not failing else "NOT met",
                                                          len(failing), total))
    target("100%% untangled up to %g element sizes" % UNTANGLE_TARGET,
           [r for r in low if r["status"] != "ok" or r.get("inverted")], len(low))
    target("never more inverted cells than the input",
           [r for r in results if r["status"] == "ok" and r.get("inverted_in") is not None and
            (r.get("inverted") or 0) > r["inverted_in"]], len(results))
    target("no crash, error, timeout or NaN",
           [r for r in results if r["status"] not in ("ok", "unsupported") or r.get("nan")],
           len(results))
    unsupported = [r["id"] for r in results if r["status"] == "unsupported"]
    if unsupported:
        lines.append("- refused with a clear message (not counted): %s" % ", ".join(unsupported))
    target("valid inputs stay valid and their minimum quality does not drop",
           [r for r in valid_inputs if verdicts(r)], len(valid_inputs))
    return "%d randomized tangles, %d unrandomized inputs (%d valid).\n\n%s" % (
        len(randomized), len(results) - len(randomized), len(valid_inputs), "\n".join(lines))


def failures(results, limit=60):
    out = []
    for r in results:
        v = verdicts(r)
        if v:
            out.append("- `%s` (%s, seed %s, amplitude %g): %s%s\n  `%s`" % (
                r["id"], r["family"], r["seed"], r["amplitude"], "; ".join(v),
                (" - " + r["detail"]) if r.get("detail") else "", r["command"]))
    more = "" if len(out) <= limit else "\n- ... and %d more (results.jsonl)" % (len(out) - limit)
    return "\n".join(out[:limit]) + more if out else "none"


def report(results, args, commit, elapsed):
    return "\n".join([
        "# Stress campaign report", "",
        "Commit `%s`, %s, %d jobs, %.0f s wall. Command: `stress_campaign.py %s`." % (
            commit, time.strftime("%Y-%m-%d"), args.jobs, elapsed, " ".join(sys.argv[1:])),
        "", summary(results), "", "## Randomized tangles per family and amplitude", "",
        family_table(results), "", "## Unrandomized inputs", "", input_table(results), "",
        "## Cases that miss a target", "", failures(results), ""])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="a subset: 2 seeds, 3 amplitudes")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", nargs="+", metavar="NAME",
                    help="only these bases or families (e.g. toy_block loft); the report covers "
                    "only them")
    ap.add_argument("--amplitudes", type=float, nargs="+", help="only these amplitudes")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "stress"))
    ap.add_argument("--hcsmooth", default=os.path.join(ROOT, "build", "bin", "hcsmooth"))
    ap.add_argument("--resume", action="store_true", help="keep the results already in the work "
                    "folder and run only the missing cases")
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds per case")
    ap.add_argument("--report-only", action="store_true",
                    help="rewrite report.md from the results already in the work folder")
    args = ap.parse_args()
    started = time.time()
    os.makedirs(args.work, exist_ok=True)
    cases, tasks = case_list(args.work, args.quick, args.only, args.amplitudes)
    log("%d cases (%d randomized)" % (len(cases), sum(1 for c in cases if c["amplitude"] > 0)))
    if not args.report_only:
        randomize_all(args.jobs, tasks)
    reference = gmsh_validity(args.jobs, cases, args.work)
    log("randomized meshes ready (%.0f s)" % (time.time() - started))

    results_path = os.path.join(args.work, "results.jsonl")
    done = {}
    if args.resume and os.path.exists(results_path):
        for line in open(results_path):
            r = json.loads(line)
            done[r["id"]] = r
    if args.report_only:
        for line in open(results_path):
            r = json.loads(line)
            if r["status"] == "error" and unsupported(r.get("detail", "")):
                r["status"] = "unsupported"
            done[r["id"]] = r
    todo = [] if args.report_only else [c for c in cases if c["id"] not in done]
    with open(results_path, "a" if args.resume or args.report_only else "w") as sink, \
            concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(run_case, c, args.hcsmooth, args.work, args.timeout) for c in todo]
        for k, future in enumerate(concurrent.futures.as_completed(futures), 1):
            r = future.result()
            done[r["id"]] = r
            sink.write(json.dumps(r) + "\n")
            sink.flush()
            v = verdicts(r)
            if v or k % 50 == 0:
                log("[%d/%d] %s: %s" % (k, len(todo), r["id"], "; ".join(v) if v else "ok"))
    results = [done[c["id"]] for c in cases if c["id"] in done]
    for r in results:
        if r["amplitude"] == 0.0 and reference.get(r["base"], {}).get("cells"):
            r["gmsh_inverted"] = reference[r["base"]]["inverted"]
    commit = run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"]).stdout.strip() or "?"
    text = report(results, args, commit, time.time() - started)
    with open(os.path.join(args.work, "report.md"), "w") as out:
        out.write(text)
    log(text)
    log("report: %s" % os.path.join(args.work, "report.md"))


if __name__ == "__main__":
    main()
