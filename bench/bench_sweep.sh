#!/bin/sh
# Points per second of `afmshell sweep` against the thread count (docs/benchmarks.md, issue 14):
# the same small grid (Definity, kb_hat x PA_hat, short curves) with 1, 2, ... threads into fresh
# folders, the wall time of each, and a check that the tables are byte-identical.
#   bench/bench_sweep.sh [AFMSHELL] [THREADS...]     (default build/afmshell, threads 1 2)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/afmshell}
[ $# -gt 0 ] && shift
threads=${*:-1 2}
out=${TMPDIR:-/tmp}/bench_sweep_$$
mkdir -p "$out"
grid="--vary kb_hat=1e-4:1e-3:4:log --vary PA_hat=0.1:1.1:3"
echo "bench_sweep: $(nproc) hardware threads; 12 points (kb_hat 4 x PA_hat 3), Definity to 200 nm, 10 points per curve, odeint"
first=$(echo $threads | cut -d' ' -f1)
for t in $threads; do
  /usr/bin/time -f "%e %U %S" -o "$out/time$t" "$bin" sweep "$here/cases/definity_fig7.toml" $grid --points 10 \
    --integrator odeint --max-deformation 200nm --threads "$t" -q -o "$out/t$t" || [ $? -eq 3 ]
  awk -v t="$t" '{ printf "  %d thread(s): %.2f s wall, %.2f s cpu, %.2f points/s\n", t, $1, $2 + $3, 12 / $1 }' "$out/time$t"
  cmp -s "$out/t$first/sweep.csv" "$out/t$t/sweep.csv" || echo "  sweep.csv DIFFERS from the $first-thread run's"
done
echo "  load average before the last run: $(cut -d' ' -f1-3 /proc/loadavg)"
rm -rf "$out"
