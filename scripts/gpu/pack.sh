#!/usr/bin/env bash
# Collects what bvhv_egl_bench needs on the GPU machine into gpu_carry/ (git-
# ignored), for the device tool's `carry` (at most 64 MiB travel): builds
# nothing, so build first (scripts/build.sh vtk91).
#   gpu_carry/bundle.tar.gz  bin/bvhv_egl_bench + lib/: libvtkBVHVolumeRendering.so*,
#                            every non-system library ldd lists (VTK 9.1 from
#                            .deps/vtk91, GLEW, TBB, X11 client libs, libstdc++...),
#                            stripped copies; the glvnd loaders (libEGL, libGLdispatch,
#                            libOpenGL, libGL, libGLX, libGLESv2) from Debian's packages
#   gpu_carry/data/          the volumes (.mha/.nrrd gzipped; .nii.gz as they are)
#   gpu_carry/MANIFEST.txt   what went in, and sizes
# Then on the device: bash scripts/gpu/run_on_device.sh [bench args]
#   scripts/gpu/pack.sh [--build build/vtk91] [--volumes cthead,stent,frog,ch2better,lung1]
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=$repo/build/vtk91
volumes=cthead,stent,frog,ch2better,lung1
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    --volumes) volumes=$2; shift 2 ;;
    *) echo "usage: $0 [--build DIR] [--volumes a,b,...]" >&2; exit 2 ;;
  esac
done
bench=$build/Testing/Benchmarks/bvhv_egl_bench
[ -x "$bench" ] || { echo "no $bench: run scripts/build.sh vtk91 first" >&2; exit 1; }
limit_mib=60

out=$repo/gpu_carry
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
rm -rf "$out"
mkdir -p "$out/data" "$stage/bundle/bin" "$stage/bundle/lib"

# The program and the libraries it loads. System libraries stay behind:
# glibc's (the device's glibc runs binaries built here) and the GL/EGL
# loaders, which come from Debian's glvnd packages below.
cp "$bench" "$stage/bundle/bin/"
strip --strip-unneeded "$stage/bundle/bin/bvhv_egl_bench"
# The core's rebuild table (CPU only) rides along: the device's many cores.
core=$build/Testing/Benchmarks/bvhv_core_table
if [ -x "$core" ]; then
  cp "$core" "$stage/bundle/bin/"
  strip --strip-unneeded "$stage/bundle/bin/bvhv_core_table"
fi
system='^(linux-vdso|ld-linux-x86-64|libc|libm|libdl|libpthread|librt|libresolv|libutil|libEGL|libGL|libGLX|libGLdispatch|libOpenGL|libGLESv2)\.so'
{ ldd "$bench"; [ -x "$core" ] && ldd "$core"; } | awk '$2 == "=>" && $3 ~ /^\// {print $1, $3}' | sort -u | while read -r soname path; do
  [ -e "$stage/bundle/lib/$soname" ] && continue
  if [[ "$soname" =~ $system ]]; then continue; fi
  cp -L "$path" "$stage/bundle/lib/$soname"
  strip --strip-unneeded "$stage/bundle/lib/$soname" 2>/dev/null || true
done
if ldd "$bench" | grep -q "not found"; then
  echo "ldd: unresolved libraries:" >&2; ldd "$bench" | grep "not found" >&2; exit 1
fi
# The mapper module under its file names (ldd gave the soname).
for f in "$build"/lib/libvtkBVHVolumeRendering.so*; do
  [ -e "$stage/bundle/lib/$(basename "$f")" ] || { cp -L "$f" "$stage/bundle/lib/"; strip --strip-unneeded "$stage/bundle/lib/$(basename "$f")"; }
done

# glvnd loaders: Debian's packages, downloaded once into .deps/glvnd-debs.
debs=$repo/.deps/glvnd-debs
mkdir -p "$debs"
pkgs=(libegl1 libglvnd0 libopengl0 libgl1 libglx0 libgles2)
missing=()
for p in "${pkgs[@]}"; do
  ls "$debs/${p}_"*.deb >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  (cd "$debs" && apt-get download "${missing[@]}")
fi
mkdir -p "$stage/glvnd"
for d in "$debs"/*.deb; do dpkg -x "$d" "$stage/glvnd"; done
cp -P "$stage"/glvnd/usr/lib/x86_64-linux-gnu/lib*.so* "$stage/bundle/lib/"

# Build-tree RPATHs (DT_RPATH wins over LD_LIBRARY_PATH) would load this
# machine's libraries in a local test; they go (chrpath, apt package), the
# device has none of those paths anyway.
if command -v chrpath >/dev/null; then
  for f in "$stage/bundle/bin/"* "$stage/bundle/lib/"*; do
    [ -L "$f" ] || chrpath -d "$f" >/dev/null 2>&1 || true
  done
else
  echo "note: chrpath not installed (apt-get install chrpath): build RPATHs left in the copies" >&2
fi

tar -C "$stage/bundle" -czf "$out/bundle.tar.gz" bin lib

# Volumes: VTK reads .nii.gz itself; the rest travel gzipped and are
# unpacked on the device.
declare -A files=([cthead]=cthead.mha [stent]=stent.mha [frog]=frog.mha [ch2better]=ch2better.nii.gz
  [lung1]=lung1_image.nrrd [lung2]=lung2_image.nrrd [mni152]=mni152_2009a.nii.gz [inia19]=inia19-t1-brain.nii.gz)
IFS=, read -r -a names <<< "$volumes"
for n in "${names[@]}"; do
  f=${files[$n]:-}
  [ -n "$f" ] || { echo "unknown volume $n" >&2; exit 2; }
  [ -f "$repo/data/$f" ] || { echo "missing data/$f (scripts/setup.sh installs it)" >&2; exit 1; }
  case "$f" in
    *.gz) cp "$repo/data/$f" "$out/data/" ;;
    *) gzip -9 -c "$repo/data/$f" > "$out/data/$f.gz" ;;
  esac
done

{
  echo "packed $(date -u +%FT%TZ) from $(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo '?') (working tree may differ)"
  echo "bench: $bench"
  echo "glvnd debs: $(cd "$debs" && ls *.deb | tr '\n' ' ')"
  echo "--- bundle"
  tar -tzvf "$out/bundle.tar.gz" | awk '{printf "%10d %s\n", $3, $6}'
  echo "--- gpu_carry"
  du -ab "$out" | sort -k2
} > "$out/MANIFEST.txt"

git -C "$repo" rev-parse --short HEAD > "$out/COMMIT" 2>/dev/null || echo '?' > "$out/COMMIT"
total=$(du -sb "$out" | cut -f1)
echo "gpu_carry/: $(numfmt --to=iec-i --suffix=B "$total") ($(du -sh "$out/bundle.tar.gz" | cut -f1) programs+libraries, $(du -sh "$out/data" | cut -f1) volumes)"
if [ "$total" -gt $((limit_mib * 1024 * 1024)) ]; then
  echo "gpu_carry/ is over ${limit_mib} MiB: pack fewer volumes (--volumes)" >&2
  exit 1
fi
