#!/usr/bin/env bash
# Installs the dependencies, builds afmshell and runs the whole test suite (CTest).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
# AFM_PCH, AFM_UNITY_BUILD: the same code compiled with less CPU (docs/benchmarks.md, "CI time").
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DAFM_PCH=ON -DAFM_UNITY_BUILD=ON
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
