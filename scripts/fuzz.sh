#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan + libFuzzer) into build-fuzz/
# and runs each for a fixed number of executions, then prints one summary line per target.
#
#   scripts/fuzz.sh [EXECUTIONS] [TARGET...]     (default: 1000000 executions, every target)
#
# Environment: FUZZ_MAX_TIME (s, default 1800) bounds each target's run (-max_total_time, a
# safety bound: a run that hits it reports fewer executions than asked); FUZZ_TIMEOUT (s,
# default 10) is the time one input may take before libFuzzer calls it a hang (-timeout);
# FUZZ_BUILD (default build-fuzz) is the build tree, FUZZ_JOBS (default 2) the build's -j;
# FUZZ_FLAGS (default -use_value_profile=1) are more libFuzzer flags.
# Seeds: fuzz/seeds/<name>/, plus cases/*.toml for the case-file target and tests/data/ for
# the CSV and importer targets. Inputs that grow the coverage are kept in
# $FUZZ_BUILD/corpus/<target>/ (reused by the next run); crashes, leaks and hangs are saved in
# $FUZZ_BUILD/artifacts/<target>/ and make the script exit 1.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$PWD
runs=${1:-1000000}
[ $# -gt 0 ] && shift
runs=$(printf '%.0f' "$runs") # accepts 1e6
build=${FUZZ_BUILD:-build-fuzz}
max_time=${FUZZ_MAX_TIME:-1800}
timeout=${FUZZ_TIMEOUT:-10}
jobs=${FUZZ_JOBS:-2}

if [ -z "${FUZZ_NO_BUILD:-}" ]; then
  mkdir -p "$build"
  cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAFM_FUZZ=ON -DAFM_SANITIZE=ON \
    -DAFM_BUILD_TESTS=OFF -DAFM_BUILD_BENCH=OFF >"$build/configure.log" 2>&1 ||
    { cat "$build/configure.log"; exit 2; }
  cmake --build "$build" -j"$jobs" --target fuzz_targets || exit 2
fi

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then # every target built: fuzz/fuzz_*.cpp and fuzz_import_<format>
  for f in "$build"/fuzz/fuzz_*; do [ -x "$f" ] && [ -f "$f" ] && targets+=("$(basename "$f")"); done
fi

# Seed folders of a target: fuzz/seeds/<name>/ and the repository's own files of that kind.
seeds_of() {
  local name=${1#fuzz_} dirs=()
  [ -d "fuzz/seeds/$name" ] && dirs+=("fuzz/seeds/$name")
  case $name in
    case_file) dirs+=(cases) ;;
    units) ;;
    *) [ -d "tests/data" ] && dirs+=(tests/data) ;;
  esac
  echo "${dirs[@]}"
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
status=0
summary=()
for t in "${targets[@]}"; do
  bin="$build/fuzz/$t"
  [ -x "$bin" ] || { echo "fuzz.sh: no target $bin"; status=2; continue; }
  corpus="$build/corpus/$t" artifacts="$build/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  dict=()
  [ -f "fuzz/${t#fuzz_}.dict" ] && dict=(-dict="fuzz/${t#fuzz_}.dict")
  log="$build/$t.log"
  before=$(find "$artifacts" -type f | wc -l)
  start=$(date +%s.%N)
  # shellcheck disable=SC2046
  "$bin" -runs="$runs" -max_total_time="$max_time" -timeout="$timeout" -rss_limit_mb=2048 \
    -max_len=8192 -print_final_stats=1 -artifact_prefix="$root/$artifacts/" "${dict[@]}" \
    ${FUZZ_FLAGS--use_value_profile=1} \
    "$corpus" $(seeds_of "$t") >"$log" 2>&1
  rc=$?
  end=$(date +%s.%N)
  secs=$(echo "$end - $start" | bc)
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  found=$(( $(find "$artifacts" -type f | wc -l) - before ))
  kinds=$(grep -oE 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer): [a-z-]+|runtime error|FUZZ_CHECK failed|ALARM: working on the last Unit for' "$log" | sort -u | tr '\n' ';')
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  line=$(printf '%-22s rc=%-3s executions=%-9s time=%6.1fs  new artifacts=%s  corpus=%s files  %s  peak_rss=%sMB %s' \
    "$t" "$rc" "${execs:-?}" "$secs" "$found" "$(find "$corpus" -type f | wc -l)" "${cov:-}" \
    "${rss:-?}" "${kinds:+ findings: $kinds}")
  echo "$line"
  summary+=("$line")
  if [ "$rc" -ne 0 ] || [ "$found" -gt 0 ]; then
    status=1
    echo "  see $log; artifacts in $artifacts/"
    grep -m5 -E 'FUZZ_CHECK|ERROR:|runtime error|Test unit written' "$log" | sed 's/^/  /'
  fi
done
echo
echo "fuzz.sh summary ($runs executions asked per target, -max_total_time=$max_time s, -timeout=$timeout s, $(date -u +%FT%TZ), commit $(git rev-parse --short HEAD 2>/dev/null)):"
printf '%s\n' "${summary[@]}"
exit $status
