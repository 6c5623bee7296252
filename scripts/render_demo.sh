#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: setup (idempotent), build
# against VTK 9.2 (ParaView 5.11's), then render the default real volume
# (ch2better, the Colin27 0.5 mm brain) with VTK's stock GPU ray caster and
# with vtkBVHVolumeMapper: prints frame times, the pixel difference and the
# skipping statistics; writes the PNGs into bvhv_out/.
#   scripts/render_demo.sh [render_png.py options, e.g. --volume data/cthead.mha --blend mip]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bash "$repo/scripts/setup.sh"
bash "$repo/scripts/build.sh" vtk92 >/dev/null
cd "$repo"
exec xvfb-run -a env PYTHONPATH="$repo/build/vtk92/python" /usr/bin/python3 \
  "$repo/Examples/render_png.py" "$@"
