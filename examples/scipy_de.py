#!/usr/bin/env python3
"""Tune the FOPID gains with SciPy's differential evolution, on fopid_tune's simulator.

SciPy proposes the candidates; `fopid_tune eval` simulates them. Each generation of the
population goes to fopid_tune as one batch line (a JSON array), so the simulations of a
generation run in parallel there, and the answers come back one JSON line per candidate.

    python3 examples/scipy_de.py --fopid-tune build/fopid_tune --maxiter 40 --popsize 8
    python3 examples/scipy_de.py --fopid-tune build/fopid_tune -- --scenario circle,line --tau-max 0.5

Flags after `--` (or unknown to this script) go to `fopid_tune eval`: --scenario, --criterion,
--fractional, --tau-max, ... as for `fopid_tune simulate`. Needs SciPy >= 1.9 (Debian:
apt-get install python3-scipy). Exit status 0 if the best point is no worse than the paper's
initial values, which are in the first population.
"""
import argparse
import json
import subprocess
import sys

import numpy as np
from scipy.optimize import differential_evolution

NAMES = ["Kp", "Ki", "Kd", "a", "b"]
PAPER_BOX = [(0.0, 20.0), (0.0, 5.0), (0.0, 10.0), (0.0, 1.0), (0.0, 1.0)]
PAPER_INITIAL = [1.0, 1.0, 1.0, 0.7, 0.1]


class FopidEval:
    """A running `fopid_tune eval`: one batch line out, one answer line per candidate back."""

    def __init__(self, program, eval_flags):
        self.process = subprocess.Popen([program, "eval", *eval_flags], stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, text=True, bufsize=1)
        self.evaluations = 0

    def costs(self, points):
        batch = [dict(zip(NAMES, (float(v) for v in p))) for p in points]
        self.process.stdin.write(json.dumps(batch) + "\n")
        self.process.stdin.flush()
        costs = []
        for _ in batch:
            line = self.process.stdout.readline()
            if not line:
                raise RuntimeError("fopid_tune eval ended early (see its message above)")
            answer = json.loads(line)
            if "error" in answer:
                raise RuntimeError("fopid_tune eval: " + answer["error"])
            costs.append(answer["cost"])
        self.evaluations += len(batch)
        return costs

    def close(self):
        self.process.stdin.close()
        return self.process.wait()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fopid-tune", default="build/fopid_tune", help="the fopid_tune program")
    parser.add_argument("--maxiter", type=int, default=40, help="generations of differential evolution")
    parser.add_argument("--popsize", type=int, default=8, help="population = popsize x 5 parameters")
    parser.add_argument("--seed", type=int, default=1)
    args, eval_flags = parser.parse_known_args()
    eval_flags = [f for f in eval_flags if f != "--"]

    evaluator = FopidEval(args.fopid_tune, eval_flags)
    initial_cost = evaluator.costs([PAPER_INITIAL])[0]
    # vectorized=True: SciPy hands over the whole population, shape (5, S), and wants S costs.
    result = differential_evolution(lambda x: np.array(evaluator.costs(np.asarray(x).T)),
                                    PAPER_BOX, x0=PAPER_INITIAL, maxiter=args.maxiter,
                                    popsize=args.popsize, seed=args.seed, polish=False,
                                    vectorized=True, updating="deferred")
    status = evaluator.close()
    best = dict(zip(NAMES, (float(v) for v in result.x)))
    print("best gains:", json.dumps(best))
    print("best cost: %.6g after %d evaluations (the paper's initial values: %.6g)"
          % (result.fun, evaluator.evaluations, initial_cost))
    return 0 if status == 0 and result.fun <= initial_cost else 1


if __name__ == "__main__":
    sys.exit(main())
