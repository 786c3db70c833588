"""Plots convergence histories (hcsmooth --history CSV files): wall time per sweep, split into the
curve, surface, interior and evaluation stages, and the minimum and mean quality per sweep.

    /usr/bin/python3 Scripts/plot_history.py OUTPUT.png LABEL=history.csv [LABEL=history.csv ...]

Scripts/benchmark --plot runs it on the histories of the 1M-tet propeller (or of the propeller)
with and without the active set; Documentation/pictures/sweeps_propeller_1m.png is its output.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after the backend)


def read(path):
    rows = list(csv.DictReader(open(path)))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    output = sys.argv[1]
    runs = [arg.split("=", 1) for arg in sys.argv[2:]]
    figure, (times, minimum, mean) = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for label, path in runs:
        rows = read(path)
        sweeps = [r["Sweep"] for r in rows[1:]]
        stages = [sum(r.get(k, 0.0) for k in ("CurveSeconds", "SurfaceSeconds", "VolumeSeconds",
                                             "EvaluationSeconds")) for r in rows[1:]]
        line, = times.plot(sweeps, stages, marker=".", label="%s: all stages" % label)
        times.plot(sweeps, [r.get("EvaluationSeconds", 0.0) for r in rows[1:]], ls=":",
                   color=line.get_color(), label="%s: evaluation" % label)
        partial = [s for s, r in zip(sweeps, rows[1:]) if r.get("FullSweep", 1.0) == 0.0]
        if partial:
            times.plot(partial, [stages[int(s) - 1] for s in partial], ls="none", marker="o",
                       mfc="none", color=line.get_color(), label="%s: active-set sweep" % label)
        minimum.plot([r["Sweep"] for r in rows], [r["MinimumQuality"] for r in rows], marker=".",
                     color=line.get_color(), label=label)
        mean.plot([r["Sweep"] for r in rows], [r["MeanQuality"] for r in rows], marker=".",
                  color=line.get_color(), label=label)
    times.set_ylabel("wall seconds per sweep")
    times.legend(fontsize="small")
    minimum.set_ylabel("minimum quality")
    mean.set_ylabel("mean quality")
    mean.set_xlabel("sweep")
    minimum.legend(fontsize="small")
    for axis in (times, minimum, mean):
        axis.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(output, dpi=90)


if __name__ == "__main__":
    main()
