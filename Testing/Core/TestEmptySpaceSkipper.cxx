// SPDX-License-Identifier: BSD-3-Clause
// Incremental rebuilds: an edit that leaves the bits unchanged re-clusters
// nothing; one that changes them rebuilds clusters and BVH.
#include "EmptySpaceSkipper.h"
#include "RayTraversal.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

using namespace bvhv;

TEST(EmptySpaceSkipper, RebuildsOnlyWhenBitsChange)
{
  std::mt19937 rng(8);
  const glm::ivec3 dims(48, 40, 36);
  const std::vector<float> v = test::blobVolume(dims, rng);
  RegionGridConfig cfg;
  cfg.regionSize = glm::ivec3(8);
  EmptySpaceSkipper ess;
  ess.setRegionGrid(RegionGrid::build(test::floatView(v, dims), cfg));

  auto params = [](double rampStart, double peak) {
    ActivityParams p;
    p.transfers.push_back(
      { 0, samplePiecewiseLinear({ { rampStart, 0.0 }, { rampStart + 10, peak } }, 0.0, 260.0, 1024) });
    return p;
  };
  const ClusteringConfig clustering;
  EXPECT_TRUE(ess.update(params(150, 0.5), clustering));
  const auto first = ess.counters();
  EXPECT_EQ(first.clusterPasses, 1u);
  EXPECT_GT(ess.activeRegions(), 0u);
  EXPECT_LT(ess.activeRegions(), ess.regionGrid().regionCount());

  // Same support, other opacity values: same bits, nothing rebuilt.
  EXPECT_FALSE(ess.update(params(150, 0.9), clustering));
  EXPECT_EQ(ess.counters().activityPasses, 2u);
  EXPECT_EQ(ess.counters().clusterPasses, 1u);
  EXPECT_EQ(ess.counters().bvhBuilds, 1u);

  // A wider support: new bits, new boxes.
  EXPECT_TRUE(ess.update(params(60, 0.9), clustering));
  EXPECT_EQ(ess.counters().clusterPasses, 2u);
  EXPECT_EQ(ess.counters().bvhBuilds, 2u);
  EXPECT_EQ(validateLinearBvh(ess.bvh(), ess.voxelBoxes()), "");

  // Another clustering method on the same bits rebuilds too.
  ClusteringConfig sat;
  sat.method = ClusteringMethod::SatCubes;
  EXPECT_TRUE(ess.update(params(60, 0.9), sat));
  EXPECT_EQ(ess.counters().clusterPasses, 3u);
  EXPECT_GE(ess.boxes().size(), 1u);
  EXPECT_GT(ess.memoryBytes(), 0u);

  // A new volume invalidates everything.
  ess.setRegionGrid(RegionGrid::build(test::floatView(v, dims), cfg));
  EXPECT_TRUE(ess.update(params(60, 0.9), sat));
}

TEST(EmptySpaceSkipper, NothingActiveGivesEmptyBvh)
{
  std::vector<float> v(16 * 16 * 16, 1.0f);
  EmptySpaceSkipper ess;
  ess.setRegionGrid(RegionGrid::build(test::floatView(v, glm::ivec3(16)), RegionGridConfig{}));
  ActivityParams p;
  p.transfers.push_back({ 0, samplePiecewiseLinear({ { 100.0, 0.0 }, { 200.0, 1.0 } }, 0.0, 255.0, 256) });
  ess.update(p, ClusteringConfig{});
  EXPECT_TRUE(ess.bvh().empty());
  EXPECT_TRUE(activeIntervals(ess.bvh(), Ray{}, 0.0f, 100.0f).empty());
}
