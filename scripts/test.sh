#!/usr/bin/env bash
# Every test, from a fresh Debian 12 machine: installs what is missing
# (scripts/setup.sh, idempotent), builds against VTK 9.2 (ParaView 5.11) and
# VTK 9.1 (Debian), and runs CTest in both trees; then the sanitizer stage
# (scripts/sanitize.sh: ASan+UBSan build and tests, 120 s of libFuzzer).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bash "$repo/scripts/setup.sh"
status=0
for flavour in vtk92 vtk91; do
  echo "=== build and test against $flavour"
  extra=()
  # The ParaView plugin builds against ParaView 5.11's VTK only.
  [ "$flavour" = vtk92 ] && extra=(-DBVHV_BUILD_PARAVIEW_PLUGIN=ON)
  bash "$repo/scripts/build.sh" "$flavour" "${extra[@]}"
  # The mapper tests render: Debian's VTK needs an X display (Xvfb here).
  # -noreset: by default Xvfb resets when its last client leaves, and a test
  # that connects during the reset (ctest -j2: one test ends as the next
  # starts) fails with "bad X server connection" (seen once in CI, 2026-12-18).
  (cd "$repo/build/$flavour" &&
    xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" ctest --output-on-failure -j2) || status=1
done
echo "=== sanitizers (ASan+UBSan) and the core fuzzer"
bash "$repo/scripts/sanitize.sh" || status=1
exit $status
