#!/usr/bin/env bash
# Installs afmshell's build and run dependencies from Debian's packages.
# Idempotent: when everything is present it only checks and returns.
set -euo pipefail
pkgs=(build-essential cmake pkg-config
      libsundials-dev libeigen3-dev libboost-dev libgsl-dev
      libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libzip-dev python3-matplotlib python3-numpy
      # the Python module (python/, docs/python.md) and its pytest suite
      pybind11-dev python3-pybind11 python3-pytest
      # libzip's CMake package names its tools' binaries, and find_package(libzip) fails
      # without them (Debian 12 packages them apart from libzip-dev)
      zipcmp zipmerge ziptool
      # MPI: `afmshell sweep` under mpirun (docs/sweeps.md) and its test (test_sweep_mpi_slow)
      openmpi-bin libopenmpi-dev
      # clang and its compiler-rt (only recommended by clang, so named): the sanitizer
      # suite and the libFuzzer targets (scripts/run-sanitizers.sh, scripts/fuzz.sh)
      clang libclang-rt-14-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
