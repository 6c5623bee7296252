#!/usr/bin/env bash
# Runs ON the GPU machine (the device tool), from the repository root, with
# gpu_carry/ carried (scripts/gpu/pack.sh made it):
#   run(command="bash scripts/gpu/run_on_device.sh", carry=["gpu_carry"], timeout_s=600)
# Unpacks the bundle and the volumes into /tmp/bvhv_gpu, points the glvnd
# loaders at NVIDIA's EGL vendor library, runs bvhv_egl_bench (arguments pass
# through; default: 1024 and 2048, five volumes, 12 views) and writes into $OUT:
#   env.txt    date, GPU, driver, EGL vendor file, library resolution
#   bench.md   the benchmark's whole output (the Markdown tables)
#   png.tar.gz first views (stock and ESS on) when BVHV_GPU_DUMP=1
#   runs.csv + meta.json  bvhv_bench.py's CSV schema when BVHV_GPU_CSV=1 (add
#              --csv-only to skip the Markdown tables); back on this machine:
#              python3 Testing/Benchmarks/bvhv_bench.py --report DIR
set -uo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
carry=$repo/gpu_carry
out=${OUT:-$repo/gpu_out}
mkdir -p "$out"
work=/tmp/bvhv_gpu
rm -rf "$work"
mkdir -p "$work/data"
tar -C "$work" -xzf "$carry/bundle.tar.gz" || { echo "no $carry/bundle.tar.gz (run scripts/gpu/pack.sh)"; exit 1; }
for f in "$carry"/data/*; do
  case "$f" in
    *.nii.gz) cp "$f" "$work/data/" ;;
    *.gz) gunzip -c "$f" > "$work/data/$(basename "${f%.gz}")" ;;
    *) cp "$f" "$work/data/" ;;
  esac
done

# NVIDIA's EGL vendor file and library (glvnd loads the library by name).
vendor=${BVHV_EGL_VENDOR_FILE:-}
if [ -z "$vendor" ]; then
  for c in /usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json \
           /usr/share/glvnd/egl_vendor.d/10_nvidia.json \
           /etc/glvnd/egl_vendor.d/10_nvidia.json; do
    [ -f "$c" ] && { vendor=$c; break; }
  done
fi
if [ -z "$vendor" ]; then
  vendor=$(find / -xdev \( -path /proc -o -path /sys \) -prune -o -name '*nvidia*.json' -path '*egl_vendor.d*' -print 2>/dev/null | head -1)
fi
nvlib=$(find / -xdev \( -path /proc -o -path /sys \) -prune -o -name 'libEGL_nvidia.so.0' -print 2>/dev/null | head -1)
if [ -z "$vendor" ] && [ -n "$nvlib" ]; then
  vendor=$work/10_nvidia.json
  printf '{"file_format_version":"1.0.0","ICD":{"library_path":"%s"}}\n' "$nvlib" > "$vendor"
fi
libpath=$work/lib
[ -n "$nvlib" ] && libpath=$libpath:$(dirname "$nvlib")
export LD_LIBRARY_PATH=$libpath${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
[ -n "$vendor" ] && export __EGL_VENDOR_LIBRARY_FILENAMES=$vendor

bench=$work/bin/bvhv_egl_bench
{
  echo "date: $(date -u +%FT%TZ)"
  echo "host: $(uname -a)"
  grep PRETTY_NAME /etc/os-release 2>/dev/null
  echo "glibc: $(ldd --version 2>&1 | head -1)"
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv 2>&1
  echo "EGL vendor file: ${vendor:-none found} $( [ -n "$vendor" ] && cat "$vendor")"
  echo "libEGL_nvidia: ${nvlib:-none found}"
  echo "LD_LIBRARY_PATH=$LD_LIBRARY_PATH"
  echo "--- ldd"
  ldd "$bench"
  echo "--- data"
  ls -l "$work/data"
} > "$out/env.txt" 2>&1
cat "$out/env.txt"
if ldd "$bench" | grep -q "not found"; then echo "unresolved libraries, see env.txt"; exit 1; fi

# BVHV_GPU_CORE=1: first the core's per-TF rebuild table at the paper's
# largest grid (ch2better resampled to 2048^3, 8^3 regions: 16.8 M), with
# every core and pinned to 2 cores (the development VM's count).
if [ "${BVHV_GPU_CORE:-0}" = 1 ] && [ -x "$work/bin/bvhv_core_table" ]; then
  {
    echo "## core table, $(nproc) threads"
    BVHV_DATA_DIR=$work/data "$work/bin/bvhv_core_table" --volume "$work/data/ch2better.nii.gz" --resample 2048 --sizes 8
    echo "## core table, pinned to 2 cores (taskset -c 0,1)"
    BVHV_DATA_DIR=$work/data taskset -c 0,1 "$work/bin/bvhv_core_table" --volume "$work/data/ch2better.nii.gz" --resample 2048 --sizes 8 --threads 2
  } 2>&1 | tee "$out/core.md"
  [ "${BVHV_GPU_CORE_ONLY:-0}" = 1 ] && exit 0
fi

args=("$@")
if [ "${BVHV_GPU_CSV:-0}" = 1 ]; then
  args+=(--csv "$out/runs.csv")
  export BVHV_COMMIT=${BVHV_COMMIT:-$(cat "$carry/COMMIT" 2>/dev/null || echo '?')}
fi
if [ "${BVHV_GPU_DUMP:-0}" = 1 ]; then
  mkdir -p "$work/png"
  args+=(--dump "$work/png")
fi
"$bench" --data "$work/data" "${args[@]}" 2>&1 | tee "$out/bench.md"
rc=${PIPESTATUS[0]}
if [ -d "$work/png" ]; then
  tar -C "$work" -czf "$out/png.tar.gz" png
fi
echo "bvhv_egl_bench exit code $rc" | tee -a "$out/bench.md"
exit "$rc"
