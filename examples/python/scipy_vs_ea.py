#!/usr/bin/python3
"""SciPy's differential evolution against our EA on the same problem and about the same budget.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/scipy_vs_ea.py --budget 4000

SciPy's DE gets the whole population in one call (vectorized=True): fopid.Problem.evaluate runs it
on every core without the GIL. Its budget is (maxiter + 1) x popsize x 5 evaluations.
"""
import argparse
import time

from scipy.optimize import differential_evolution

import fopid

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--budget", type=int, default=4000)
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--popsize", type=int, default=10, help="SciPy's popsize (x 5 candidates a generation)")
args = parser.parse_args()

start = time.perf_counter()
ea = fopid.tune(scenario="all", budget=args.budget, seed=args.seed)
ea_s = time.perf_counter() - start

problem = fopid.Problem(scenario="all")
population = args.popsize * 5
start = time.perf_counter()
de = differential_evolution(lambda X: problem.evaluate(X.T), problem.bounds, vectorized=True, updating="deferred",
                            popsize=args.popsize, maxiter=max(args.budget // population - 1, 1), seed=args.seed,
                            polish=False, tol=0, init="sobol")
de_s = time.perf_counter() - start
print("| optimiser | evaluations | best cost | seconds |")
print("|---|---|---|---|")
print(f"| fopid EA (tune) | {ea.evaluations} | {ea.cost:.6g} | {ea_s:.1f} |")
print(f"| scipy differential_evolution | {de.nfev * population} | {de.fun:.6g} | {de_s:.1f} |")
print("DE's gains:", dict(zip(problem.names, de.x.round(6))))
