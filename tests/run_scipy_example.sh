#!/bin/sh
# CTest example_scipy_de: runs examples/scipy_de.py for a tiny budget with the first python3 that
# has SciPy; exits 77 (reported by CTest as skipped) when there is none, or 1 where every
# dependency must be there (FOPID_REQUIRE_DEPENDENCIES=1: scripts/install-deps.sh installs
# python3-scipy).
# Usage: tests/run_scipy_example.sh FOPID_TUNE SCIPY_DE_PY
tool=$1
script=$2
for python in python3 /usr/bin/python3; do
  if command -v "$python" >/dev/null 2>&1 && "$python" -c "import scipy" >/dev/null 2>&1; then
    exec "$python" "$script" --fopid-tune "$tool" --maxiter 2 --popsize 2 -- --scenario circle,line
  fi
done
if [ "${FOPID_REQUIRE_DEPENDENCIES:-}" = 1 ]; then
  echo "failed: no python3 with SciPy found, which scripts/install-deps.sh installs (python3-scipy)"
  exit 1
fi
echo "skipped: no python3 with SciPy found (Debian: apt-get install python3-scipy)"
exit 77
