#!/usr/bin/env bash
# Configures and builds the project against one VTK: vtk92 (ParaView 5.11's
# bundled VTK 9.2, apt-installed) or vtk91 (Debian's VTK 9.1, unpacked into
# .deps/vtk91 by scripts/setup.sh). Build tree: build/<flavour>.
#   scripts/build.sh vtk92|vtk91 [extra cmake args]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
flavour=${1:?usage: scripts/build.sh vtk92|vtk91 [cmake args]}
shift
# shellcheck disable=SC1091
source "$repo/.deps/vtk-dirs.env"
extra=()
case "$flavour" in
  vtk92) vtk_dir=$VTK92_DIR ;;
  vtk91) vtk_dir=$VTK91_DIR
    # Its Python modules and libraries live in the private prefix.
    extra=(-DBVHV_VTK_PYTHONPATH="$VTK91_PYTHONPATH" -DBVHV_VTK_LIBRARY_PATH="$VTK91_LD_LIBRARY_PATH") ;;
  *) echo "unknown flavour $flavour (vtk92 or vtk91)" >&2; exit 2 ;;
esac
cmake -S "$repo" -B "$repo/build/$flavour" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DVTK_DIR="$vtk_dir" -DBVHV_DATA_DIR="$repo/data" -DPython3_EXECUTABLE="$PYTHON3_EXECUTABLE" \
  "${extra[@]}" "$@"
cmake --build "$repo/build/$flavour"
