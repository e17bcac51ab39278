#!/usr/bin/env bash
# The bar of issue 13, item 5 on the paper's problem: does the NSGA-II front of `tune --objectives
# iae,effort` reach from within 5 % of the best IAE down to a quarter of that point's effort? One
# run per seed; per run one line: the front's size, its best IAE and how far above the best known
# it is, that point's effort, the least effort on the front, the best IAE among the points with at
# most a quarter of that effort, the knee, and the verdict; then how many seeds met the bar.
# Usage:
#   bench/pareto_front.sh [BUILD_DIR] [extra fopid_tune flags...]
# Environment: SEEDS (default 5), BUDGET (default 8000, per optimiser run), OPTIMIZER (default
# nsga2; ea,nsga2 starts nsga2 from the EA's best tracking), BEST_KNOWN (default 12.32467, the
# single-objective optimum of results/table1.json).
set -euo pipefail
build=${1:-build}
shift || true
tool="$build/fopid_tune"
seeds=${SEEDS:-5}
budget=${BUDGET:-8000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for seed in $(seq 1 "$seeds"); do
  "$tool" --scenario all --budget "$budget" --seed "$seed" --objectives iae,effort --optimizer "${OPTIMIZER:-nsga2}" --quiet \
    --out "$work/front-$seed.json" "$@" > /dev/null
done
python3 - "$work" "${BEST_KNOWN:-12.32467}" "$seeds" <<'EOF'
import json, sys
work, best_known, seeds = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
met = 0
for seed in range(1, seeds + 1):
    j = json.load(open(f"{work}/front-{seed}.json"))
    front = j["pareto"]
    if not front:
        print(f"seed {seed}: empty front")
        continue
    criterion = j["multi_objective"]["objectives"][0]
    first = front[0]["objectives"]
    quarter = first["effort"] / 4
    cheap = [p["objectives"] for p in front if p["objectives"]["effort"] <= quarter]
    gap = first[criterion] / best_known - 1
    ok = gap <= 0.05 and bool(cheap)
    met += ok
    knee = j["multi_objective"]["knee"]["objectives"]
    at_quarter = f"{cheap[0][criterion]:.4g}" if cheap else "none"
    print(f"seed {seed}: {len(front)} points of {j['multi_objective']['evaluated']} "
          f"({j['multi_objective']['diverged']} diverged); best {criterion} {first[criterion]:.5f} "
          f"({100 * gap:.2f} % above {best_known}) at effort {first['effort']:.4g}; least effort "
          f"{front[-1]['objectives']['effort']:.4g}; best {criterion} at effort <= {quarter:.4g}: {at_quarter}; "
          f"knee {criterion} {knee[criterion]:.4g}, effort {knee['effort']:.4g}; "
          f"{'meets' if ok else 'misses'} the bar; {j['runs'][0]['wall_seconds']:.1f} s")
print(f"{met} of {seeds} seeds meet the bar (budget {j['budget']} per run, {j['multi_objective']['evaluated']} evaluations in all)")
EOF
