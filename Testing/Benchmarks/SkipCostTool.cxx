// SPDX-License-Identifier: BSD-3-Clause
// bvhv_skip_cost: the samples, BVH nodes and intervals the shader's skipping
// loop takes per region size, counted on the CPU (Module/SkipCost.h) for the
// first view of bvhv_egl_bench (ResetCamera, Elevation 20, 30-degree view
// angle, sample distance 0.5 x the smallest spacing) with its transfer
// functions, on a coarse ray grid scaled to the bench's window. Then, with
// per-sample and per-node costs (--coef, ms per M), the region size a cost
// model would pick. Compare the counts with the bench's exact diagnostic
// counts (its samples and nodes columns) to check the estimate; issue 7.
//
//   bvhv_skip_cost [--rays N] [--window W] [--sizes 4,8,16] [--requery 0|1]
//                  [--coef S,N] [--collapse R1,R2,...] [volume ...]
// --collapse: also count each size's walk over the tree collapsed at these
// area ratios (LinearBvh.h collapseForArrayWalk); 1 is the binary tree.
#include "EmptySpaceSkipper.h"
#include "OpacityTable.h"
#include "RegionGrid.h"
#include "SkipCost.h"
#include "TestVolumes.h"

#include <glm/glm.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace bvhv;

namespace
{

// bvhv_egl_bench's transfer functions (EglBenchVolumes.cxx volumeSpecs):
// zero up to `start` (fraction of the scalar range), a ramp to `alpha` at `full`.
struct Spec
{
  double start, full, alpha;
};
const std::map<std::string, Spec> kSpecs = {
  { "ch2better", { 0.35, 0.60, 0.10 } },
  { "cthead", { 0.45, 0.60, 0.15 } },
  { "frog", { 0.10, 0.30, 0.10 } },
  { "lung1", { 0.42, 0.55, 0.10 } },
  { "stent", { 0.40, 0.60, 0.15 } },
  { "mni152", { 0.30, 0.60, 0.10 } },
  { "inia19", { 0.30, 0.60, 0.10 } },
};

std::vector<int> parseInts(const char* s)
{
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
  {
    v.push_back(std::atoi(item.c_str()));
  }
  return v;
}

/// Slab entry/exit of the box [lo, hi] (t along `d`), false when missed.
bool slab(glm::vec3 o, glm::vec3 d, glm::vec3 lo, glm::vec3 hi, float& t0, float& t1)
{
  t0 = 0.0f;
  t1 = 1e30f;
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] == 0.0f)
    {
      if (o[a] < lo[a] || o[a] > hi[a])
      {
        return false;
      }
      continue;
    }
    float ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

struct Options
{
  int rays = 96, window = 384;
  bool requery = false;
  std::vector<int> sizes = { 4, 8, 16 };
  std::vector<double> collapse = { 1.0 };
  double coefS = 11.1, coefN = 13.8; // llvmpipe, 384^2 (gpu-opt-notes-2026-12-18.md)
  std::vector<std::string> names;
};

/// The command line; false on a bad one (the usage printed).
bool parseOptions(int argc, char** argv, Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--rays" && i + 1 < argc) o.rays = std::atoi(argv[++i]);
    else if (a == "--window" && i + 1 < argc) o.window = std::atoi(argv[++i]);
    else if (a == "--sizes" && i + 1 < argc) o.sizes = parseInts(argv[++i]);
    else if (a == "--requery" && i + 1 < argc) o.requery = std::atoi(argv[++i]) != 0;
    else if (a == "--collapse" && i + 1 < argc)
    {
      o.collapse.clear();
      std::stringstream ss(argv[++i]);
      std::string item;
      while (std::getline(ss, item, ','))
        o.collapse.push_back(std::atof(item.c_str()));
    }
    else if (a == "--coef" && i + 1 < argc)
    {
      if (std::sscanf(argv[++i], "%lf,%lf", &o.coefS, &o.coefN) != 2)
      {
        std::fprintf(stderr, "--coef S,N (ms per M samples, ms per M nodes)\n");
        return false;
      }
    }
    else if (a[0] == '-')
    {
      std::fprintf(stderr, "usage: bvhv_skip_cost [--rays N] [--window W] [--sizes 4,8,16] "
                           "[--requery 0|1] [--coef S,N] [--collapse R,...] [volume ...]\n");
      return false;
    }
    else o.names.push_back(a);
  }
  if (o.names.empty())
  {
    o.names = { "cthead", "stent", "frog", "ch2better", "lung1" };
  }
  return true;
}

/// A ray in voxel index space, its last step and where its opacity saturates.
struct StepRayEnd
{
  Ray ray;
  float last, end;
};

/// The bench's first view, `rays` x `rays`, in world units (index *
/// spacing), then index space, one sample distance `sd` per unit t.
std::vector<StepRayEnd> castRays(const test::OwnedVolume& vol, const OpacityTable& shown, int rays, float sd)
{
  const glm::vec3 spacing(vol.spacing);
  const glm::vec3 d = glm::vec3(vol.view.dims - 1);
  const glm::vec3 ext = d * spacing;
  const glm::vec3 centre = 0.5f * ext;
  const float radius = 0.5f * glm::length(ext);
  const float half = glm::radians(15.0f);
  const float dist = radius / std::sin(half);
  const float el = glm::radians(20.0f);
  const glm::vec3 eye = centre + dist * glm::vec3(0.0f, std::sin(el), std::cos(el));
  const glm::vec3 fwd = glm::normalize(centre - eye);
  const glm::vec3 up = glm::vec3(0.0f, std::cos(el), -std::sin(el));
  const glm::vec3 right = glm::normalize(glm::cross(fwd, up));
  std::vector<StepRayEnd> cast;
  for (int py = 0; py < rays; ++py)
  {
    for (int px = 0; px < rays; ++px)
    {
      const float sx = (2.0f * (px + 0.5f) / rays - 1.0f) * std::tan(half);
      const float sy = (2.0f * (py + 0.5f) / rays - 1.0f) * std::tan(half);
      const glm::vec3 dw = glm::normalize(fwd + sx * right + sy * up);
      float t0, t1;
      if (!slab(eye, dw, glm::vec3(0.0f), ext, t0, t1))
      {
        continue;
      }
      Ray r;
      r.origin = (eye + t0 * dw) / spacing;
      r.direction = dw * sd / spacing;
      const float last = std::floor((t1 - t0) / sd);
      cast.push_back({ r, last, rayEnd(vol.view, shown, r, last) });
    }
  }
  return cast;
}

/// One volume's rows: per region size, the skipper as the mapper builds it
/// and the shader's loop counted over `cast`.
void printSizes(const std::string& name, const test::OwnedVolume& vol,
  const std::vector<std::pair<double, double>>& points, const std::vector<StepRayEnd>& cast,
  double endMs, const Options& o)
{
  const double lo = vol.scalarMin, hi = vol.scalarMax;
  const double scale = double(o.window) * o.window / (double(o.rays) * o.rays);
  for (int size : o.sizes)
  {
    const auto t0 = std::chrono::steady_clock::now();
    const bool tight = tightBoxesApply(vol.view.dims, size);
    RegionGridConfig gc;
    gc.regionSize = glm::ivec3(tight ? size / 2 : size);
    EmptySpaceSkipper skip;
    skip.setRegionGrid(RegionGrid::build(vol.view, gc));
    ActivityParams params;
    params.transfers.push_back({ 0, conservativeTable(points, true, lo, hi, 1024) });
    ClusteringConfig cc;
    cc.blockFactor = tight ? 2 : 1;
    skip.update(params, cc);
    SkipLoopConfig loop;
    loop.inLoopRequery = o.requery;
    const double buildMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (double ratio : o.collapse)
    {
      const auto w0 = std::chrono::steady_clock::now();
      const LinearBvh tree = collapseForArrayWalk(skip.bvh(), ratio);
      SkipCounts total;
      for (const StepRayEnd& r : cast)
      {
        total += walkLikeTheShader(tree, r.ray, r.last, r.end, loop);
      }
      const double ms = buildMs +
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
      const double S = total.samples * scale, N = total.nodes * scale;
      std::printf("| %s | %d | %d | %zu | %.2f | %zu/%d | %.0f | %.0f | %.0f | %.0f | %.1f | %.1f (+%.1f ray ends) |\n",
        name.c_str(), size, tight ? 1 : 0, skip.boxes().size(), ratio, tree.nodes.size(),
        tree.depth, S, N, total.intervals * scale, total.queries * scale,
        o.coefS * S / 1e6 + o.coefN * N / 1e6, ms, endMs);
    }
    std::fflush(stdout);
  }
}

} // namespace

int main(int argc, char** argv)
{
  Options o;
  if (!parseOptions(argc, argv, o))
  {
    return 2;
  }
  std::printf("# CPU counts of the skipping loop, first view, %dx%d rays scaled to %d^2; "
              "in-loop requery %d; cost = %.2f ms/M samples + %.2f ms/M nodes\n",
    o.rays, o.rays, o.window, o.requery ? 1 : 0, o.coefS, o.coefN);
  std::printf("| volume | region | tight | boxes | collapse | tree nodes/depth | samples | nodes | "
              "intervals | queries | model ms | estimate ms (CPU) |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& name : o.names)
  {
    const auto spec = kSpecs.find(name);
    if (spec == kSpecs.end())
    {
      std::fprintf(stderr, "no transfer function for %s\n", name.c_str());
      continue;
    }
    test::OwnedVolume vol = test::loadVolume(name);
    const double lo = vol.scalarMin, hi = vol.scalarMax;
    const Spec& sp = spec->second;
    std::vector<std::pair<double, double>> points = { { lo, 0.0 } };
    if (sp.start > 0)
    {
      points.push_back({ lo + sp.start * (hi - lo), 0.0 });
    }
    points.push_back({ lo + sp.full * (hi - lo), sp.alpha });
    points.push_back({ hi, sp.alpha });
    // The renderer's table, corrected for the sample distance (unit distance 1).
    const glm::vec3 spacing(vol.spacing);
    const float sd = 0.5f * std::min({ spacing.x, spacing.y, spacing.z });
    OpacityTable shown = samplePiecewiseLinear(points, lo, hi, 1024);
    for (float& v : shown.values)
    {
      v = 1.0f - std::pow(1.0f - v, sd);
    }
    const auto tEnd0 = std::chrono::steady_clock::now();
    const std::vector<StepRayEnd> cast = castRays(vol, shown, o.rays, sd);
    const double endMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tEnd0).count();
    printSizes(name, vol, points, cast, endMs, o);
  }
  return 0;
}
