#!/usr/bin/env bash
# Installs the Debian packages the project needs, if any is missing (run as root, or with sudo).
set -euo pipefail
packages=(cmake make ninja-build ccache  # ccache: scripts/build.sh's compiler launcher
          g++ libeigen3-dev libnlopt-cxx-dev nlohmann-json3-dev libcli11-dev help2man groff-base
          libpagmo-dev
          libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox libfftw3-dev pkgconf
          zlib1g-dev  # the figure tests decode the PNGs
          libopenmpi-dev openmpi-bin  # MPI: mpirun -np N fopid_tune
          python3  # tests/independent/: the second implementation of docs/model.md
          python3-numpy python3-scipy  # tests/independent/plant_model.py; examples/scipy_de.py
          python3-dev pybind11-dev python3-pybind11 python3-pytest  # import fopid (python/) and tests/python/
          clang libclang-rt-dev libomp-dev)  # clang, its sanitizer runtimes and OpenMP: the fuzzer
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q "${missing[@]}"
