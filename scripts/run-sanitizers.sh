#!/usr/bin/env bash
# The sanitizer suite: builds afmshell, the fast (unit-labelled) tests and the libFuzzer
# targets with AddressSanitizer + UndefinedBehaviorSanitizer (clang, -O1 -gline-tables-only,
# assertions on) into build-asan/ (SANITIZE_BUILD), runs `ctest -L unit` under them, then a smoke run of every fuzz target
# (FUZZ_SMOKE_RUNS executions each, default 10000, at most FUZZ_SMOKE_MAX_TIME = 60 s each).
# Any sanitizer report fails the run (UBSan does not recover; LeakSanitizer is on). .ci/run calls it after scripts/run-tests.sh.
#
#   scripts/run-sanitizers.sh [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
t0=$(date +%s)
build=${SANITIZE_BUILD:-build-asan}
jobs=${SANITIZE_JOBS:-$(nproc)}
[ "$jobs" -gt 2 ] && jobs=2

# -gline-tables-only: the reports' stack traces keep function, file and line, without the
# full debug info (types, variables) that made the objects 2-3x larger and every link slower.
# Only the fast tests: the test files tests/CMakeLists.txt labels "unit" (file names without
# slow|curve|paper), linked into one executable, unit_tests (AFM_UNIT_TESTS_ONE_EXECUTABLE:
# the same CTest tests, one instrumented link instead of one per file); the slow curve tests
# are not even built here. CI time: docs/benchmarks.md ("CI time").
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Asan \
  -DCMAKE_CXX_FLAGS_ASAN="-O1 -gline-tables-only" -DAFM_SANITIZE=ON -DAFM_FUZZ=ON \
  -DAFM_BUILD_TESTS=ON -DAFM_BUILD_BENCH=OFF -DAFM_UNIT_TESTS_ONE_EXECUTABLE=ON \
  -DAFM_PCH=ON -DAFM_UNITY_BUILD=ON >/dev/null
cmake --build "$build" -j"$jobs" --target afmshell fuzz_targets unit_tests
t1=$(date +%s)

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
# The four unit tests that take 30-160 s each under the sanitizers (two whole crosschecks, the
# contact-point statistics over 60 seeds) are left to scripts/run-tests.sh, to keep this within
# the CI budget; SANITIZE_CTEST_EXCLUDE="" runs them too.
exclude=${SANITIZE_CTEST_EXCLUDE-Crosscheck.ShootingAndFemAgreeOnShortDefinity|Crosscheck.AgainstPerturbedCsvFindsWhereTheyPart|ContactPoint.ZeroForceUncertaintyOverSeeds|ContactPoint.StatedUncertaintyOverSeeds}
ctest --test-dir "$build" -L unit ${exclude:+-E "$exclude"} --output-on-failure -j"$jobs" "$@"
t2=$(date +%s)

fuzz_rc=0
FUZZ_BUILD=$build FUZZ_NO_BUILD=1 FUZZ_MAX_TIME=${FUZZ_SMOKE_MAX_TIME:-60} \
  bash scripts/fuzz.sh "${FUZZ_SMOKE_RUNS:-10000}" || fuzz_rc=$?
t3=$(date +%s)
echo "run-sanitizers: build $((t1 - t0)) s, ctest -L unit $((t2 - t1)) s, fuzz smoke $((t3 - t2)) s, total $((t3 - t0)) s"
echo "run-sanitizers: CPU time (user, system) of the script, then of everything it ran:"; times
[ "$fuzz_rc" -eq 0 ] || { echo "run-sanitizers: a fuzz target found something (above)"; exit 1; }
