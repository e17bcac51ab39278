#!/usr/bin/env bash
# Configures and builds the project (Release) into build/: the targets named (e.g. fopid_tune),
# or everything without arguments. Ninja when it is installed, ccache when it is; the build's
# own output goes to build/build.log and is shown only if the build fails.
set -euo pipefail
cd "$(dirname "$0")/.."
configure=(-S . -B build -DCMAKE_BUILD_TYPE=Release)
# A build/ configured before keeps its generator (CMake refuses to change it).
if [ ! -f build/CMakeCache.txt ] && command -v ninja > /dev/null; then configure+=(-G Ninja); fi
if command -v ccache > /dev/null; then configure+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
targets=()
for target in "$@"; do targets+=(--target "$target"); done
echo "building ${*:-everything} (Release, log in build/build.log)"
mkdir -p build
if ! { cmake "${configure[@]}" && cmake --build build -j "$(nproc)" "${targets[@]}"; } > build/build.log 2>&1; then
  tail -n 40 build/build.log >&2
  echo "scripts/build.sh: the build failed; its whole log is build/build.log" >&2
  exit 1
fi
