#!/usr/bin/env bash
# The whole CTest suite under a sanitizer, in a build folder of its own:
#   scripts/check.sh asan    AddressSanitizer + UndefinedBehaviorSanitizer (GCC)
#   scripts/check.sh ubsan   UndefinedBehaviorSanitizer alone
#   scripts/check.sh tsan    ThreadSanitizer (the threaded parts: validation jobs, the server)
#   scripts/check.sh KIND fast   the same without the multi-process scripts (serve + simrobot
#                                pairs, Fast DDS interop) and with the experiments' reduced runs
#                                (grasp, surprise, validation runner: 13-18 min each here) in
#                                place of one trial / one touch per case through their commands
#                                (sanitizer.* in tests/CMakeLists.txt; validate's is cli.validate_*)
#   scripts/check.sh tsan threads    only the binaries with threads of their own — the server
#                                (fusion, depth and client threads), the validation's jobs, the
#                                service's depth preparer — built and run directly
# Any report fails the run (halt_on_error). allocation_tests replace malloc to count
# allocations, which fights the sanitizers' allocators: left out here, said so.
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-asan}
scope=${2:-all}
case "$scope" in all|fast|threads) ;; *) echo "check: expected all, fast or threads, got '$scope'" >&2; exit 2 ;; esac
threaded="server_tests validation_tests prediction_tests"
# -Wno-maybe-uninitialized: with the sanitizers' instrumentation GCC 12 reports libstdc++'s own
# <regex> and <functional> internals as maybe-uninitialized (all in /usr/include, none in ours);
# the normal build keeps the warning and has none.
case "$kind" in
  asan) flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -Wno-maybe-uninitialized" ;;
  ubsan) flags="-fsanitize=undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -Wno-maybe-uninitialized" ;;
  tsan) flags="-fsanitize=thread -fno-omit-frame-pointer" ;;
  *) echo "check: expected asan, ubsan or tsan, got '$kind'" >&2; exit 2 ;;
esac
bash scripts/install_deps.sh
dir=build-$kind
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
# -O1 -g1: half the compile time of -O2 -g (a TU with Eigen and FCL: 35 s against 13), line
# tables enough for the sanitizers' stack traces.
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONTACTFUSION_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" \
  -DCMAKE_SHARED_LINKER_FLAGS="$flags" > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
targets=""
[ "$scope" = threads ] && targets="--target $threaded"
# shellcheck disable=SC2086
cmake --build "$dir" -j "$jobs" $targets >> "$dir.log" 2>&1 || { tail -50 "$dir.log"; echo "check: build failed ($dir.log)" >&2; exit 1; }
built=$(date +%s)
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp  # urdfdom's own leak on malformed URDF, said there
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/tsan.supp  # Cyclone DDS uninstrumented, said there
echo "check: $kind: allocation_tests are not built (they replace malloc, as the sanitizer does); install.downstream is left out (a project built without the sanitizer cannot link its libraries)"
if [ "$scope" = threads ]; then
  export CYCLONEDDS_URI=file://$PWD/config/cyclonedds_loopback.xml
  for t in $threaded; do
    echo "check: $kind: $t"
    "$dir/tests/$t" --gtest_brief=1
  done
  end=$(date +%s)
  echo "check: $kind $scope: ok (build $((built - start)) s, tests $((end - built)) s)"
  exit 0
fi
exclude="install.downstream"
if [ "$scope" = fast ]; then
  exclude="$exclude|^server\.|^interop\.|^GraspExperimentTest\.|^SurpriseExperimentTest\.|^ValidationRunner\.ReducedScenario"
  echo "check: $kind fast: the multi-process server and interop scripts are left out (each of their processes instrumented, they exceed their timeouts);"
  echo "check: $kind fast: the experiments' reduced runs too, their commands run once on the smallest scenarios instead (sanitizer.*, cli.validate_*)"
fi
(cd "$dir" && ctest --output-on-failure -j "$jobs" -E "$exclude" --timeout 1200)
end=$(date +%s)
echo "check: $kind $scope: ok (build $((built - start)) s, tests $((end - built)) s)"
