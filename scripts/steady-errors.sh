#!/usr/bin/env bash
# Largest |e_x|, |e_y| (m) and |e_theta| (rad) after a settling time, per scenario, from the CSV
# traces that `fopid_tune simulate --out DIR` writes. Usage: scripts/steady-errors.sh DIR [T_s=20]
set -euo pipefail
dir=$1
settle=${2:-20}
echo "| scenario | max abs e_x (m) | max abs e_y (m) | max abs e_theta (rad) |"
echo "|---|---|---|---|"
for id in circle s_shape lemniscate line line_disturbed; do
  [ -f "$dir/$id.csv" ] || continue
  awk -F, -v id="$id" -v settle="$settle" '
    NR > 1 && $1 >= settle {
      for (i = 8; i <= 10; i++) { a = ($i < 0 ? -$i : $i); if (a > m[i]) m[i] = a }
    }
    END { printf "| %s | %.4f | %.4f | %.4f |\n", id, m[8], m[9], m[10] }' "$dir/$id.csv"
done
