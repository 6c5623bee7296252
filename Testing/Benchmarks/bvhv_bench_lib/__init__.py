# SPDX-License-Identifier: BSD-3-Clause
"""The parts of the benchmark suite; bvhv_bench.py beside this folder is its
entry point (the command line) and its docstring the suite's description.

  common   paths, volumes and TF parameters, the orbit, log() and helpers
  matrix   the groups of configurations (--quick, --tiny, the full matrix)
  scene    volumes, TFs, mappers, the render window, the references, errors
  sweep    the timed runs group by group, the core rebuild table
  results  the CSV schema; runs.csv, runs.json, core.csv written and read
  report   summary.md from a run's results
  plots    the plots of the report

sweep and scene import VTK and bvhvolume; the others need no VTK, so
`bvhv_bench.py --report DIR` runs without it (plots need matplotlib).
"""
