// SPDX-License-Identifier: BSD-3-Clause
// Incremental rebuilds: an edit that leaves the bits unchanged re-clusters
// nothing; one that changes them rebuilds clusters and BVH. Owners: each
// keeps its own bits, boxes and BVH over the one grid.
#include "EmptySpaceSkipper.h"
#include "RayTraversal.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cstring>

using namespace bvhv;

namespace
{

ActivityParams params(double rampStart, double peak)
{
  ActivityParams p;
  p.transfers.push_back(
    { 0, samplePiecewiseLinear({ { rampStart, 0.0 }, { rampStart + 10, peak } }, 0.0, 260.0, 1024) });
  return p;
}

struct Blob
{
  glm::ivec3 dims{ 48, 40, 36 };
  std::vector<float> v;
  RegionGridConfig cfg;
  Blob()
  {
    std::mt19937 rng(8);
    v = test::blobVolume(dims, rng);
    cfg.regionSize = glm::ivec3(8);
  }
  RegionGrid grid() const { return RegionGrid::build(test::floatView(v, dims), cfg); }
};

bool sameBoxes(const std::vector<RegionBox>& a, const std::vector<RegionBox>& b)
{
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const RegionBox& x, const RegionBox& y) {
    return x.lo == y.lo && x.hi == y.hi && x.activeRegions == y.activeRegions;
  });
}

bool sameNodes(const LinearBvh& a, const LinearBvh& b)
{
  return a.nodes.size() == b.nodes.size() &&
    (a.nodes.empty() ||
      std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(GpuBvhNode)) == 0);
}

} // namespace

TEST(EmptySpaceSkipper, RebuildsOnlyWhenBitsChange)
{
  const Blob blob;
  EmptySpaceSkipper ess;
  ess.setRegionGrid(blob.grid());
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

  // Wrapping the low faces (a vtkRectilinearGrid's lookup) on the same bits
  // rebuilds; the tree holds the wrapped boxes, and they are the face copies.
  ClusteringConfig wrapped = sat;
  wrapped.wrapLowFaces = true;
  const std::size_t unwrapped = ess.voxelBoxes().size();
  EXPECT_TRUE(ess.update(params(60, 0.9), wrapped));
  EXPECT_LT(ess.boxes().size(), ess.voxelBoxes().size()); // the blob touches a face
  std::vector<VoxelBox> expected(ess.voxelBoxes().begin(), ess.voxelBoxes().begin() + unwrapped);
  wrapLowFaces(expected, blob.dims);
  ASSERT_EQ(expected.size(), ess.voxelBoxes().size());
  for (std::size_t i = 0; i < expected.size(); ++i)
  {
    EXPECT_EQ(expected[i].lo, ess.voxelBoxes()[i].lo);
    EXPECT_EQ(expected[i].hi, ess.voxelBoxes()[i].hi);
  }
  EXPECT_EQ(validateLinearBvh(ess.bvh(), ess.voxelBoxes()), "");
  EXPECT_FALSE(ess.update(params(60, 0.9), wrapped));

  // A collapsed tree (collapseAreaRatio) on the same bits rebuilds: the
  // same boxes, the tree collapseForArrayWalk makes of the binary one.
  const LinearBvh binary = ess.bvh();
  const std::vector<VoxelBox> boxesBefore = ess.voxelBoxes();
  ClusteringConfig collapsed = wrapped;
  collapsed.collapseAreaRatio = 0.5;
  EXPECT_TRUE(ess.update(params(60, 0.9), collapsed));
  EXPECT_EQ(ess.voxelBoxes().size(), boxesBefore.size());
  EXPECT_EQ(validateLinearBvh(ess.bvh(), ess.voxelBoxes()), "");
  const LinearBvh want = collapseForArrayWalk(binary, 0.5);
  ASSERT_EQ(ess.bvh().nodes.size(), want.nodes.size());
  EXPECT_LT(want.nodes.size(), binary.nodes.size());
  EXPECT_EQ(std::memcmp(ess.bvh().nodes.data(), want.nodes.data(),
              want.nodes.size() * sizeof(GpuBvhNode)),
    0);
  EXPECT_FALSE(ess.update(params(60, 0.9), collapsed));

  // A new volume invalidates everything.
  ess.setRegionGrid(blob.grid());
  EXPECT_TRUE(ess.update(params(60, 0.9), sat));
}

TEST(EmptySpaceSkipper, OwnersKeepTheirOwnState)
{
  // One grid drawn by two owners with different TFs (a mapper shared by two
  // vtkVolumes): drawing them in turn rebuilds nothing after the first time,
  // and each owner's result equals a fresh skipper's.
  const Blob blob;
  const ClusteringConfig clustering;
  EmptySpaceSkipper fresh[2];
  const ActivityParams tf[2] = { params(150, 0.5), params(60, 0.9) };
  for (int i = 0; i < 2; ++i)
  {
    fresh[i].setRegionGrid(blob.grid());
    fresh[i].update(tf[i], clustering);
  }
  ASSERT_FALSE(fresh[0].activity() == fresh[1].activity());

  EmptySpaceSkipper ess;
  ess.setRegionGrid(blob.grid());
  int owners[2];
  unsigned long long builds[2] = { 0, 0 };
  for (int frame = 0; frame < 3; ++frame)
  {
    for (int i = 0; i < 2; ++i)
    {
      ess.select(&owners[i]);
      EXPECT_EQ(ess.update(tf[i], clustering), frame == 0) << "frame " << frame << " owner " << i;
      EXPECT_TRUE(ess.activity() == fresh[i].activity());
      EXPECT_TRUE(sameBoxes(ess.boxes(), fresh[i].boxes()));
      EXPECT_TRUE(sameNodes(ess.bvh(), fresh[i].bvh()));
      if (frame == 0)
      {
        builds[i] = ess.build();
      }
      EXPECT_EQ(ess.build(), builds[i]); // a GPU copy stays current
    }
  }
  EXPECT_NE(builds[0], builds[1]);
  EXPECT_NE(builds[0], 0u);
  EXPECT_EQ(ess.counters().clusterPasses, 2u);
  EXPECT_EQ(ess.counters().bvhBuilds, 2u);
  EXPECT_EQ(ess.ownerCount(), 3u); // nullptr's and two

  // Tags follow their owner.
  ess.select(&owners[0]);
  ess.setTag("a");
  ess.select(&owners[1]);
  EXPECT_EQ(ess.tag(), "");
  ess.select(&owners[0]);
  EXPECT_EQ(ess.tag(), "a");

  // Memory counts both owners' state.
  const std::size_t both = ess.memoryBytes();
  ess.drop(&owners[1]);
  EXPECT_EQ(ess.ownerCount(), 2u);
  EXPECT_LT(ess.memoryBytes(), both);
  EXPECT_EQ(ess.tag(), "a"); // dropping another owner keeps the current one

  // Dropping the current owner makes nullptr's current; a dropped owner
  // starts again from nothing.
  ess.drop(&owners[0]);
  EXPECT_EQ(ess.ownerCount(), 1u);
  EXPECT_EQ(ess.tag(), "");
  EXPECT_TRUE(ess.bvh().empty());
  ess.select(&owners[0]);
  EXPECT_TRUE(ess.update(tf[0], clustering));
  EXPECT_TRUE(sameNodes(ess.bvh(), fresh[0].bvh()));

  // A new grid clears every owner's state and tag.
  ess.setTag("b");
  ess.setRegionGrid(blob.grid());
  EXPECT_EQ(ess.tag(), "");
  EXPECT_EQ(ess.build(), 0u);
  EXPECT_TRUE(ess.update(tf[0], clustering));

  // Copies keep the current owner (no pointer into the other's map).
  EmptySpaceSkipper copy = ess;
  ess.drop(&owners[0]);
  EXPECT_TRUE(sameNodes(copy.bvh(), fresh[0].bvh()));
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
