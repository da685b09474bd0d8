#!/usr/bin/env bash
# Installs the dependencies, builds afmshell and runs the default case (the Definity
# microbubble of Fig. 7): prints a summary, writes out/definity/{curve.csv,metadata.json,
# shapes/,curve.png}.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
# The same configuration as scripts/run-tests.sh, so that running both compiles afm_core once.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DAFM_PCH=ON -DAFM_UNITY_BUILD=ON
cmake --build build -j"$(nproc)" --target afmshell
# The Python module too where pybind11 was found (docs/python.md), so `import afmshell` works
# after this script as after the tests' build.
targets=$(cmake --build build --target help)   # whole, so that grep -q cannot break the pipe
if grep -q '_afmshell' <<<"$targets"; then
  cmake --build build -j"$(nproc)" --target _afmshell
fi
build/afmshell curve cases/definity_fig7.toml --out out/definity
