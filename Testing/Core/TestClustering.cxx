// SPDX-License-Identifier: BSD-3-Clause
// Both clusterings cover exactly the active regions with disjoint boxes;
// partial boxes stay within their empty-volume bound; ours never needs more
// boxes than the paper's cubes.
#include "Clustering.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <random>

using namespace bvhv;

namespace
{

ActivityMask randomMask(std::mt19937& rng, glm::ivec3 n, double density, int blobs)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ActivityMask m(n);
  std::vector<glm::dvec4> c;
  for (int b = 0; b < blobs; ++b)
    c.emplace_back(u(rng) * n.x, u(rng) * n.y, u(rng) * n.z, 1.0 + u(rng) * 0.4 * n.x);
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y)
      for (int x = 0; x < n.x; ++x)
      {
        bool on = u(rng) < density; // speckle
        for (const auto& b : c)
          on |= glm::length(glm::dvec3(x, y, z) - glm::dvec3(b)) < b.w;
        m.set(m.index(glm::ivec3(x, y, z)), on);
      }
  return m;
}

/// Checks disjointness and coverage; returns regions covered that are inactive.
std::size_t checkCover(const ActivityMask& m, const std::vector<RegionBox>& boxes, bool exact)
{
  const glm::ivec3 n = m.counts();
  std::vector<int> owner(m.size(), 0);
  std::size_t extra = 0;
  for (const RegionBox& b : boxes)
  {
    EXPECT_TRUE(glm::all(glm::lessThan(b.lo, b.hi)));
    EXPECT_TRUE(glm::all(glm::greaterThanEqual(b.lo, glm::ivec3(0))));
    EXPECT_TRUE(glm::all(glm::lessThanEqual(b.hi, n)));
    std::uint32_t act = 0;
    for (int z = b.lo.z; z < b.hi.z; ++z)
      for (int y = b.lo.y; y < b.hi.y; ++y)
        for (int x = b.lo.x; x < b.hi.x; ++x)
        {
          const std::size_t i = m.index(glm::ivec3(x, y, z));
          owner[i]++;
          act += m.test(i);
          extra += !m.test(i);
        }
    EXPECT_EQ(act, b.activeRegions);
    if (exact)
    {
      EXPECT_EQ(act, b.volume());
    }
  }
  for (std::size_t i = 0; i < m.size(); ++i)
  {
    EXPECT_LE(owner[i], 1) << "boxes overlap at region " << i;
    if (m.test(i))
    {
      EXPECT_EQ(owner[i], 1) << "active region " << i << " not covered";
    }
  }
  return extra;
}

} // namespace

TEST(Clustering, BothMethodsCoverExactlyAndDisjointly)
{
  std::mt19937 rng(3);
  std::size_t sat = 0, greedy = 0;
  for (int trial = 0; trial < 30; ++trial)
  {
    std::uniform_int_distribution<int> d(1, 70);
    const glm::ivec3 n(d(rng), d(rng), d(rng));
    const ActivityMask m = randomMask(rng, n, trial % 3 == 0 ? 0.3 : 0.02, 1 + trial % 5);
    const auto a = clusterRegions(m, { ClusteringMethod::SatCubes, 64, 0.0 });
    const auto b = clusterRegions(m, { ClusteringMethod::GreedyBoxes, 64, 0.0 });
    EXPECT_EQ(checkCover(m, a, true), 0u);
    EXPECT_EQ(checkCover(m, b, true), 0u);
    for (const RegionBox& box : a)
    {
      const glm::ivec3 e = box.hi - box.lo;
      EXPECT_TRUE(e.x == e.y && e.y == e.z && (e.x & (e.x - 1)) == 0) << "SAT box is no power-of-two cube";
    }
    EXPECT_LE(b.size(), a.size()) << "trial " << trial;
    sat += a.size();
    greedy += b.size();
  }
  std::printf("random masks: SAT cubes %zu boxes, greedy %zu boxes (%.1f%%)\n", sat, greedy,
    100.0 * greedy / std::max<std::size_t>(sat, 1));
}

TEST(Clustering, PartialBoxesStayWithinBound)
{
  std::mt19937 rng(11);
  for (double f : { 0.1, 0.25, 0.5 })
  {
    std::size_t exactBoxes = 0, partialBoxes = 0, extra = 0, active = 0;
    for (int trial = 0; trial < 20; ++trial)
    {
      const glm::ivec3 n(40, 33, 27);
      const ActivityMask m = randomMask(rng, n, 0.1, 4);
      const auto exact = clusterRegions(m, { ClusteringMethod::GreedyBoxes, 64, 0.0 });
      const auto part = clusterRegions(m, { ClusteringMethod::GreedyBoxes, 64, f });
      extra += checkCover(m, part, false);
      for (const RegionBox& b : part)
        EXPECT_LE(double(b.volume() - b.activeRegions), f * double(b.volume()) + 1e-9);
      exactBoxes += exact.size();
      partialBoxes += part.size();
      active += m.activeCount();
    }
    // The documented bound on the whole: extra <= f / (1 - f) * active.
    EXPECT_LE(double(extra), f / (1 - f) * double(active));
    EXPECT_LT(partialBoxes, exactBoxes);
    std::printf("f=%.2f: boxes %zu -> %zu, empty regions added %.1f%% of active\n", f, exactBoxes,
      partialBoxes, 100.0 * extra / active);
  }
}

TEST(Clustering, EdgeCases)
{
  for (glm::ivec3 n : { glm::ivec3(1), glm::ivec3(1, 1, 130), glm::ivec3(129, 1, 1), glm::ivec3(64) })
  {
    ActivityMask empty(n), full(n, true);
    for (ClusteringMethod method : { ClusteringMethod::SatCubes, ClusteringMethod::GreedyBoxes })
    {
      EXPECT_TRUE(clusterRegions(empty, { method, 64, 0.0 }).empty());
      const auto boxes = clusterRegions(full, { method, 64, 0.0 });
      EXPECT_EQ(checkCover(full, boxes, true), 0u);
      if (method == ClusteringMethod::GreedyBoxes)
      {
        // A full grid is one box per slab of 32 region layers.
        EXPECT_EQ(boxes.size(), static_cast<std::size_t>((n.z + 31) / 32));
        // The same boxes whatever the thread count.
        const auto threaded = clusterRegions(full, { method, 64, 0.0 }, threadParallelFor(3));
        ASSERT_EQ(threaded.size(), boxes.size());
        for (std::size_t i = 0; i < boxes.size(); ++i)
          EXPECT_TRUE(threaded[i].lo == boxes[i].lo && threaded[i].hi == boxes[i].hi);
      }
    }
  }
  ActivityMask m(glm::ivec3(4));
  EXPECT_THROW(clusterRegions(m, { ClusteringMethod::SatCubes, 48, 0.0 }), std::invalid_argument);
  EXPECT_THROW(clusterRegions(m, { ClusteringMethod::GreedyBoxes, 64, 0.95 }), std::invalid_argument);
}
