#!/usr/bin/python3
"""Tune a FOPID for your own plant under a robustness constraint (Ms <= 1.4) from Python.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plant_ms.py --plant "1/(s+1)^3"

fopid.tune(plant=..., max_sensitivity=1.4) is `fopid_tune tune --plant P --max-sensitivity 1.4`
(IAE of the set-point step; a candidate whose loop is unstable or has Ms > 1.4 costs more than any
feasible one): the same gains for the same seed, and the same result file (--out saves it; the
command's `report`, `plot` and `export` read it). What the gains cannot do (a bound hit, the
constraint broken) is printed as the command prints it. Then SciPy's differential evolution
minimises the same cost through fopid.Problem on about the same budget, for comparison, and
fopid.analyze checks the margins of the gains found.
"""
import argparse

from scipy.optimize import differential_evolution

import fopid

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plant", default="1/(s+1)^3")
parser.add_argument("--max-sensitivity", type=float, default=1.4)
parser.add_argument("--budget", type=int, default=2000)
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--out", help="save the result file here")
args = parser.parse_args()

result = fopid.tune(plant=args.plant, task="setpoint", max_sensitivity=args.max_sensitivity, budget=args.budget,
                    seed=args.seed)
print(result.table1(), end="")
if args.out:
    result.save(args.out)

# The same cost for SciPy: 8 x 5 candidates a generation, as many generations as the budget allows.
problem = fopid.Problem(plant=args.plant, task="setpoint", max_sensitivity=args.max_sensitivity)
generations = max(1, args.budget // 40 - 1)
evaluated = 0


def costs(X):
    global evaluated
    evaluated += X.shape[1]
    return problem.evaluate(X.T)


found = differential_evolution(costs, problem.bounds, vectorized=True, updating="deferred", popsize=8,
                               maxiter=generations, seed=args.seed, polish=False, tol=0)

print("\n| optimiser | evaluations | IAE | Ms | phase margin deg |\n|---|---|---|---|---|")
for name, gains, cost, evaluations in [("fopid.tune (ea)", result.gains, result.cost, result.evaluations),
                                       ("scipy differential_evolution", dict(zip(problem.names, found.x)), found.fun,
                                        evaluated)]:
    margins = fopid.analyze(gains, plant=args.plant)["margins"]["continuous"]
    print(f"| {name} | {evaluations} | {cost:.6g} | {margins['max_sensitivity']:.4f} | "
          f"{margins['phase_margin_deg']:.1f} |")
if not result.feasible:
    raise SystemExit("no candidate met the constraint: raise --budget")
