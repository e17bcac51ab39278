#!/usr/bin/env bash
# Each optimiser on the same problem, budget and seeds 1-11: median best cost, median evaluations
# to reach within 0.1 % and 0.01 % of the best known cost (fixed target), and median best cost
# after 500, 1000, 2000 and 4000 evaluations (fixed budget). Usage:
#   bench/compare_optimizers.sh [BUILD_DIR] [extra fopid_tune flags...]
# Environment: OPTIMIZERS (default: every optimiser), SEEDS (default 11), BUDGET (default 4000),
# BEST_KNOWN (default: the best final cost over all these runs; for the paper's problem without a
# torque limit, the committed results/study/optimizers.json has 12.324668032794214).
# A run that never reaches a target counts as never (the median is "never" when more than half do
# not). Prints one line per optimiser, then the best known cost used.
set -euo pipefail
build=${1:-build}
shift || true
tool="$build/fopid_tune"
optimizers=${OPTIMIZERS:-"ea crs2 isres esch neldermead sbplx cmaes xnes pso sade de1220 gaco nsga2 random"}
seeds=${SEEDS:-11}
budget=${BUDGET:-4000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for optimizer in $optimizers; do
  for seed in $(seq 1 "$seeds"); do
    "$tool" --scenario all --budget "$budget" --optimizer "$optimizer" --seed "$seed" --quiet \
      --out "$work/$optimizer-$seed.json" "$@" > /dev/null
  done
done
python3 - "$work" "$budget" "${BEST_KNOWN:-}" $optimizers <<'EOF'
import glob, json, math, statistics, sys
work, budget, best_known, optimizers = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4:]
runs = {o: [json.load(open(f))["runs"][0] for f in sorted(glob.glob(f"{work}/{o}-*.json"))]
        for o in optimizers}
best = float(best_known) if best_known else min(r["best_cost"] for rs in runs.values() for r in rs)

def reached(run, target):
    for h in run["history"]:
        if h["best_cost"] <= target:
            return h["evaluation"]
    return math.inf

def best_at(run, evaluations):
    cost = math.inf
    for h in run["history"]:
        if h["evaluation"] <= evaluations:
            cost = h["best_cost"]
    return cost

def median(values):
    m = statistics.median(values)
    return "never" if m == math.inf else f"{m:.0f}"

budgets = [b for b in (500, 1000, 2000, 4000) if b <= budget]
print(f"{'optimizer':<11} {'final':>12} {'to 1e-3':>8} {'to 1e-4':>8} " +
      " ".join(f"{'at ' + str(b):>12}" for b in budgets))
for o in optimizers:
    rs = runs[o]
    final = statistics.median(r["best_cost"] for r in rs)
    line = f"{o:<11} {final:12.6f} {median([reached(r, best * 1.001) for r in rs]):>8} "
    line += f"{median([reached(r, best * 1.0001) for r in rs]):>8} "
    line += " ".join(f"{statistics.median(best_at(r, b) for r in rs):12.6f}" for b in budgets)
    print(line)
print(f"best known {best!r} ({'given' if best_known else 'best over these runs'})")
EOF
