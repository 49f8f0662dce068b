#!/usr/bin/env bash
# The sweep's scale benchmark (issue 15; docs/sweep.md "Scale"): runs per
# second on 1 and 2 threads and on MPI ranks (when build-mpi/winkrock
# exists: cmake -S . -B build-mpi -DWR_MPI=ON), the master's own work per
# message, and from it where one master saturates.  Prints numbers; asserts
# nothing (a benchmark, not a test).
#   bash scripts/sweep_bench.sh [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/sweep-bench}"
mkdir -p "$out"
root="$PWD"
# rigid runs (milliseconds each) and Winkler runs (about a second each), under
# the two bundled records: record_spec FILE MODELS SCALES DURATION
record_spec() {
  printf 'case: %s/cases/system1_free_3pct.yaml\nmodels: [%s]\nrecords: [%s/cases/ground/elCentro.AT2, %s/cases/ground/ARL360.at2]\nscales: %s\nduration: %s\n' \
    "$root" "$2" "$root" "$root" "$3" "$4" > "$1"
}
record_spec "$out/rigid.yaml" "srm, srm-linear, mfrm" 0.2:4:100 20
record_spec "$out/winkler.yaml" winkler 0.5:2:6 8
# 2000 runs of almost nothing: the cost of handing a run out
cat > "$out/trivial.yaml" <<SPEC
case: $root/cases/system1_free_3pct.yaml
models: [srm]
duration: 0.001
samples: 2000
vary:
  initial.drift: 0.001:0.03
metrics: [max_theta]
SPEC
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
calc() { awk "BEGIN { print $1 }"; }
timed() { # label, command...: wall seconds (median of 3)
  local label="$1"; shift
  local ts=()
  for _ in 1 2 3; do
    local t0 t1
    t0=$(date +%s.%N); "$@" > "$out/last.log" 2>&1; t1=$(date +%s.%N)
    ts+=("$(calc "$t1 - $t0")")
  done
  printf '%s\n' "${ts[@]}" | sort -n | sed -n 2p
}
for spec in rigid winkler; do
  n=$(./build/winkrock sweep "$out/$spec.yaml" --out "$out/count" --jobs 2 | grep -o '[0-9]* runs (' | grep -o '[0-9]*')
  for j in 1 2; do
    w=$(timed "$spec jobs $j" ./build/winkrock sweep "$out/$spec.yaml" --out "$out/$spec-j$j" --jobs "$j")
    printf 'sweep bench: %-7s %4d runs, --jobs %d: %7.2f s wall, %7.1f runs/s\n' "$spec" "$n" "$j" "$w" "$(calc "$n / $w")"
  done
  if [ -x build-mpi/winkrock ]; then
    for np in 2 3; do
      w=$(timed "$spec np $np" mpirun -np "$np" --oversubscribe --mca mpi_yield_when_idle 1 --mca btl self,vader \
            build-mpi/winkrock sweep "$out/$spec.yaml" --out "$out/$spec-np$np")
      printf 'sweep bench: %-7s %4d runs, mpirun -np %d: %6.2f s wall, %7.1f runs/s (MPI start-up included)\n' \
        "$spec" "$n" "$np" "$w" "$(calc "$n / $w")"
    done
  fi
done
if [ -x build-mpi/winkrock ]; then
  for btl in vader tcp; do
    extra=(--mca btl "self,$btl"); [ "$btl" = tcp ] && extra+=(--mca btl_tcp_if_include lo)
    c=$(for _ in 1 2 3; do mpirun -np 2 "${extra[@]}" build-mpi/winkrock sweep "$out/trivial.yaml" --out "$out/trivial-$btl" |
          grep -o '[0-9.]* us of its own work' | grep -o '^[0-9.]*'; done | sort -n | sed -n 2p)
    printf 'sweep bench: master, %s: %.1f us of its own work per run handed out (median of 3, 2000 trivial runs)\n' "$btl" "$c"
    for T in 0.05 5; do
      printf 'sweep bench:   runs of %4s s: one master saturates at ~%.0f workers; at 1000 workers it is %.2f%% busy\n' \
        "$T" "$(calc "$T / ($c * 1e-6)")" "$(calc "100 * 1000 * $c * 1e-6 / $T")"
    done
  done
fi
