#!/usr/bin/python3
"""Tune the paper's robot from Python, as `fopid_tune tune --scenario all` does, and plot the
tracking of the gains found.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/tune_robot.py --out tuned

Writes OUT/result.json (the command's result file: `fopid_tune report`, `plot`, `export` read it)
and OUT/paths.png with matplotlib (Debian python3-matplotlib), or OUT/<scenario>.csv (t, reference
and actual x, y) without it.
"""
import argparse
import os

import numpy as np

import fopid

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--budget", type=int, default=4000)
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--out", default="tuned")
args = parser.parse_args()

progress = []
result = fopid.tune(scenario="all", budget=args.budget, seed=args.seed,
                    callback=lambda state: progress.append(state["best_cost"]) and False)
print(result.table1())
print(f"{len(progress)} generations; best cost {result.cost:.6g}")
os.makedirs(args.out, exist_ok=True)
result.save(os.path.join(args.out, "result.json"))

runs = fopid.simulate(result.gains, scenario="all")["runs"]
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is None:
    for sid, run in runs.items():
        table = np.column_stack([run["t"], run["reference"][:, :2], run["state"][:, :2]])
        np.savetxt(os.path.join(args.out, f"{sid}.csv"), table, delimiter=",", header="t,x_d,y_d,x,y", comments="")
    print(f"matplotlib not found: wrote {args.out}/<scenario>.csv (t, x_d, y_d, x, y)")
else:
    figure, axes = plt.subplots(1, len(runs), figsize=(4 * len(runs), 4))
    for axis, (sid, run) in zip(axes, runs.items()):
        axis.plot(run["reference"][:, 0], run["reference"][:, 1], "k--", label="reference")
        axis.plot(run["state"][:, 0], run["state"][:, 1], label="robot")
        axis.set_title(sid)
        axis.set_aspect("equal", adjustable="datalim")
    axes[0].legend()
    figure.savefig(os.path.join(args.out, "paths.png"), dpi=100, bbox_inches="tight")
    print(f"wrote {args.out}/paths.png")
