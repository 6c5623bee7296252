// SPDX-License-Identifier: BSD-3-Clause
/// @file TestHelpers.h
/// @brief Random volumes, random transfer functions with zero gaps, and a CPU
/// model of what the shader samples (trilinear voxels, linear table lookup).
#pragma once

#include "Activity.h"
#include "Bvh.h"
#include "OpacityTable.h"
#include "RayTraversal.h"
#include "VolumeView.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace bvhv::test
{

/// A random single-component float volume of smooth blobs on a background,
/// so regions vary from empty to busy (values in [0, 255]).
inline std::vector<float> blobVolume(glm::ivec3 dims, std::mt19937& rng, int blobs = 6)
{
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<glm::vec4> centres; // xyz, radius
  for (int b = 0; b < blobs; ++b)
  {
    centres.emplace_back(u(rng) * dims.x, u(rng) * dims.y, u(rng) * dims.z,
      2.0f + u(rng) * 0.3f * float(std::max({ dims.x, dims.y, dims.z })));
  }
  std::vector<float> v(static_cast<std::size_t>(dims.x) * dims.y * dims.z);
  std::size_t n = 0;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i, ++n)
      {
        float s = 0.0f;
        for (const auto& c : centres)
        {
          const float d = glm::length(glm::vec3(i, j, k) - glm::vec3(c));
          s = std::max(s, 255.0f * std::max(0.0f, 1.0f - d / c.w));
        }
        v[n] = std::floor(s + 4.0f * u(rng)); // a little noise
      }
  return v;
}

/// Random piecewise-linear opacity with exact zero gaps, over [lo, hi].
inline std::vector<std::pair<double, double>> randomTransfer(
  double lo, double hi, std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> xs;
  const int n = 2 + static_cast<int>(u(rng) * 8);
  for (int i = 0; i < n; ++i)
  {
    xs.push_back(lo + (hi - lo) * u(rng));
  }
  std::sort(xs.begin(), xs.end());
  std::vector<std::pair<double, double>> pts;
  for (double x : xs)
  {
    // Half of the points are zero, and often a run of them: zero gaps.
    pts.emplace_back(x, u(rng) < 0.5 ? 0.0 : u(rng));
  }
  return pts;
}

/// The shader's linear-filtered, clamp-to-edge table read (texel centres at
/// (i + 0.5) / N), for a scalar in data units.
inline double lookupTexelCentred(const OpacityTable& t, double s)
{
  const double n = static_cast<double>(t.values.size());
  const double u = (s - t.rangeMin) / (t.rangeMax - t.rangeMin);
  const double p = std::clamp(u * n - 0.5, 0.0, n - 1.0);
  const std::size_t i0 = static_cast<std::size_t>(std::floor(p));
  const std::size_t i1 = std::min(i0 + 1, t.values.size() - 1);
  const double f = p - static_cast<double>(i0);
  return (1.0 - f) * t.values[i0] + f * t.values[i1];
}

/// The same read with entry i at u = i / (N - 1).
inline double lookupEndpointAligned(const OpacityTable& t, double s)
{
  const double n = static_cast<double>(t.values.size());
  const double u = (s - t.rangeMin) / (t.rangeMax - t.rangeMin);
  const double p = std::clamp(u * (n - 1.0), 0.0, n - 1.0);
  const std::size_t i0 = static_cast<std::size_t>(std::floor(p));
  const std::size_t i1 = std::min(i0 + 1, t.values.size() - 1);
  const double f = p - static_cast<double>(i0);
  return (1.0 - f) * t.values[i0] + f * t.values[i1];
}

/// Trilinear sample of a single-component float volume at voxel-space p
/// (clamped to the volume, as clamp-to-edge textures do).
inline double trilinear(const std::vector<float>& v, glm::ivec3 d, glm::dvec3 p)
{
  p = glm::clamp(p, glm::dvec3(0.0), glm::dvec3(d - glm::ivec3(1)));
  const glm::ivec3 i0 = glm::min(glm::ivec3(glm::floor(p)), d - glm::ivec3(1));
  const glm::ivec3 i1 = glm::min(i0 + glm::ivec3(1), d - glm::ivec3(1));
  const glm::dvec3 f = p - glm::dvec3(i0);
  auto at = [&](int x, int y, int z) {
    return double(v[(static_cast<std::size_t>(z) * d.y + y) * d.x + x]);
  };
  const double c00 = at(i0.x, i0.y, i0.z) * (1 - f.x) + at(i1.x, i0.y, i0.z) * f.x;
  const double c10 = at(i0.x, i1.y, i0.z) * (1 - f.x) + at(i1.x, i1.y, i0.z) * f.x;
  const double c01 = at(i0.x, i0.y, i1.z) * (1 - f.x) + at(i1.x, i0.y, i1.z) * f.x;
  const double c11 = at(i0.x, i1.y, i1.z) * (1 - f.x) + at(i1.x, i1.y, i1.z) * f.x;
  return (c00 * (1 - f.y) + c10 * f.y) * (1 - f.z) + (c01 * (1 - f.y) + c11 * f.y) * f.z;
}

inline VolumeView floatView(const std::vector<float>& v, glm::ivec3 dims)
{
  VolumeView view;
  view.data = v.data();
  view.type = ScalarType::Float32;
  view.dims = dims;
  view.components = 1;
  return view;
}

/// A random ray aimed through a volume of `dims` (voxel index space): origin
/// within three times its extent around it, aimed at its centre give or
/// take half the extent, one step 0.5 voxel. False when it misses the box
/// [0, dims-1]; else `box` is its interval through that box.
inline bool rayThroughVolume(std::mt19937& rng, glm::ivec3 dims, Ray& ray, Interval& box)
{
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const glm::vec3 ext = glm::vec3(dims - 1);
  ray.origin = glm::vec3(u(rng), u(rng), u(rng)) * ext * 3.0f - ext;
  ray.direction = 0.5f *
    glm::normalize(ext * 0.5f - ray.origin + (glm::vec3(u(rng), u(rng), u(rng)) - 0.5f) * ext);
  return intersectBox(ray, glm::vec3(0.0f), ext, 0.0f, 3.0e38f, box);
}

/// Brute force of the cost model's sample count (SkipCost.h
/// walkLikeTheShader with every leaf in one query): the integer steps t in
/// [0, min(end, last)] inside the union of the box intervals over
/// [0, last + 1], merged with `gap`.
inline double bruteSkipSamples(const std::vector<VoxelBox>& boxes, const Ray& ray, float last,
  float end, float gap)
{
  std::vector<Interval> iv = bruteForceIntervals(boxes, ray, 0.0f, last + 1.0f);
  mergeIntervals(iv, gap);
  double n = 0.0;
  float from = 0.0f;
  for (const Interval& i : iv)
  {
    const float a = std::max(from, std::ceil(i.enter));
    const float b = std::min(std::floor(i.exit), std::floor(std::min(end, last)));
    if (b >= a)
    {
      n += b - a + 1.0f;
    }
    from = std::max(from, b + 1.0f);
  }
  return n;
}

} // namespace bvhv::test
