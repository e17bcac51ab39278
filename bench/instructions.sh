#!/usr/bin/env bash
# Instruction counts (valgrind --tool=callgrind) of two fixed jobs, one thread: they do not depend
# on the machine's load, so builds can be compared on a busy machine.
#   batch40: `fopid_tune eval` of the 40 candidates of bench/jobs/batch40.jsonl as one batch line
#            (five scenarios, lock-step groups of 8: the EA's path), uniform over the paper's box
#            like an EA's first generation: about 40 % of them spin the robot faster than
#            12.5 rad/s;
#   near40:  40 candidates within 10 % of three optima (bench/jobs/near40.jsonl), like an EA's
#            later generations;
#   lone10:  the first 10 of batch40, one per line (one lane each: NLopt's path).
# valgrind 3.19 cannot run AVX-512, so BUILD is a profile build, e.g.
#   cmake -S . -B build-prof -DFOPID_NATIVE=OFF -DCMAKE_CXX_FLAGS="-march=x86-64-v3 -g"
#   cmake --build build-prof --target fopid_tune
# Usage: bench/instructions.sh BUILD [extra eval flags, e.g. --fractional gl_blocked]
set -euo pipefail
build=$1
shift
here=$(cd "$(dirname "$0")" && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for job in batch40 near40 lone10; do
  valgrind --tool=callgrind --callgrind-out-file="$out/$job.out" "$build/fopid_tune" eval --scenario all \
    --threads 1 "$@" < "$here/jobs/$job.jsonl" > "$out/$job.txt" 2> "$out/$job.log"
  count=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$out/$job.log")
  printf '%-8s %14s instructions   output md5 %s\n' "$job" "$count" "$(md5sum < "$out/$job.txt" | cut -c1-12)"
done
