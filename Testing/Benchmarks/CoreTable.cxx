// SPDX-License-Identifier: BSD-3-Clause
/// bvhv_core_table: the per-TF cost table of Ganter & Manzke (HPG 2019) for a
/// real volume, with the paper's SAT-cube clustering and ours side by side in
/// one run, plus BVH build time and node count. Times are medians over
/// --repeats runs on this machine's threads.
///
///   bvhv_core_table [--volume NAME|PATH] [--sizes 128,64,32,16,8]
///                   [--resample N] [--repeats K] [--threshold F] [--threads N]
///                   [--collapse R]
///
/// The BVH stage is the renderer's: the binary build, then the collapse for
/// the array-order walk at area ratio R (LinearBvh.h; default the renderer's
/// kRendererCollapseAreaRatio, 1 = the binary tree alone).
///
/// --resample N resamples the volume trilinearly to N^3 slab by slab (never
/// holding the whole resampled volume) to reach the paper's largest grids:
/// N = 1024 gives 2.1 M regions of 8^3, N = 2048 gives 16.8 M.
#include "EmptySpaceSkipper.h"
#include "TestVolumes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace bvhv;
using Clock = std::chrono::steady_clock;

namespace
{

double ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

template <typename F>
double medianMs(int repeats, F&& f)
{
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i)
  {
    const auto a = Clock::now();
    f();
    t.push_back(ms(a, Clock::now()));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

/// Region grid of `src` resampled to n^3, built from slabs of resampled voxels.
template <typename T>
RegionGrid resampledGrid(const test::OwnedVolume& src, int n, const RegionGridConfig& cfg,
  const ParallelFor& parallel)
{
  const glm::ivec3 s = src.view.dims;
  const T* in = static_cast<const T*>(src.view.data);
  RegionGrid grid(glm::ivec3(n), 1, cfg);
  const int slab = 64;
  std::vector<T> buf;
  const glm::dvec3 scale = glm::dvec3(s - 1) / double(n - 1);
  for (int z0 = 0; z0 < n; z0 += slab)
  {
    const int z1 = std::min(n, z0 + slab);
    buf.resize(static_cast<std::size_t>(n) * n * (z1 - z0));
    parallel(static_cast<std::size_t>(z1 - z0) * n, 16, [&](std::size_t b, std::size_t e) {
      for (std::size_t row = b; row < e; ++row)
      {
        const int k = z0 + static_cast<int>(row / n);
        const int j = static_cast<int>(row % n);
        const double z = k * scale.z, y = j * scale.y;
        const int zi = std::min(int(z), s.z - 2 < 0 ? 0 : s.z - 2), yi = std::min(int(y), s.y - 2 < 0 ? 0 : s.y - 2);
        const float fz = float(z - zi), fy = float(y - yi);
        const T* p00 = in + (static_cast<std::size_t>(zi) * s.y + yi) * s.x;
        const T* p01 = p00 + s.x;
        const T* p10 = p00 + static_cast<std::size_t>(s.x) * s.y;
        const T* p11 = p10 + s.x;
        T* out = &buf[row * n];
        for (int i = 0; i < n; ++i)
        {
          const double x = i * scale.x;
          const int xi = std::min(int(x), s.x - 2);
          const float fx = float(x - xi);
          auto lerp2 = [&](const T* p) { return float(p[xi]) + fx * (float(p[xi + 1]) - float(p[xi])); };
          const float c0 = lerp2(p00) + fy * (lerp2(p01) - lerp2(p00));
          const float c1 = lerp2(p10) + fy * (lerp2(p11) - lerp2(p10));
          out[i] = static_cast<T>(std::lround(c0 + fz * (c1 - c0)));
        }
      }
    });
    VolumeView part;
    part.data = buf.data();
    part.type = src.view.type;
    part.dims = glm::ivec3(n, n, z1 - z0);
    part.components = 1;
    part.offset = glm::ivec3(0, 0, z0);
    grid.accumulate(part, parallel);
  }
  grid.compact(parallel);
  return grid;
}

std::vector<int> parseSizes(const std::string& s)
{
  std::vector<int> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    out.push_back(std::atoi(item.c_str()));
  return out;
}

struct Options
{
  std::string volume = "ch2better";
  std::vector<int> sizes = { 128, 64, 32, 16, 8 };
  int resample = 0, repeats = 5, threads = 0;
  double threshold = 0.15;
  double collapse = kRendererCollapseAreaRatio;
};

/// The command line; returns -1 to go on, else the exit status.
int parseOptions(int argc, char* argv[], Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc)
      {
        std::fprintf(stderr, "%s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--volume")
      o.volume = next();
    else if (arg == "--sizes")
      o.sizes = parseSizes(next());
    else if (arg == "--resample")
      o.resample = std::atoi(next().c_str());
    else if (arg == "--repeats")
      o.repeats = std::max(1, std::atoi(next().c_str()));
    else if (arg == "--threshold")
      o.threshold = std::atof(next().c_str());
    else if (arg == "--collapse")
      o.collapse = std::atof(next().c_str());
    else if (arg == "--threads")
      o.threads = std::max(0, std::atoi(next().c_str()));
    else
    {
      std::fprintf(stderr,
        "usage: %s [--volume NAME|PATH] [--sizes 128,64,32,16,8] [--resample N] [--repeats K] "
        "[--threshold F] [--threads N] [--collapse R]\n",
        argv[0]);
      return arg == "--help" ? 0 : 2;
    }
  }
  return -1;
}

/// The region grid of `cfg` over the volume as read, or resampled to
/// `resample`^3 (uint8 and int16 only; an empty grid otherwise).
RegionGrid buildGrid(
  const test::OwnedVolume& vol, int resample, const RegionGridConfig& cfg, const ParallelFor& parallel)
{
  if (resample <= 0)
  {
    return RegionGrid::build(vol.view, cfg, parallel);
  }
  switch (vol.view.type)
  {
    case ScalarType::UInt8:
      return resampledGrid<std::uint8_t>(vol, resample, cfg, parallel);
    case ScalarType::Int16:
      return resampledGrid<std::int16_t>(vol, resample, cfg, parallel);
    default:
      return RegionGrid();
  }
}

/// One table row: activity, both clusterings and the BVH at one region
/// size, each the median of `repeats`.
void printRow(int size, const RegionGrid& grid, double gridMs, const ActivityParams& params,
  int repeats, double collapse, const ParallelFor& parallel)
{
  ActivityMask mask;
  const double tAct = medianMs(repeats, [&] { mask = computeActivity(grid, params, parallel); });
  std::vector<RegionBox> sat, ours;
  const double tSat = medianMs(repeats, [&] {
    sat = clusterRegions(mask, { ClusteringMethod::SatCubes, 64, 0.0 }, parallel);
  });
  const double tOurs = medianMs(repeats, [&] {
    ours = clusterRegions(mask, { ClusteringMethod::GreedyBoxes, 64, 0.0 }, parallel);
  });
  std::vector<VoxelBox> boxes(ours.size());
  LinearBvh bvh;
  const double tBvh = medianMs(repeats, [&] {
    for (std::size_t i = 0; i < ours.size(); ++i)
      boxes[i] = voxelBounds(ours[i], grid.regionSize(), grid.volumeDims());
    // The renderer's tree: built, then collapsed for the array-order walk.
    bvh = collapseForArrayWalk(linearize(buildBvh(boxes, parallel)), collapse);
  });
  const std::size_t active = mask.activeCount();
  const double pa = active ? 100.0 / double(active) : 0.0;
  std::printf("| %d | %zu | %zu (%.1f%%) | %.3f | %zu (%.1f%%) | %.2f | %zu (%.1f%%) | %.2f | %zu | "
              "%.2f | %.2f | %.0f |\n",
    size, grid.regionCount(), active, 100.0 * double(active) / double(grid.regionCount()), tAct,
    sat.size(), pa * double(sat.size()), tSat, ours.size(), pa * double(ours.size()), tOurs,
    bvh.nodes.size(), tBvh, tAct + tOurs + tBvh, gridMs);
  std::fflush(stdout);
}

} // namespace

int main(int argc, char* argv[])
{
  Options o;
  const int status = parseOptions(argc, argv, o);
  if (status >= 0)
  {
    return status;
  }
  const unsigned nThreads = o.threads > 0 ? static_cast<unsigned>(o.threads)
                                          : std::max(1u, std::thread::hardware_concurrency());
  const ParallelFor parallel = threadParallelFor(nThreads);
  test::OwnedVolume vol;
  try
  {
    vol = test::loadVolume(o.volume);
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  if (o.resample > 0 && vol.view.components != 1)
  {
    std::fprintf(stderr, "error: --resample needs a single-component volume\n");
    return 1;
  }
  const glm::ivec3 dims = o.resample > 0 ? glm::ivec3(o.resample) : vol.view.dims;
  // The TF a user would pick to hide air/background: zero below
  // min + threshold * range, ramping to 0.8 over the next 10% of the range.
  const double lo = vol.scalarMin, hi = vol.scalarMax;
  const double t0 = lo + o.threshold * (hi - lo);
  ActivityParams params;
  params.transfers.push_back(
    { 0, samplePiecewiseLinear({ { t0, 0.0 }, { t0 + 0.1 * (hi - lo), 0.8 } }, lo, hi, 1024) });

  std::printf("volume %s: %dx%dx%d %s (scalars %.6g..%.6g), %s; TF zero below %.6g; %d threads "
              "(std::thread), median of %d; BVH collapsed at area ratio %g (1: binary)\n",
    o.volume.c_str(), dims.x, dims.y, dims.z, scalarTypeName(vol.view.type), lo, hi,
    o.resample > 0 ? "resampled trilinearly" : "as read", t0,
    static_cast<int>(nThreads), o.repeats, o.collapse);
  std::printf("| region | regions | active | T_act ms | SAT clusters | T_SAT ms | ours clusters | "
              "T_ours ms | BVH nodes | T_bvh ms | ours total ms | grid build ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int size : o.sizes)
  {
    RegionGridConfig cfg;
    cfg.regionSize = glm::ivec3(size);
    const auto g0 = Clock::now();
    const RegionGrid grid = buildGrid(vol, o.resample, cfg, parallel);
    if (grid.regionCount() == 0)
    {
      std::fprintf(stderr, "error: --resample supports uint8 and int16 volumes\n");
      return 1;
    }
    printRow(size, grid, ms(g0, Clock::now()), params, o.repeats, o.collapse, parallel);
  }
  return 0;
}
