#!/usr/bin/env bash
# libFuzzer on the parsers of everything a user or a network hands us:
#   scripts/fuzz.sh [TARGET[,TARGET...]|all] [SECONDS] [RUNS]
#     (default: all, 300 s per target; RUNS: also stop a target after that many executions)
# Targets run FUZZ_JOBS at a time (default: one per core), each fuzzer a single process.
# Builds build-fuzz/ with clang (-fsanitize=fuzzer-no-link,address,undefined on the whole
# project), then runs each target from its seeds (tests/fuzz/corpus/TARGET, plus the lines of
# config/examples/) for SECONDS. The growing corpus stays in fuzz-report/TARGET/corpus; a crash,
# leak, timeout or sanitizer report leaves its input in fuzz-report/TARGET/ and fails the run —
# copy it to tests/fuzz/regressions/TARGET/ once fixed (CTest replays that folder).
# Summary: fuzz-report/summary.txt (executions, seconds, corpus size, result per target).
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
seconds=${2:-300}
runs=${3:--1}
parallel=${FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}
bash scripts/install_deps.sh
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
start=$(date +%s)
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCONTACTFUSION_BUILD_FUZZERS=ON -DCONTACTFUSION_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  > build-fuzz.log 2>&1 || { tail -30 build-fuzz.log; exit 1; }
cmake --build build-fuzz -j "$(nproc 2>/dev/null || echo 2)" --target contactfusion_fuzzers >> build-fuzz.log 2>&1 ||
  { tail -50 build-fuzz.log; echo "fuzz: build failed (build-fuzz.log)" >&2; exit 1; }
echo "fuzz: built in $(( $(date +%s) - start )) s"
targets=$(cd build-fuzz/tests/fuzz && ls fuzz_* | sed 's/^fuzz_//')
[ "$which" = all ] || targets=$which
mkdir -p fuzz-report
export CYCLONEDDS_URI=file://$PWD/config/cyclonedds_loopback.xml
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# One target: its seeds, the fuzzer, its line in the summary; exit 1 on a finding.
run_target() {
  local t=$1 out=fuzz-report/$1
  mkdir -p "$out/corpus" "$out/seeds"
  cp tests/fuzz/corpus/"$t"/* "$out/seeds/" 2>/dev/null || true
  case $t in  # every line of the shipped examples is a seed too
    fuse_record) split -l 1 -a 4 config/examples/two_contacts.jsonl "$out/seeds/example_" ;;
    reading) split -l 1 -a 4 config/examples/readings.jsonl "$out/seeds/example_" ;;
  esac
  local log=$out/fuzz.log rc began
  began=$(date +%s)
  set +e
  (cd "$out" && ../../build-fuzz/tests/fuzz/fuzz_"$t" -max_total_time="$seconds" -runs="$runs" -timeout=10 -rss_limit_mb=2048 \
     -max_len=262144 -print_final_stats=1 corpus seeds) > "$log" 2>&1
  rc=$?
  set -e
  local execs took files result line
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  took=$(sed -n 's/^Done \([0-9]*\) runs in \([0-9]*\) second.*/\2/p' "$log" | tail -1)
  [ -n "$took" ] || took=$(( $(date +%s) - began ))  # a finding ends the run without "Done"
  files=$(ls "$out/corpus" | wc -l)
  if [ $rc -eq 0 ]; then result=ok; else result="FINDING (exit $rc; see $log)"; fi
  line="$t: ${execs:-?} executions in ${took} s, corpus $files inputs: $result"
  echo "fuzz: $line"
  echo "$(date -u +%F) $line" >> fuzz-report/summary.txt
  [ $rc -eq 0 ]
}

status=0
running=0
for t in ${targets//,/ }; do
  if [ ! -x build-fuzz/tests/fuzz/fuzz_"$t" ]; then echo "fuzz: no target '$t' (have: $(cd build-fuzz/tests/fuzz && ls fuzz_* | sed 's/^fuzz_//' | tr '\n' ' '))" >&2; exit 2; fi
  run_target "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then
    wait -n || status=1
    running=$((running - 1))
  fi
done
while [ "$running" -gt 0 ]; do
  wait -n || status=1
  running=$((running - 1))
done
exit $status
