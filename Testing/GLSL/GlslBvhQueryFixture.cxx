// SPDX-License-Identifier: BSD-3-Clause
// The GlslBvhQuery fixture's BVH cases, rays and brute-force leaves.
#include "GlslBvhQueryFixture.h"

#include "TestHelpers.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace bvhv::glsl
{

std::unique_ptr<GlslRunner> GlslBvhQuery::Runner;
std::vector<BvhCase> GlslBvhQuery::Cases;

namespace
{

/// test::maskCase and test::blobCase (Testing/Core/BvhTestCases.h) with a
/// node texture width.
BvhCase withTexWidth(test::Case c, int texWidth)
{
  BvhCase b;
  static_cast<test::Case&>(b) = std::move(c);
  b.texWidth = texWidth;
  return b;
}

/// The shader's BVH_OUTSIDE: where boundary faces of widened nodes move.
constexpr float kBvhOutside = 1.0e6f;

} // namespace

std::vector<BvhCase> makeCases()
{
  std::mt19937 rng(4242);
  ClusteringConfig greedy;
  ClusteringConfig greedyLoose;
  greedyLoose.maxEmptyFraction = 0.3;
  ClusteringConfig sat;
  sat.method = ClusteringMethod::SatCubes;
  std::vector<BvhCase> cases;
  cases.push_back(withTexWidth(test::maskCase("mask 10x12x9 of 3x5x7", rng, { 10, 12, 9 },
    { 3, 5, 7 }, glm::ivec3(10, 12, 9) * glm::ivec3(3, 5, 7), 0.3, greedy), 1024));
  cases.push_back(withTexWidth(test::maskCase("mask 16^3 of 8^3 ragged, SAT cubes", rng,
    { 16, 16, 16 }, glm::ivec3(8), glm::ivec3(16 * 8 - 2), 0.5, sat),
    37)); // odd width: nodes straddle rows
  cases.push_back(withTexWidth(test::maskCase("mask 30x7x20 of 4x16x2, 30% empty", rng,
    { 30, 7, 20 }, { 4, 16, 2 }, glm::ivec3(30 * 4, 7 * 16, 20 * 2 - 1), 0.15, greedyLoose), 2));
  cases.push_back(withTexWidth(test::maskCase("mask 24x24x24 of 1^3", rng, { 24, 24, 24 },
    glm::ivec3(1), glm::ivec3(25), 0.2, greedy), 4096));
  {
    BvhCase one;
    one.name = "single box";
    one.dims = glm::ivec3(40, 30, 20);
    one.boxes = { VoxelBox{ glm::ivec3(8, 0, 5), glm::ivec3(24, 29, 12) } };
    one.bvh = linearize(buildBvh(one.boxes));
    cases.push_back(one);
  }
  cases.push_back(withTexWidth(
    test::blobCase("blobs 64x48x40, regions 8", rng, { 64, 48, 40 }, glm::ivec3(8), greedy), 1024));
  cases.push_back(withTexWidth(test::blobCase("blobs 97x80x71, regions 16x8x4, SAT", rng,
    { 97, 80, 71 }, { 16, 8, 4 }, sat), 1000));
  // The renderer's trees may be collapsed for the array-order walk
  // (BVHV_COLLAPSE): copies of three cases at three area ratios.
  for (const auto& [index, ratio] : { std::pair<std::size_t, double>{ 0, 0.6 },
         std::pair<std::size_t, double>{ 1, 0.3 }, std::pair<std::size_t, double>{ 5, 0.5 } })
  {
    BvhCase c = cases[index];
    c.name += ", collapsed at " + std::to_string(ratio);
    c.bvh = collapseForArrayWalk(c.bvh, ratio);
    c.collapsed = true;
    cases.push_back(c);
  }
  return cases;
}

RayCase makeRay(int r, std::mt19937& rng, const BvhCase& c)
{
  return test::makeRay(r, rng, c.dims, c.boxes);
}

float tolerance(float v)
{
  return 1e-4f * std::max(1.0f, std::fabs(v));
}

std::vector<Leaf> leaves(const LinearBvh& bvh, glm::vec3 gridMax, float margin)
{
  std::vector<Leaf> out;
  for (const GpuBvhNode& n : bvh.nodes)
  {
    if (n.link != kLeafLink)
      continue;
    Leaf l;
    for (int a = 0; a < 3; ++a)
    {
      // the shader's widening, in float: faces on the grid's boundary move
      // out to +-BVH_OUTSIDE, the others by the margin (no grid below 1e30:
      // no boundary faces)
      l.lo[a] = n.lo[a] == 0u && gridMax[a] < 1e30f ? -kBvhOutside : float(n.lo[a]) - margin;
      l.hi[a] = float(n.hi[a]) >= gridMax[a] ? kBvhOutside : float(n.hi[a]) + margin;
    }
    out.push_back(l);
  }
  return out;
}

bool leafExplains(
  const std::vector<Leaf>& ls, const RayCase& rc, float t, float enter, float exit)
{
  for (const Leaf& l : ls)
  {
    Interval iv;
    if (intersectBox(rc.ray, l.lo, l.hi, t, rc.tmax, iv) &&
      std::fabs(iv.enter - enter) <= tolerance(enter) && std::fabs(iv.exit - exit) <= tolerance(exit))
      return true;
  }
  return false;
}

} // namespace bvhv::glsl
