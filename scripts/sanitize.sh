#!/usr/bin/env bash
# ASan + UBSan over our code, and the core's libFuzzer target (issue 6):
#   1. build/asan: the project against VTK 9.2 (RelWithDebInfo, Python
#      wrapping and the ParaView plugin off) with
#      -DBVHV_SANITIZE=address,undefined,float-cast-overflow (our targets
#      only; GCC's "undefined" leaves float-to-int overflow out, Clang's has it);
#      CTest runs every core GoogleTest suite and the plain fuzz driver
#      and the GLSL OSMesa test, then the mapper tests (TestLossless on a
#      reduced scene set, TestRegressionImages) under Xvfb; leak detection is
#      on everywhere, Testing/Sanitizers/lsan.supp names the third-party
#      leaks left out (OSMesa's only);
#      then build/tsan: TestParallel and the threads-meet cases of
#      TestStiffCases (the cost model's background choice, the thread
#      loops) under ThreadSanitizer, Testing/Sanitizers/tsan.supp naming
#      Mesa's own races;
#   2. build/fuzz: Testing/Fuzz configured on its own with clang++-14
#      (-fsanitize=fuzzer,address,undefined), run for a fixed time; prints
#      libFuzzer's number of executed units.
# UBSan halts on the first error (compiled -fno-sanitize-recover=undefined,
# and halt_on_error=1); any sanitizer report fails the test it occurs in.
#   scripts/sanitize.sh [--fuzz-seconds N] [--no-fuzz] [--no-tests]
# Needs scripts/setup.sh to have run (clang-14, libclang-rt-14-dev, VTK).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
fuzz_seconds=120
do_fuzz=1
do_tests=1
while [ $# -gt 0 ]; do
  case "$1" in
    --fuzz-seconds) fuzz_seconds=${2:?}; shift ;;
    --no-fuzz) do_fuzz=0 ;;
    --no-tests) do_tests=0 ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "sanitize.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
# shellcheck disable=SC1091
source "$repo/.deps/vtk-dirs.env"
T0=$SECONDS
log() { printf '[sanitize %4ds] %s\n' "$((SECONDS - T0))" "$*"; }
jobs=${BVHV_JOBS:-2}

export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$repo/Testing/Sanitizers/lsan.supp:print_suppressions=0"
status=0

if [ "$do_tests" = 1 ]; then
  log "configure + build build/asan (gcc, address,undefined,float-cast-overflow)"
  cmake -S "$repo" -B "$repo/build/asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DVTK_DIR="$VTK92_DIR" -DBVHV_DATA_DIR="$repo/data" -DPython3_EXECUTABLE="$PYTHON3_EXECUTABLE" \
    -DBVHV_SANITIZE=address,undefined,float-cast-overflow -DBVHV_WRAP_PYTHON=OFF \
    -DBVHV_BUILD_PARAVIEW_PLUGIN=OFF -DBVHV_FUZZ_CASES=10000 > "$repo/build/asan-configure.log" 2>&1 \
    || { tail -30 "$repo/build/asan-configure.log" >&2; exit 1; }
  cmake --build "$repo/build/asan" -j "$jobs"
  # TestLossless: 4 of its 14 scenes per volume (composite shaded and
  # jittered from inside, MIP parallel, isosurface from inside with a long
  # step, average parallel), a third of the time.
  export BVHV_LOSSLESS_SCENES="0,1,1,1,0,1.3;1,0,0,0,1,1.0;5,0,0,1,0,2.5;3,0,0,0,1,1.0"
  # Python and package tests are left out: their consumers (python3, an
  # outside CMake project) are not instrumented.
  log "ctest in build/asan: core, fuzz, GLSL (leak checks on)"
  (cd "$repo/build/asan" && ctest --output-on-failure -j "$jobs" -LE 'python|package|rendering') || status=1
  # The mapper tests render through GLX: libGLX_mesa dlclose()s the DRI
  # driver at exit, and LeakSanitizer then cannot see the driver's globals,
  # which hold two 56-byte blocks (reported with <unknown module> frames even
  # for the stock VTK mapper alone). Preloading the driver keeps it mapped, so
  # the leak check stays on for VTK, Mesa and our mapper alike (the ASan
  # runtime has to come first in the list).
  preload="$(gcc -print-file-name=libasan.so)"
  dri=/usr/lib/$(gcc -print-multiarch)/dri/swrast_dri.so
  [ -f "$dri" ] && preload="$preload $dri"
  log "ctest in build/asan: mapper tests under Xvfb (LD_PRELOAD=$preload)"
  # (-noreset: see scripts/test.sh)
  (cd "$repo/build/asan" && xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" env LD_PRELOAD="$preload" \
    ctest --output-on-failure -j "$jobs" -L rendering -LE 'python|package') || status=1
  log "sanitizer tests: $([ $status = 0 ] && echo passed || echo FAILED)"

  # ThreadSanitizer over the tests whose threads meet: the core's thread
  # loop and the cost model's background choice (Lifecycle.Background*:
  # edits, data and settings changes and the mapper's deletion meeting a
  # running worker; Lifecycle.CostModel*: the renderer copying the state a
  # worker's choice left). Only these targets are built (TSan and ASan do not mix).
  log "configure + build build/tsan (gcc, thread): TestStiffCases, TestParallel"
  cmake -S "$repo" -B "$repo/build/tsan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DVTK_DIR="$VTK92_DIR" -DBVHV_DATA_DIR="$repo/data" -DPython3_EXECUTABLE="$PYTHON3_EXECUTABLE" \
    -DBVHV_SANITIZE=thread -DBVHV_WRAP_PYTHON=OFF -DBVHV_BUILD_PARAVIEW_PLUGIN=OFF \
    > "$repo/build/tsan-configure.log" 2>&1 || { tail -30 "$repo/build/tsan-configure.log" >&2; exit 1; }
  cmake --build "$repo/build/tsan" -j "$jobs" --target TestStiffCases TestParallel
  tsan_status=0
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$repo/Testing/Sanitizers/tsan.supp"
  (cd "$repo/build/tsan" && ./Testing/Core/TestParallel) || tsan_status=1
  (cd "$repo/build/tsan" && xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" \
    ./Testing/Rendering/TestStiffCases --gtest_filter='Lifecycle.Background*:Lifecycle.CostModel*:Threading.*') || tsan_status=1
  unset TSAN_OPTIONS
  [ $tsan_status = 0 ] || status=1
  log "ThreadSanitizer tests: $([ $tsan_status = 0 ] && echo passed || echo FAILED)"
fi

if [ "$do_fuzz" = 1 ]; then
  log "configure + build build/fuzz (clang++-14, fuzzer,address,undefined)"
  command -v clang++-14 >/dev/null || { echo "clang++-14 missing: run scripts/setup.sh" >&2; exit 1; }
  CXX=clang++-14 cmake -S "$repo/Testing/Fuzz" -B "$repo/build/fuzz" -G Ninja \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBVHV_SANITIZE=address,undefined > "$repo/build/fuzz-configure.log" 2>&1 \
    || { tail -30 "$repo/build/fuzz-configure.log" >&2; exit 1; }
  cmake --build "$repo/build/fuzz" -j "$jobs"
  corpus=$repo/build/fuzz/corpus
  mkdir -p "$corpus"
  log "libFuzzer for ${fuzz_seconds} s (corpus $corpus)"
  out=$repo/build/fuzz/last-run.log
  rc=0
  (cd "$repo/build/fuzz" && ./FuzzCoreLibFuzzer -max_total_time="$fuzz_seconds" -print_final_stats=1 \
    -max_len=512 -timeout=30 -rss_limit_mb=4096 -artifact_prefix="$repo/build/fuzz/" "$corpus") \
    > "$out" 2>&1 || rc=$?
  grep -v -E '^#[0-9]+' "$out" | tail -40
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out" | tail -1)
  if [ "$rc" != 0 ]; then
    status=1
    log "libFuzzer FAILED (exit $rc) after ${execs:-?} executions; replay: build/fuzz/FuzzCoreLibFuzzer build/fuzz/crash-* (or build/asan/Testing/Fuzz/FuzzCoreMain FILE)"
  else
    log "libFuzzer: ${execs:-?} executions in ${fuzz_seconds} s, 0 failures ($(ls "$corpus" | wc -l) corpus entries)"
  fi
fi

log "done in $((SECONDS - T0)) s: $([ $status = 0 ] && echo OK || echo FAILED)"
exit $status
