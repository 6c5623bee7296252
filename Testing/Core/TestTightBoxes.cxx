// SPDX-License-Identifier: BSD-3-Clause
// Tight boxes (ClusteringConfig::blockFactor): blocks of F^3 regions are
// clustered and each box shrinks to its active regions. Checked exhaustively
// on random scenes: the block mask is the OR of its regions and a subset of
// the coarse grid's own activity; every active region's closed voxel box lies
// inside a tight box; every tight box lies inside its block box.
#include "EmptySpaceSkipper.h"
#include "RayTraversal.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cstdio>
#include <stdexcept>

using namespace bvhv;

namespace
{

bool inside(const VoxelBox& a, const VoxelBox& b)
{
  return glm::all(glm::greaterThanEqual(a.lo, b.lo)) && glm::all(glm::lessThanEqual(a.hi, b.hi));
}

long voxels(const VoxelBox& b)
{
  return long(b.hi.x - b.lo.x + 1) * (b.hi.y - b.lo.y + 1) * (b.hi.z - b.lo.z + 1);
}

ActivityParams rampParams(std::mt19937& rng)
{
  ActivityParams p;
  p.transfers.push_back({ 0, samplePiecewiseLinear(test::randomTransfer(0.0, 260.0, rng), 0.0, 260.0, 1024) });
  return p;
}

} // namespace

TEST(TightBoxes, ReduceIsTheOrOfEachBlock)
{
  std::mt19937 rng(5);
  std::bernoulli_distribution bit(0.07);
  for (glm::ivec3 n : { glm::ivec3(1), glm::ivec3(7, 5, 3), glm::ivec3(64, 3, 9), glm::ivec3(65, 17, 2) })
  {
    ActivityMask fine(n);
    for (std::size_t i = 0; i < fine.size(); ++i)
    {
      fine.set(i, bit(rng));
    }
    EXPECT_EQ(reduceActivity(fine, 1), fine);
    for (int f : { 2, 3, 4 })
    {
      const ActivityMask m = reduceActivity(fine, f);
      ASSERT_EQ(m.counts(), (n + f - 1) / f);
      for (int z = 0; z < m.counts().z; ++z)
        for (int y = 0; y < m.counts().y; ++y)
          for (int x = 0; x < m.counts().x; ++x)
          {
            bool any = false;
            for (int k = z * f; k < std::min(n.z, z * f + f); ++k)
              for (int j = y * f; j < std::min(n.y, y * f + f); ++j)
                for (int i = x * f; i < std::min(n.x, x * f + f); ++i)
                  any = any || fine.test(glm::ivec3(i, j, k));
            ASSERT_EQ(m.test(glm::ivec3(x, y, z)), any) << "block " << x << "," << y << "," << z << " f " << f;
          }
    }
  }
  EXPECT_THROW(reduceActivity(ActivityMask(glm::ivec3(2)), 0), std::invalid_argument);
}

TEST(TightBoxes, CoverEveryActiveRegionInsideTheBlockBoxes)
{
  std::mt19937 rng(11);
  long fineCells = 0, blockCells = 0, tightCells = 0, coarseCells = 0, coarseBoxCells = 0;
  std::size_t tightBoxes = 0, coarseBoxes = 0;
  for (int trial = 0; trial < 24; ++trial)
  {
    const glm::ivec3 dims = trial % 3 == 0 ? glm::ivec3(61, 40, 33) : (trial % 3 == 1 ? glm::ivec3(33, 65, 17) : glm::ivec3(20, 9, 50));
    const std::vector<float> v = test::blobVolume(dims, rng);
    const int fineSize = trial % 2 ? 4 : 3;
    const int factor = trial % 4 < 2 ? 2 : 3;
    RegionGridConfig fineCfg;
    fineCfg.regionSize = glm::ivec3(fineSize);
    fineCfg.apron = 1 + trial % 2;
    RegionGridConfig coarseCfg = fineCfg;
    coarseCfg.regionSize = glm::ivec3(fineSize * factor);
    const ActivityParams p = rampParams(rng);

    ClusteringConfig tight;
    tight.blockFactor = factor;
    tight.maxEmptyFraction = trial % 5 == 0 ? 0.3 : 0.0;
    EmptySpaceSkipper ess;
    ess.setRegionGrid(RegionGrid::build(test::floatView(v, dims), fineCfg));
    ess.update(p, tight);
    EmptySpaceSkipper coarse;
    coarse.setRegionGrid(RegionGrid::build(test::floatView(v, dims), coarseCfg));
    ClusteringConfig plain;
    plain.maxEmptyFraction = tight.maxEmptyFraction;
    coarse.update(p, plain);

    const ActivityMask& fine = ess.activity();
    const ActivityMask blocks = reduceActivity(fine, factor);
    const ActivityMask& own = coarse.activity();
    ASSERT_EQ(blocks.counts(), own.counts());
    for (std::size_t i = 0; i < blocks.size(); ++i)
    {
      ASSERT_TRUE(!blocks.test(i) || own.test(i)) << "block " << i << " active, coarse region not";
    }

    const auto& boxes = ess.boxes();
    const auto& vboxes = ess.voxelBoxes();
    ASSERT_EQ(boxes.size(), vboxes.size());
    ASSERT_EQ(validateLinearBvh(ess.bvh(), vboxes), "");
    for (std::size_t b = 0; b < boxes.size(); ++b)
    {
      ASSERT_LE(vboxes[b].lo.x, vboxes[b].hi.x);
      EXPECT_TRUE(inside(vboxes[b], voxelBounds(boxes[b], coarseCfg.regionSize, dims))) << "box " << b;
    }
    // The closed voxel boxes of the active regions, once per trial.
    const glm::ivec3 n = fine.counts();
    std::vector<VoxelBox> fineBoxes;
    std::vector<glm::ivec3> fineIds;
    for (int z = 0; z < n.z; ++z)
      for (int y = 0; y < n.y; ++y)
        for (int x = 0; x < n.x; ++x)
          if (fine.test(glm::ivec3(x, y, z)))
          {
            VoxelBox r;
            ess.regionGrid().regionBounds(glm::ivec3(x, y, z), r.lo, r.hi);
            fineBoxes.push_back(r);
            fineIds.emplace_back(x, y, z);
          }
    for (std::size_t i = 0; i < fineBoxes.size(); ++i)
    {
      bool covered = false;
      for (const VoxelBox& t : vboxes)
        covered = covered || inside(fineBoxes[i], t);
      const glm::ivec3 id = fineIds[i];
      ASSERT_TRUE(covered) << "active region " << id.x << "," << id.y << "," << id.z << " in no tight box, trial " << trial;
    }

    // Rays: the tight BVH's intervals hold every sample the fine BVH's do.
    for (int r = 0; r < 40; ++r)
    {
      std::uniform_real_distribution<float> u(-0.5f, 1.5f);
      Ray ray;
      ray.origin = glm::vec3(u(rng), u(rng), u(rng)) * glm::vec3(dims);
      ray.direction = glm::normalize(glm::vec3(dims) * 0.5f - ray.origin + glm::vec3(u(rng), u(rng), u(rng)) * 8.0f);
      const auto fineIv = bruteForceIntervals(fineBoxes, ray, 0.0f, 1e4f);
      const auto tightIv = activeIntervals(ess.bvh(), ray, 0.0f, 1e4f);
      for (const Interval& iv : fineIv)
      {
        const float t = 0.5f * (iv.enter + iv.exit);
        bool in = false;
        for (const Interval& w : tightIv)
          in = in || (w.enter <= t && t <= w.exit);
        ASSERT_TRUE(in) << "ray " << r << " t " << t << " trial " << trial;
      }
    }

    fineCells += static_cast<long>(fine.activeCount());
    blockCells += static_cast<long>(blocks.activeCount());
    coarseCells += static_cast<long>(own.activeCount());
    for (const VoxelBox& t : vboxes)
      tightCells += voxels(t);
    for (const VoxelBox& t : coarse.voxelBoxes())
      coarseBoxCells += voxels(t);
    tightBoxes += boxes.size();
    coarseBoxes += coarse.boxes().size();
  }
  std::printf("active: fine regions %ld, blocks %ld, coarse regions %ld; boxes tight %zu, coarse %zu; "
              "box voxels tight %ld, coarse %ld\n",
    fineCells, blockCells, coarseCells, tightBoxes, coarseBoxes, tightCells, coarseBoxCells);
  // Neighbouring regions share their boundary voxels, so their ranges meet and
  // the block mask equals the coarse grid's own (printed above): the gain is
  // in the bounds, not in the bits.
  EXPECT_LE(blockCells, coarseCells);
  EXPECT_LT(tightCells, coarseBoxCells) << "no box got tighter: the test proves nothing";
}

TEST(TightBoxes, ChangingTheFactorRebuilds)
{
  std::mt19937 rng(3);
  const glm::ivec3 dims(40, 40, 40);
  const std::vector<float> v = test::blobVolume(dims, rng);
  RegionGridConfig cfg;
  cfg.regionSize = glm::ivec3(4);
  EmptySpaceSkipper ess;
  ess.setRegionGrid(RegionGrid::build(test::floatView(v, dims), cfg));
  const ActivityParams p = rampParams(rng);
  ClusteringConfig c;
  EXPECT_TRUE(ess.update(p, c));
  EXPECT_FALSE(ess.update(p, c));
  c.blockFactor = 2;
  EXPECT_TRUE(ess.update(p, c));
  EXPECT_EQ(ess.counters().clusterPasses, 2u);
  c.blockFactor = 0;
  EXPECT_THROW(ess.update(p, c), std::invalid_argument);
}
