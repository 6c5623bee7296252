// SPDX-License-Identifier: BSD-3-Clause
/// @file BvhTestCases.h
/// @brief BVHs to walk: disjoint boxes of a random mask or of a blob volume
/// through the real clustering (maskCase, blobCase; TestFirstLeaves and
/// TestGlslBvhQuery build their sets from them), and TestFirstLeaves' set
/// (makeCases: greedy and SAT, a single box, rows of touching unit boxes)
/// with its ray maker (TestRays.h) and failure printers.
#pragma once

#include "Bvh.h"
#include "Clustering.h"
#include "EmptySpaceSkipper.h"
#include "LinearBvh.h"
#include "RayTraversal.h"
#include "TestHelpers.h"
#include "TestRays.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <random>
#include <string>
#include <vector>

namespace bvhv::test
{

struct Case
{
  std::string name;
  glm::ivec3 dims;
  std::vector<VoxelBox> boxes;
  LinearBvh bvh;
};

/// Disjoint region boxes of a random mask, through the real clustering (as
/// Testing/Core/TestBvh.cxx builds them).
inline Case maskCase(const std::string& name, std::mt19937& rng, glm::ivec3 regions, glm::ivec3 size,
  glm::ivec3 dims, double density, const ClusteringConfig& clustering)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ActivityMask m(regions);
  for (std::size_t i = 0; i < m.size(); ++i)
    m.set(i, u(rng) < density);
  Case c;
  c.name = name;
  c.dims = dims;
  for (const RegionBox& b : clusterRegions(m, clustering))
    c.boxes.push_back(voxelBounds(b, size, dims));
  c.bvh = linearize(buildBvh(c.boxes));
  return c;
}

/// A blob volume through the whole pipeline (TestHelpers.h's volume and
/// transfer functions with zero gaps).
inline Case blobCase(const std::string& name, std::mt19937& rng, glm::ivec3 dims, glm::ivec3 regionSize,
  const ClusteringConfig& clustering)
{
  const std::vector<float> v = test::blobVolume(dims, rng, 8);
  RegionGridConfig cfg;
  cfg.regionSize = regionSize;
  EmptySpaceSkipper ess;
  ess.setRegionGrid(RegionGrid::build(test::floatView(v, dims), cfg));
  for (int attempt = 0; attempt < 20; ++attempt)
  {
    ActivityParams p;
    p.transfers.push_back(
      { 0, samplePiecewiseLinear(test::randomTransfer(0.0, 260.0, rng), 0.0, 260.0, 1024) });
    ess.update(p, clustering);
    const std::size_t n = ess.regionGrid().regionCount();
    if (ess.activeRegions() > n / 10 && ess.activeRegions() < n * 8 / 10)
      break;
  }
  Case c;
  c.name = name;
  c.dims = dims;
  c.boxes = ess.voxelBoxes();
  c.bvh = ess.bvh();
  return c;
}

/// Disjoint region boxes of a random mask (30% active), through the real
/// clustering: maskCase's boxes.
inline std::vector<VoxelBox> randomBoxes(
  std::mt19937& rng, glm::ivec3 regions, glm::ivec3 size, glm::ivec3 dims)
{
  ClusteringConfig greedy;
  return maskCase("random", rng, regions, size, dims, 0.3, greedy).boxes;
}

/// Merged intervals: equal to `b` element for element, sorted and disjoint.
inline void expectSame(const std::vector<Interval>& a, const std::vector<Interval>& b, const Ray& r)
{
  ASSERT_EQ(a.size(), b.size()) << "ray o=(" << r.origin.x << "," << r.origin.y << "," << r.origin.z
                                << ") d=(" << r.direction.x << "," << r.direction.y << "," << r.direction.z << ")";
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(a[i].enter, b[i].enter);
    EXPECT_EQ(a[i].exit, b[i].exit);
    if (i)
    {
      EXPECT_LT(a[i - 1].exit, a[i].enter); // sorted and disjoint
    }
  }
}

/// `rays` random rays from `eye`: both trees' first 32 leaves enter at the
/// same t, in the same order (two layouts of the same leaves).
inline void expectSameEntersFromEye(const LinearBvh& a, const LinearBvh& b, glm::vec3 eye,
  std::mt19937& rng, int rays, const std::string& what)
{
  std::uniform_real_distribution<float> v(-1.0f, 1.0f);
  for (int r = 0; r < rays; ++r)
  {
    Ray ray{ eye, glm::normalize(glm::vec3(v(rng), v(rng), v(rng)) + 1e-3f) };
    std::vector<Interval> la, lb;
    firstLeaves(a, ray, 0.0f, 1e4f, 32, la);
    firstLeaves(b, ray, 0.0f, 1e4f, 32, lb);
    ASSERT_EQ(la.size(), lb.size()) << what << " ray " << r;
    for (std::size_t j = 0; j < la.size(); ++j)
      EXPECT_EQ(la[j].enter, lb[j].enter) << what << " ray " << r << " leaf " << j;
  }
}


inline std::vector<Case> makeCases()
{
  std::mt19937 rng(2718);
  ClusteringConfig greedy;
  ClusteringConfig loose;
  loose.maxEmptyFraction = 0.3;
  ClusteringConfig sat;
  sat.method = ClusteringMethod::SatCubes;
  std::vector<Case> cases;
  cases.push_back(maskCase("mask 10x12x9 of 3x5x7", rng, { 10, 12, 9 }, { 3, 5, 7 },
    glm::ivec3(10, 12, 9) * glm::ivec3(3, 5, 7), 0.3, greedy));
  cases.push_back(maskCase("mask 16^3 of 8^3 ragged, SAT", rng, { 16, 16, 16 }, glm::ivec3(8),
    glm::ivec3(16 * 8 - 2), 0.5, sat));
  cases.push_back(maskCase("mask 30x7x20 of 4x16x2, 30% empty", rng, { 30, 7, 20 },
    { 4, 16, 2 }, glm::ivec3(30 * 4, 7 * 16, 20 * 2 - 1), 0.15, loose));
  cases.push_back(maskCase("mask 24^3 of 1^3", rng, { 24, 24, 24 }, glm::ivec3(1),
    glm::ivec3(25), 0.2, greedy));
  cases.push_back(maskCase("mask 32^3 of 2^3, 50%, SAT", rng, { 32, 32, 32 }, glm::ivec3(2),
    glm::ivec3(64), 0.5, sat));
  cases.push_back(maskCase("mask 20x1x20 of 4^3 (flat)", rng, { 20, 1, 20 }, glm::ivec3(4),
    glm::ivec3(80, 1, 80), 0.4, greedy));
  {
    Case one;
    one.name = "single box";
    one.dims = glm::ivec3(40, 30, 20);
    one.boxes = { VoxelBox{ glm::ivec3(8, 0, 5), glm::ivec3(24, 29, 12) } };
    one.bvh = linearize(buildBvh(one.boxes));
    cases.push_back(one);
  }
  {
    // touching unit boxes in a row, and a second row of overlapping-enter
    // boxes: many equal enters (ties) and touching intervals
    Case row;
    row.name = "rows of unit boxes";
    row.dims = glm::ivec3(64, 4, 4);
    for (int i = 0; i < 30; ++i)
    {
      row.boxes.push_back({ glm::ivec3(2 * i, 0, 0), glm::ivec3(2 * i + 2, 1, 1) });
      row.boxes.push_back({ glm::ivec3(2 * i, 2, 2), glm::ivec3(2 * i + 1, 3, 3) });
    }
    row.bvh = linearize(buildBvh(row.boxes));
    cases.push_back(row);
  }
  cases.push_back(blobCase("blobs 64x48x40, regions 8", rng, { 64, 48, 40 }, glm::ivec3(8), greedy));
  cases.push_back(blobCase("blobs 97x80x71, regions 16x8x4, SAT", rng, { 97, 80, 71 },
    { 16, 8, 4 }, sat));
  return cases;
}

inline RayCase makeRay(int r, std::mt19937& rng, const Case& c)
{
  return makeRay(r, rng, c.dims, c.boxes);
}

inline std::string describe(const Case& c, const RayCase& rc, float t)
{
  return c.name + ": " + describe(rc, t);
}

} // namespace bvhv::test
