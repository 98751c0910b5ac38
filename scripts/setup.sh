#!/usr/bin/env bash
# Installs the Debian 12 packages cgc needs (only those missing), then configures and builds.
# libopenblas0-serial replaces the reference BLAS under PETSc/MUMPS (twice as fast factorisations;
# serial, so two MPI ranks on two cores do not oversubscribe them with threads).
# Usage: scripts/setup.sh [build-dir]   (default: build)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}

packages=(build-essential cmake ninja-build pkg-config
          petsc-dev libeigen3-dev libgsl-dev libhdf5-openmpi-dev libmetis-dev catch2
          openmpi-bin libopenmpi-dev
          libopenblas0-serial
          python3 python3-numpy python3-matplotlib python3-h5py hyperfine)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd=sudo
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCGC_WERROR=ON
cmake --build "$build" --parallel 2
