#!/usr/bin/env bash
# The main job on the embedded default, from a fresh Debian 12 machine:
# installs what is missing, builds, and prints the paper's region / activity /
# cluster table for the default real volume (Colin27 0.5 mm brain, ch2better)
# with both clusterings side by side. Extra arguments go to bvhv_core_table
# (e.g. --volume cthead, --resample 2048 --sizes 8).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bash "$repo/scripts/setup.sh" >/dev/null
bash "$repo/scripts/build.sh" vtk92 >/dev/null
exec "$repo/build/vtk92/Testing/Benchmarks/bvhv_core_table" "$@"
