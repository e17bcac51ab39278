#!/usr/bin/env bash
# Configures and builds the project (Release) into build/: with Ninja and ccache when they are
# installed (scripts/install-deps.sh installs both), unless build/ was configured before (its
# generator stays).
set -euo pipefail
cd "$(dirname "$0")/.."
options=()
if [ ! -f build/CMakeCache.txt ] && command -v ninja > /dev/null; then options+=(-G Ninja); fi
if command -v ccache > /dev/null; then options+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${options[@]}" > /dev/null
cmake --build build -j "$(nproc)"
