#!/usr/bin/env bash
# The main job from a fresh machine: install what is missing, build the program alone, and tune
# the paper's five scenarios with our EA (extra arguments go to fopid_tune, e.g. --optimizer all).
# The tests and benchmarks are built by scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh fopid_tune
build/fopid_tune --scenario all --budget 4000 --out results/tune.json "$@"
