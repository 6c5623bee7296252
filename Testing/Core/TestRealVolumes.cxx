// SPDX-License-Identifier: BSD-3-Clause
// The whole core on the real volumes of shared/DATA.md: activity is
// conservative voxel by voxel, both clusterings cover the active regions, ours
// needs no more boxes than the paper's, and the BVH traversal equals brute
// force. Prints tightness and sizes per volume. The cost model's ray-end
// march over the boxes only equals the full march.
#include "EmptySpaceSkipper.h"
#include "RayTraversal.h"
#include "SkipCost.h"
#include "TestHelpers.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <random>

using namespace bvhv;

namespace
{

double voxel(const test::OwnedVolume& v, std::size_t i)
{
  return scalarAt(v.view, i);
}

} // namespace

class RealVolume : public ::testing::TestWithParam<std::string>
{
};

TEST_P(RealVolume, CoreInvariantsHold)
{
  const test::OwnedVolume vol = test::loadVolume(GetParam());
  const glm::ivec3 d = vol.view.dims;
  // A TF hiding the lowest 15% of the range (air, background), ramping to 0.8.
  const double lo = vol.scalarMin, hi = vol.scalarMax;
  const double t0 = lo + 0.15 * (hi - lo);
  const OpacityTable table =
    samplePiecewiseLinear({ { t0, 0.0 }, { t0 + 0.1 * (hi - lo), 0.8 } }, lo, hi, 1024);
  const OpacityQuery query(table);
  ActivityParams params;
  params.transfers.push_back({ 0, table });

  for (int size : { 8, 32 })
  {
    RegionGridConfig cfg;
    cfg.regionSize = glm::ivec3(size);
    EmptySpaceSkipper ess;
    ess.setRegionGrid(RegionGrid::build(vol.view, cfg));
    ess.update(params, ClusteringConfig{});
    const RegionGrid& g = ess.regionGrid();
    const ActivityMask& m = ess.activity();

    // Conservative: every voxel that can read positive opacity lies only in active regions.
    std::vector<char> holds(g.regionCount(), 0);
    std::size_t positive = 0;
    for (int k = 0; k < d.z; ++k)
      for (int j = 0; j < d.y; ++j)
        for (int i = 0; i < d.x; ++i)
        {
          const double v = voxel(vol, (static_cast<std::size_t>(k) * d.y + j) * d.x + i);
          if (!query.anyPositive(v, v))
            continue;
          ++positive;
          // Regions whose apron box [r*S-1, (r+1)*S+1] holds voxel (i, j, k).
          const glm::ivec3 p(i, j, k);
          glm::ivec3 r0, r1;
          for (int a = 0; a < 3; ++a)
          {
            r0[a] = std::max(0, (p[a] - 1 - 1) / size);
            r1[a] = std::min(g.regionCounts()[a] - 1, (p[a] + 1) / size);
          }
          holds[g.index(glm::min(p / size, g.regionCounts() - 1))] = 1;
          for (int z = r0.z; z <= r1.z; ++z)
            for (int y = r0.y; y <= r1.y; ++y)
              for (int x = r0.x; x <= r1.x; ++x)
              {
                glm::ivec3 blo, bhi;
                g.regionBounds(glm::ivec3(x, y, z), blo, bhi);
                if (glm::all(glm::greaterThanEqual(p, blo - 1)) && glm::all(glm::lessThanEqual(p, bhi + 1)))
                {
                  ASSERT_TRUE(m.test(glm::ivec3(x, y, z))) << GetParam() << " voxel " << i << "," << j << "," << k;
                }
              }
        }
    const std::size_t holding = static_cast<std::size_t>(std::count(holds.begin(), holds.end(), 1));

    const auto greedy = clusterRegions(m, { ClusteringMethod::GreedyBoxes, 64, 0.0 });
    const auto sat = clusterRegions(m, { ClusteringMethod::SatCubes, 64, 0.0 });
    std::uint64_t coveredG = 0, coveredS = 0;
    for (const auto& b : greedy)
      coveredG += b.volume();
    for (const auto& b : sat)
      coveredS += b.volume();
    EXPECT_EQ(coveredG, m.activeCount());
    EXPECT_EQ(coveredS, m.activeCount());
    EXPECT_LE(greedy.size(), sat.size());
    EXPECT_EQ(validateBvh(buildBvh(ess.voxelBoxes()), ess.voxelBoxes()), "");

    // Traversal equals brute force on random rays through the volume.
    std::mt19937 rng(size);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const glm::vec3 ext = glm::vec3(d - 1);
    int mismatches = 0;
    for (int r = 0; r < 1000; ++r)
    {
      Ray ray;
      ray.origin = glm::vec3(u(rng), u(rng), u(rng)) * ext * 3.0f - ext;
      ray.direction = glm::normalize(ext * 0.5f - ray.origin + glm::vec3(u(rng), u(rng), u(rng)) * 20.0f);
      const auto a = activeIntervals(ess.bvh(), ray, 0.0f, 1e5f);
      const auto b = bruteForceIntervals(ess.voxelBoxes(), ray, 0.0f, 1e5f);
      mismatches += a.size() != b.size() ||
        !std::equal(a.begin(), a.end(), b.begin(), [](const Interval& x, const Interval& y) {
          return x.enter == y.enter && x.exit == y.exit;
        });
    }
    EXPECT_EQ(mismatches, 0);
    std::printf("%-10s %3d^3: regions %zu active %zu (%.1f%%) holding-positive %zu tightness %.3f "
                "| boxes greedy %zu sat %zu | positive voxels %zu\n",
      GetParam().c_str(), size, g.regionCount(), m.activeCount(),
      100.0 * m.activeCount() / g.regionCount(), holding,
      holding ? double(m.activeCount()) / holding : 0.0, greedy.size(), sat.size(), positive);
  }
}

TEST_P(RealVolume, RayEndsOverTheBoxesEqualTheFullMarch)
{
  // The cost model marches each ray's opacity only inside the boxes of an
  // activity made from the same opacity function (rayEnd with `skip`); the
  // end must be the full march's, bit for bit: for plain and tight boxes,
  // rays from outside the volume and rays starting on its faces (as the
  // mapper's cost rays do), opaque and faint TFs.
  const test::OwnedVolume vol = test::loadVolume(GetParam());
  const glm::ivec3 d = vol.view.dims;
  const double lo = vol.scalarMin, hi = vol.scalarMax;
  const double t0 = lo + 0.15 * (hi - lo);
  for (double peak : { 0.8, 0.02 })
  {
    const OpacityTable table =
      samplePiecewiseLinear({ { t0, 0.0 }, { t0 + 0.1 * (hi - lo), peak } }, lo, hi, 1024);
    ActivityParams params;
    params.transfers.push_back({ 0, table });
    for (int blockFactor : { 1, 2 })
    {
      RegionGridConfig cfg;
      cfg.regionSize = glm::ivec3(4);
      EmptySpaceSkipper ess;
      ess.setRegionGrid(RegionGrid::build(vol.view, cfg));
      ClusteringConfig clustering;
      clustering.blockFactor = blockFactor;
      ess.update(params, clustering);
      ASSERT_FALSE(ess.bvh().empty()) << GetParam();
      std::mt19937 rng(blockFactor * 7 + (peak > 0.5 ? 1 : 0));
      int mismatches = 0, stopped = 0, rays = 0;
      for (int r = 0; r < 600; ++r)
      {
        Ray ray;
        Interval box;
        if (!test::rayThroughVolume(rng, d, ray, box))
        {
          continue;
        }
        float last = std::floor(box.exit);
        if (r % 2 == 1) // on the entry face, as the mapper's cost rays start
        {
          ray.origin += box.enter * ray.direction;
          last = std::floor(box.exit - box.enter);
        }
        const float full = rayEnd(vol.view, table, ray, last);
        const float skipped = rayEnd(vol.view, table, ray, last, &ess.bvh());
        mismatches += full != skipped;
        stopped += full < last;
        ++rays;
        if (full != skipped && mismatches <= 3)
        {
          ADD_FAILURE() << GetParam() << " peak " << peak << " blockFactor " << blockFactor
                        << " ray " << r << ": full march ends at " << full << ", over the boxes "
                        << skipped << " (last " << last << ")";
        }
      }
      EXPECT_EQ(mismatches, 0);
      std::printf("%-10s ray ends, peak %.2f, %s boxes: %d rays, %d stop early, %d differ\n",
        GetParam().c_str(), peak, blockFactor == 2 ? "tight" : "plain", rays, stopped, mismatches);
      if (peak > 0.5)
      {
        EXPECT_GT(stopped, rays / 10) << "too few rays reach the opacity limit to test the ends";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(DataMd, RealVolume,
  ::testing::Values("ch2", "ch2better", "aal", "inia19", "mni152", "frog", "lung1", "lung2", "cthead", "stent"));
