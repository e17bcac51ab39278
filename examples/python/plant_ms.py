#!/usr/bin/python3
"""Tune a FOPID for your own plant under a robustness constraint (Ms <= 1.4) from Python.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plant_ms.py --plant "1/(s+1)^3"

The cost is `fopid_tune tune --plant P --max-sensitivity 1.4`'s (IAE of the set-point step; a
candidate whose loop is unstable or has Ms > 1.4 costs more than any feasible one), minimised by
SciPy's differential evolution over tune's default box; then fopid.analyze checks the margins of
the gains found.
"""
import argparse

from scipy.optimize import differential_evolution

import fopid

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plant", default="1/(s+1)^3")
parser.add_argument("--max-sensitivity", type=float, default=1.4)
parser.add_argument("--maxiter", type=int, default=40)
parser.add_argument("--seed", type=int, default=1)
args = parser.parse_args()

problem = fopid.Problem(plant=args.plant, task="setpoint", max_sensitivity=args.max_sensitivity)
found = differential_evolution(lambda X: problem.evaluate(X.T), problem.bounds, vectorized=True, updating="deferred",
                               popsize=8, maxiter=args.maxiter, seed=args.seed, polish=False, tol=0)
gains = dict(zip(problem.names, found.x))
margins = fopid.analyze(gains, plant=args.plant)["margins"]["continuous"]
print("gains:", {k: round(v, 6) for k, v in gains.items()})
print(f"IAE {found.fun:.6g}; Ms {margins['max_sensitivity']:.4f} (limit {args.max_sensitivity}); "
      f"phase margin {margins['phase_margin_deg']:.1f} deg; stable {margins['stable']}")
if not (margins["stable"] and margins["max_sensitivity"] <= args.max_sensitivity):
    raise SystemExit("no candidate met the constraint: raise --maxiter")
