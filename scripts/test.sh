#!/usr/bin/env bash
# Install what is missing, build, and run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
# CTest runs the GoogleTest suites, the independent checks and tests/python/ (pytest on the module
# `import fopid`: the entry python_module).
ctest --test-dir build --output-on-failure -j "$(nproc)"
