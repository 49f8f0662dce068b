#!/usr/bin/env bash
# Fuzz the input readers with libFuzzer (clang, ASan + UBSan): the case parser,
# the CSV and the .mat record readers, each for SECONDS (default 60) from the
# seed corpus (cases/, fuzz/corpus/NAME/).  Exits non-zero on a finding and
# says where the input is: copy it into fuzz/corpus/NAME/ (its replay test then
# keeps it fixed) and fix the reader.  Prints each fuzzer's figures.
#   bash scripts/fuzz.sh [SECONDS] [case csv mat]
#   bash scripts/fuzz.sh --ci      (what CI runs: seed 1 and a fixed number of
#                                    runs per harness, capped at 150 s each, so
#                                    that CI finds exactly what this machine
#                                    finds with the same command)
set -euo pipefail
cd "$(dirname "$0")/.."
ci=0
if [ "${1:-}" = --ci ]; then ci=1; shift; set -- 150 "$@"; fi
secs=${1:-60}
shift || true
names=${*:-case csv mat}
declare -A ci_runs=([case]=600000 [csv]=600000 [mat]=250000)
command -v clang >/dev/null || { echo "fuzz: clang is needed (scripts/setup.sh installs it)"; exit 2; }
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWR_FUZZ=ON -DWR_SANITIZE=ON \
  -DWR_WERROR=ON >/dev/null
cmake --build build-fuzz -j2 --target fuzz_case fuzz_csv fuzz_mat >/dev/null
mkdir -p build-fuzz/findings
status=0
for name in $names; do
  work=build-fuzz/corpus-$name
  rm -rf "$work" && mkdir -p "$work"
  cp fuzz/corpus/$name/* "$work"/
  [ "$name" = case ] && cp cases/*.yaml "$work"/
  log=build-fuzz/fuzz_$name.log
  extra=()
  [ $ci = 1 ] && extra=(-seed=1 -runs="${ci_runs[$name]}")
  set +e
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ./build-fuzz/fuzz_$name "$work" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 "${extra[@]}" \
    -print_final_stats=1 -artifact_prefix=build-fuzz/findings/$name- >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  units=$(ls "$work" | wc -l)
  # edges of the reader's own file that the final corpus reaches
  src=case.c; [ "$name" = case ] || src=record.c
  filecov=$(./build-fuzz/fuzz_$name -runs=0 -print_coverage=1 "$work" 2>&1 |
    awk -v f="/src/$src:" '/_FUNC: / && index($0, f) { split($5, e, "/"); c += e[1]; t += e[2] }
                             END { if (t) printf "%s %d/%d edges (%.0f%%)", substr(f, 6, length(f) - 6), c, t, 100 * c / t }')
  if [ $rc -ne 0 ]; then
    echo "fuzz $name: FINDING (exit $rc) after $execs runs; the input: $(ls build-fuzz/findings/$name-* 2>/dev/null | head -1)"
    grep -m5 -E 'ERROR|SUMMARY|runtime error' "$log" || tail -20 "$log"
    status=1
  else
    echo "fuzz $name: $execs runs (at most ${secs} s$([ $ci = 1 ] && echo ", seed 1")), $cov edges covered ($ft features), corpus $units inputs, $filecov: no finding"
  fi
done
exit $status
