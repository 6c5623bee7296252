// SPDX-License-Identifier: BSD-3-Clause
// The stackless first-k-leaves walk the ray caster runs once per ray
// (Module/RayTraversal.cxx firstLeaves, mergeIntervals) on the skip indices
// of Module/LinearBvh.h, against independent references:
// - SkipIndicesAndLeafBoxes: every node's skip index is the index after its
//   subtree, computed by recursion over the link / i+1 structure (root's =
//   node count); leafBox names each leaf's own box, every box exactly once;
// - AllLeavesEqualBruteForce: k >= leaf count gives every leaf whose clipped
//   interval is non-empty, sorted by enter with ties in array order (a
//   brute-force loop over the leaves in array order, stable-sorted), and
//   returns true iff k leaves were found;
// - SmallKIsPrefixOfBruteForce: k = 1, 2, 5, 16 gives the first k of that
//   list (so the k smallest enters), true iff the list has at least k, and
//   visits exactly the nodes a recursive model of the pruned walk visits;
// - MergedEqualsActiveIntervals: mergeIntervals(all leaves, 0) is
//   activeIntervals (the nextInterval chain) exactly; with a gap > 0 it is
//   activeIntervals merged with the same gap;
// - RecollectEqualsActiveIntervals: the renderer's loop (collect k = 4,
//   merge with gap 0, re-collect from the last merged exit while the list
//   came back full) covers exactly activeIntervals over [tmin, tmax].
// Thousands of rays per BVH: general, axis-parallel from lattice points (on
// faces, edges, corners), lattice diagonals, one zero component, starting
// inside boxes, grazing faces, along edges, on box faces, on the grid's
// outer faces; t = 0, t = -1e4, t > 0, integer t, short tmax.
#include "Bvh.h"
#include "Clustering.h"
#include "EmptySpaceSkipper.h"
#include "LinearBvh.h"
#include "RayTraversal.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace bvhv;

namespace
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
Case maskCase(const std::string& name, std::mt19937& rng, glm::ivec3 regions, glm::ivec3 size,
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
Case blobCase(const std::string& name, std::mt19937& rng, glm::ivec3 dims, glm::ivec3 regionSize,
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

std::vector<Case> makeCases()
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

struct RayCase
{
  Ray ray;
  float tmin;
  float tmax;
};

RayCase makeRay(int r, std::mt19937& rng, const Case& c)
{
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const glm::vec3 ext = glm::vec3(c.dims - 1);
  const float diag = std::max(1.0f, glm::length(ext));
  auto rnd3 = [&]() { return glm::vec3(u(rng), u(rng), u(rng)); };
  auto randomDir = [&]() {
    glm::vec3 d = rnd3() * 2.0f - 1.0f;
    return glm::length(d) > 1e-3f ? glm::normalize(d) : glm::vec3(0.0f, 0.0f, -1.0f);
  };
  auto sign = [&]() { return u(rng) < 0.5f ? -1.0f : 1.0f; };
  auto lattice = [&](float pad) { return glm::floor(rnd3() * (ext + 2.0f * pad + 1.0f) - pad); };
  auto pickBox = [&]() -> const VoxelBox& {
    return c.boxes[std::uniform_int_distribution<std::size_t>(0, c.boxes.size() - 1)(rng)];
  };
  auto boxCoord = [&](const VoxelBox& b, int a) {
    const float k = u(rng);
    if (k < 0.3f)
      return float(b.lo[a]);
    if (k < 0.6f)
      return float(b.hi[a]);
    if (k < 0.8f)
      return std::floor(glm::mix(float(b.lo[a]), float(b.hi[a]) + 1.0f, u(rng)));
    return glm::mix(float(b.lo[a]), float(b.hi[a]), u(rng));
  };
  RayCase rc{ Ray{}, 0.0f, 1e4f };
  Ray& ray = rc.ray;
  const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
  switch (r % 10)
  {
    case 0: // from anywhere around the volume, half of them aimed through it
      ray.origin = rnd3() * ext * 3.0f - ext;
      ray.direction = randomDir();
      if (u(rng) < 0.5f && glm::length(rnd3() * ext - ray.origin) > 1e-3f)
        ray.direction = glm::normalize(rnd3() * ext - ray.origin);
      break;
    case 1: // axis-parallel from a lattice point (on faces, edges, corners)
      ray.origin = lattice(3.0f);
      ray.direction = glm::vec3(0.0f);
      ray.direction[axis] = sign() * (u(rng) < 0.5f ? 1.0f : 2.5f);
      break;
    case 2: // diagonal through lattice corners
      ray.origin = lattice(2.0f);
      ray.direction = glm::normalize(glm::vec3(sign(), sign(), sign()));
      break;
    case 3: // one zero component, origin on a lattice plane
      ray.origin = lattice(2.0f);
      ray.direction = randomDir();
      ray.direction[axis] = 0.0f;
      break;
    case 4: // starting inside a box (or on its boundary)
    {
      const VoxelBox& b = pickBox();
      ray.origin = glm::mix(glm::vec3(b.lo), glm::vec3(b.hi), rnd3());
      ray.direction = randomDir();
      break;
    }
    case 5: // grazing: in a box's face plane, moving within that plane
    {
      const VoxelBox& b = pickBox();
      for (int a = 0; a < 3; ++a)
        ray.origin[a] = boxCoord(b, a);
      ray.origin[axis] = u(rng) < 0.5f ? float(b.lo[axis]) : float(b.hi[axis]);
      ray.direction = randomDir();
      ray.direction[axis] = 0.0f;
      ray.origin -= 10.0f * ray.direction;
      break;
    }
    case 6: // along a box edge (two coordinates on the box's planes)
    {
      const VoxelBox& b = pickBox();
      for (int a = 0; a < 3; ++a)
        ray.origin[a] = u(rng) < 0.5f ? float(b.lo[a]) : float(b.hi[a]);
      ray.origin[axis] = sign() < 0.0f ? float(b.lo[axis]) - 4.0f : float(b.hi[axis]) + 4.0f;
      ray.direction = glm::vec3(0.0f);
      ray.direction[axis] = ray.origin[axis] < float(b.lo[axis]) ? 1.0f : -1.0f;
      if (u(rng) < 0.3f)
        ray.direction = -ray.direction;
      break;
    }
    case 7: // origin exactly on a box face, moving across it
    {
      const VoxelBox& b = pickBox();
      for (int a = 0; a < 3; ++a)
        ray.origin[a] = boxCoord(b, a);
      ray.origin[axis] = u(rng) < 0.5f ? float(b.lo[axis]) : float(b.hi[axis]);
      ray.direction = u(rng) < 0.5f ? glm::vec3(0.0f) : randomDir();
      ray.direction[axis] = sign();
      break;
    }
    case 8: // on the grid's outer faces, axis-parallel or within the face
      ray.origin = lattice(0.0f);
      ray.origin[axis] = u(rng) < 0.5f ? 0.0f : ext[axis];
      ray.direction = randomDir();
      if (u(rng) < 0.5f)
        ray.direction[axis] = 0.0f;
      else
        ray.direction[(axis + 1) % 3] = 0.0f;
      break;
    default: // inside the volume, negative-heavy direction
      ray.origin = rnd3() * ext;
      ray.direction = -glm::abs(randomDir());
      ray.direction[axis] = -ray.direction[axis];
      break;
  }
  if (ray.direction == glm::vec3(0.0f))
    ray.direction = glm::vec3(0.0f, 0.0f, 1.0f);
  switch ((r / 10) % 6)
  {
    case 0: rc.tmin = 0.0f; break;
    case 1: rc.tmin = -1e4f; break;
    case 2: rc.tmin = u(rng) * diag; break;
    case 3: rc.tmin = std::floor(u(rng) * diag); break;
    case 4: rc.tmin = 0.0f; rc.tmax = u(rng) * diag; break;
    default: rc.tmin = 0.5f * u(rng); rc.tmax = 2.0f * diag; break;
  }
  return rc;
}

std::string describe(const Case& c, const RayCase& rc, float t)
{
  char s[320];
  std::snprintf(s, sizeof(s), "%s: o=(%.9g, %.9g, %.9g) d=(%.9g, %.9g, %.9g) t=%.9g tmax=%.9g",
    c.name.c_str(), rc.ray.origin.x, rc.ray.origin.y, rc.ray.origin.z, rc.ray.direction.x,
    rc.ray.direction.y, rc.ray.direction.z, t, rc.tmax);
  return s;
}

std::string show(const std::vector<Interval>& v)
{
  std::ostringstream s;
  s.precision(9);
  for (const Interval& iv : v)
    s << " [" << iv.enter << ", " << iv.exit << "]";
  return s.str();
}

/// Every leaf (in array order) whose clipped interval over [t, tmax] is
/// non-empty, stable-sorted by enter: ties stay in array order.
std::vector<Interval> bruteLeaves(const LinearBvh& bvh, const Ray& ray, float t, float tmax)
{
  std::vector<Interval> out;
  for (const GpuBvhNode& n : bvh.nodes)
  {
    if (n.link != kLeafLink)
      continue;
    Interval iv;
    const glm::vec3 lo(float(n.lo[0]), float(n.lo[1]), float(n.lo[2]));
    const glm::vec3 hi(float(n.hi[0]), float(n.hi[1]), float(n.hi[2]));
    if (intersectBox(ray, lo, hi, t, tmax, iv))
      out.push_back(iv);
  }
  std::stable_sort(out.begin(), out.end(),
    [](const Interval& a, const Interval& b) { return a.enter < b.enter; });
  return out;
}

bool same(const std::vector<Interval>& a, const std::vector<Interval>& b)
{
  if (a.size() != b.size())
    return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].enter != b[i].enter || a[i].exit != b[i].exit)
      return false;
  return true;
}

std::vector<Interval> byEnterThenExit(std::vector<Interval> v)
{
  std::sort(v.begin(), v.end(), [](const Interval& a, const Interval& b) {
    return a.enter < b.enter || (a.enter == b.enter && a.exit < b.exit);
  });
  return v;
}

/// The walk's semantics by recursion over link / i + 1 (no skip indices):
/// a node is visited when its parent was entered; a node is entered when its
/// clipped interval is non-empty and starts before the k-th enter of a full
/// list; an entered leaf goes in after the leaves of equal enter, and a list
/// longer than k drops its last. Returns the nodes visited.
unsigned long long recursiveFirstLeaves(const LinearBvh& bvh, std::uint32_t i, const Ray& ray,
  float t, float tmax, std::size_t k, std::vector<Interval>& list)
{
  const GpuBvhNode& n = bvh.nodes[i];
  const glm::vec3 lo(float(n.lo[0]), float(n.lo[1]), float(n.lo[2]));
  const glm::vec3 hi(float(n.hi[0]), float(n.hi[1]), float(n.hi[2]));
  Interval iv;
  if (!intersectBox(ray, lo, hi, t, tmax, iv) || (list.size() == k && iv.enter >= list.back().enter))
    return 1;
  if (n.link == kLeafLink)
  {
    std::size_t at = list.size();
    while (at > 0 && list[at - 1].enter > iv.enter)
      --at;
    list.insert(list.begin() + static_cast<std::ptrdiff_t>(at), iv);
    if (list.size() > k)
      list.pop_back();
    return 1;
  }
  const unsigned long long left = recursiveFirstLeaves(bvh, i + 1, ray, t, tmax, k, list);
  return 1 + left + recursiveFirstLeaves(bvh, n.link, ray, t, tmax, k, list);
}

/// Index after node i's subtree, by recursion over link / i + 1 only.
std::uint32_t subtreeEnd(const LinearBvh& bvh, std::uint32_t i, std::string& err)
{
  if (i >= bvh.nodes.size())
  {
    err = "node index " + std::to_string(i) + " out of range";
    return i;
  }
  const GpuBvhNode& n = bvh.nodes[i];
  if (n.link == kLeafLink)
    return i + 1;
  if (n.link <= i)
  {
    err = "node " + std::to_string(i) + " links backwards";
    return i + 1;
  }
  const std::uint32_t leftEnd = subtreeEnd(bvh, i + 1, err);
  if (leftEnd != n.link)
    err = "node " + std::to_string(i) + ": left subtree ends at " + std::to_string(leftEnd) +
      ", right child is " + std::to_string(n.link);
  return subtreeEnd(bvh, n.link, err);
}

class FirstLeaves : public ::testing::Test
{
protected:
  static void SetUpTestSuite() { Cases = makeCases(); }
  static void TearDownTestSuite() { Cases.clear(); }
  static std::vector<Case> Cases;
  static constexpr int kRaysPerCase = 3000;
};
std::vector<Case> FirstLeaves::Cases;

} // namespace

TEST_F(FirstLeaves, SkipIndicesAndLeafBoxes)
{
  // the pipeline's cases, plus more random masks and a degenerate deep chain
  std::vector<const LinearBvh*> bvhs;
  std::vector<std::vector<VoxelBox>> boxSets;
  std::vector<LinearBvh> extra;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> d(1, 30);
  for (int trial = 0; trial < 30; ++trial)
  {
    const glm::ivec3 regions(d(rng), d(rng), d(rng));
    Case c = maskCase("random", rng, regions, { 4, 8, 2 }, regions * glm::ivec3(4, 8, 2) + 1,
      0.05 + 0.03 * trial, ClusteringConfig{});
    boxSets.push_back(c.boxes);
    extra.push_back(std::move(c.bvh));
  }
  {
    std::vector<VoxelBox> row;
    for (int i = 0; i < 5000; ++i)
      row.push_back({ glm::ivec3(2 * i, 0, 0), glm::ivec3(2 * i + 1, 1, 1) });
    boxSets.push_back(row);
    extra.push_back(linearize(buildBvh(row)));
  }
  for (const Case& c : Cases)
  {
    boxSets.push_back(c.boxes);
    extra.push_back(c.bvh);
  }
  long nodes = 0, leaves = 0;
  for (std::size_t b = 0; b < extra.size(); ++b)
  {
    const LinearBvh& bvh = extra[b];
    const std::vector<VoxelBox>& boxes = boxSets[b];
    if (boxes.empty())
    {
      EXPECT_TRUE(bvh.empty());
      continue;
    }
    ASSERT_FALSE(bvh.empty());
    ASSERT_EQ(bvh.leafBox.size(), bvh.nodes.size());
    std::string err;
    EXPECT_EQ(subtreeEnd(bvh, 0, err), bvh.nodes.size()) << "set " << b;
    ASSERT_EQ(err, "") << "set " << b;
    EXPECT_EQ(bvh.nodes[0].payload, bvh.nodes.size()) << "set " << b;
    std::vector<int> seen(boxes.size(), 0);
    for (std::uint32_t i = 0; i < bvh.nodes.size(); ++i)
    {
      const GpuBvhNode& n = bvh.nodes[i];
      std::string e;
      ASSERT_EQ(n.payload, subtreeEnd(bvh, i, e)) << "set " << b << " node " << i;
      ASSERT_EQ(e, "");
      if (n.link == kLeafLink)
      {
        ++leaves;
        const int box = bvh.leafBox[i];
        ASSERT_GE(box, 0) << "set " << b << " leaf " << i;
        ASSERT_LT(box, static_cast<int>(boxes.size()));
        ++seen[static_cast<std::size_t>(box)];
        for (int a = 0; a < 3; ++a)
        {
          EXPECT_EQ(n.lo[a], static_cast<std::uint32_t>(boxes[box].lo[a]));
          EXPECT_EQ(n.hi[a], static_cast<std::uint32_t>(boxes[box].hi[a]));
        }
      }
      else
      {
        EXPECT_EQ(bvh.leafBox[i], -1) << "set " << b << " interior " << i;
      }
    }
    for (std::size_t k = 0; k < boxes.size(); ++k)
      EXPECT_EQ(seen[k], 1) << "set " << b << " box " << k;
    nodes += static_cast<long>(bvh.nodes.size());
  }
  std::printf("[skip indices] %zu BVHs, %ld nodes, %ld leaves checked\n", extra.size(), nodes,
    leaves);
}

TEST_F(FirstLeaves, EmptyAndDegenerateArguments)
{
  const LinearBvh empty;
  std::vector<Interval> out{ { 1.0f, 2.0f } };
  Ray ray;
  EXPECT_FALSE(firstLeaves(empty, ray, 0.0f, 1e4f, 4, out));
  EXPECT_TRUE(out.empty());
  const Case& c = Cases.front();
  out = { { 1.0f, 2.0f } };
  EXPECT_FALSE(firstLeaves(c.bvh, ray, 0.0f, 1e4f, 0, out));
  EXPECT_TRUE(out.empty());
  std::vector<Interval> none;
  mergeIntervals(none, 0.0f);
  EXPECT_TRUE(none.empty());
  std::vector<Interval> v{ { 0.0f, 1.0f }, { 1.0f, 2.0f }, { 2.5f, 3.0f }, { 2.6f, 2.7f },
    { 3.5f, 4.0f } };
  std::vector<Interval> m0 = v, m05 = v, mBig = v;
  mergeIntervals(m0, 0.0f);
  mergeIntervals(m05, 0.5f);
  mergeIntervals(mBig, 100.0f);
  EXPECT_TRUE(same(m0, { { 0.0f, 2.0f }, { 2.5f, 3.0f }, { 3.5f, 4.0f } })) << show(m0);
  EXPECT_TRUE(same(m05, { { 0.0f, 4.0f } })) << show(m05);
  EXPECT_TRUE(same(mBig, { { 0.0f, 4.0f } })) << show(mBig);
}

TEST_F(FirstLeaves, AllLeavesEqualBruteForce)
{
  long rays = 0, leaves = 0, ties = 0;
  TraversalCounters counters;
  for (const Case& c : Cases)
  {
    ASSERT_FALSE(c.bvh.empty()) << c.name;
    const int nLeaves = static_cast<int>(c.boxes.size());
    std::size_t most = 0;
    long caseLeaves = 0;
    std::mt19937 rng(11);
    for (int r = 0; r < kRaysPerCase; ++r)
    {
      const RayCase rc = makeRay(r, rng, c);
      const std::vector<Interval> ref = bruteLeaves(c.bvh, rc.ray, rc.tmin, rc.tmax);
      for (int k : { nLeaves, nLeaves + 7, 1 << 30 })
      {
        std::vector<Interval> got;
        TraversalCounters one;
        const bool full = firstLeaves(c.bvh, rc.ray, rc.tmin, rc.tmax, k, got, &one);
        counters.nodesVisited += one.nodesVisited;
        counters.queries += one.queries;
        ASSERT_EQ(full, static_cast<int>(ref.size()) == k) << describe(c, rc, rc.tmin);
        std::vector<Interval> model;
        ASSERT_EQ(one.nodesVisited, recursiveFirstLeaves(c.bvh, 0, rc.ray, rc.tmin, rc.tmax,
                                      static_cast<std::size_t>(k), model))
          << describe(c, rc, rc.tmin) << " k=" << k;
        // as multisets of (enter, exit)
        ASSERT_TRUE(same(byEnterThenExit(got), byEnterThenExit(ref)))
          << describe(c, rc, rc.tmin) << " k=" << k << "\n  firstLeaves:" << show(got)
          << "\n  brute force:" << show(ref);
        // and in order: sorted by enter, ties in array order
        ASSERT_TRUE(same(got, ref)) << describe(c, rc, rc.tmin) << " k=" << k
                                    << "\n  firstLeaves:" << show(got)
                                    << "\n  brute force:" << show(ref);
      }
      ++rays;
      leaves += static_cast<long>(ref.size());
      caseLeaves += static_cast<long>(ref.size());
      most = std::max(most, ref.size());
      for (std::size_t i = 1; i < ref.size(); ++i)
        ties += ref[i].enter == ref[i - 1].enter;
    }
    std::printf("  %-36s %5zu nodes: %.1f leaves per ray, at most %zu\n", c.name.c_str(),
      c.bvh.nodes.size(), double(caseLeaves) / kRaysPerCase, most);
  }
  std::printf("[all leaves] %ld rays, %ld leaves (%ld tied enters), %.1f nodes per walk\n", rays,
    leaves, ties, double(counters.nodesVisited) / double(std::max(1ull, counters.queries)));
  EXPECT_GT(leaves, 2 * rays);
  EXPECT_GT(ties, 0);
}

TEST_F(FirstLeaves, SmallKIsPrefixOfBruteForce)
{
  long rays = 0, full = 0, walks = 0;
  unsigned long long prunedNodes = 0, allNodes = 0;
  for (const Case& c : Cases)
  {
    std::mt19937 rng(13);
    for (int r = 0; r < kRaysPerCase; ++r)
    {
      const RayCase rc = makeRay(r, rng, c);
      const std::vector<Interval> ref = bruteLeaves(c.bvh, rc.ray, rc.tmin, rc.tmax);
      TraversalCounters all;
      std::vector<Interval> got;
      firstLeaves(c.bvh, rc.ray, rc.tmin, rc.tmax, 1 << 30, got, &all);
      for (int k : { 1, 2, 5, 16 })
      {
        TraversalCounters counters;
        const bool f = firstLeaves(c.bvh, rc.ray, rc.tmin, rc.tmax, k, got, &counters);
        ++walks;
        ASSERT_EQ(f, static_cast<int>(ref.size()) >= k) << describe(c, rc, rc.tmin) << " k=" << k;
        const std::size_t n = std::min(ref.size(), static_cast<std::size_t>(k));
        ASSERT_EQ(got.size(), n) << describe(c, rc, rc.tmin) << " k=" << k;
        for (std::size_t i = 0; i < n; ++i)
        {
          // the k smallest enters ...
          ASSERT_EQ(got[i].enter, ref[i].enter) << describe(c, rc, rc.tmin) << " k=" << k
                                                << " i=" << i << "\n  firstLeaves:" << show(got)
                                                << "\n  brute force:" << show(ref);
          // ... and the very leaves: ties broken by array order
          ASSERT_EQ(got[i].exit, ref[i].exit) << describe(c, rc, rc.tmin) << " k=" << k
                                              << " i=" << i << "\n  firstLeaves:" << show(got)
                                              << "\n  brute force:" << show(ref);
        }
        // pruning only removes work, and exactly the work the recursive
        // model of the walk skips
        ASSERT_LE(counters.nodesVisited, all.nodesVisited);
        std::vector<Interval> model;
        const unsigned long long modelNodes = recursiveFirstLeaves(
          c.bvh, 0, rc.ray, rc.tmin, rc.tmax, static_cast<std::size_t>(k), model);
        ASSERT_TRUE(same(got, model)) << describe(c, rc, rc.tmin) << " k=" << k;
        ASSERT_EQ(counters.nodesVisited, modelNodes) << describe(c, rc, rc.tmin) << " k=" << k;
        prunedNodes += counters.nodesVisited;
        allNodes += all.nodesVisited;
        full += f;
      }
      ++rays;
    }
  }
  std::printf("[small k] %ld rays, %ld walks (%ld full), %.1f nodes per walk (%.1f unpruned)\n",
    rays, walks, full, double(prunedNodes) / double(std::max(1L, walks)),
    double(allNodes) / double(std::max(1L, walks)));
  EXPECT_GT(full, walks / 8);
  EXPECT_LT(prunedNodes, allNodes); // pruning does prune
}

TEST_F(FirstLeaves, MergedEqualsActiveIntervals)
{
  long rays = 0, intervals = 0, gapMerges = 0;
  for (const Case& c : Cases)
  {
    std::mt19937 rng(17);
    for (int r = 0; r < kRaysPerCase; ++r)
    {
      const RayCase rc = makeRay(r, rng, c);
      const std::vector<Interval> active = activeIntervals(c.bvh, rc.ray, rc.tmin, rc.tmax);
      ASSERT_TRUE(same(active, bruteForceIntervals(c.boxes, rc.ray, rc.tmin, rc.tmax)));
      std::vector<Interval> got;
      EXPECT_FALSE(firstLeaves(c.bvh, rc.ray, rc.tmin, rc.tmax, 1 << 30, got));
      const std::vector<Interval> leaves = got;
      mergeIntervals(got, 0.0f);
      ASSERT_TRUE(same(got, active)) << describe(c, rc, rc.tmin) << "\n  merged leaves:"
                                     << show(got) << "\n  activeIntervals:" << show(active)
                                     << "\n  leaves:" << show(leaves);
      for (std::size_t i = 1; i < got.size(); ++i)
        ASSERT_LT(got[i - 1].exit, got[i].enter); // disjoint, not touching
      for (float gap : { 0.5f, 1.0f, 3.0f })
      {
        std::vector<Interval> a = active, l = leaves;
        mergeIntervals(a, gap);
        mergeIntervals(l, gap);
        ASSERT_TRUE(same(l, a)) << describe(c, rc, rc.tmin) << " gap " << gap
                                << "\n  merged leaves:" << show(l)
                                << "\n  merged activeIntervals:" << show(a);
        for (std::size_t i = 1; i < l.size(); ++i)
          ASSERT_GT(l[i].enter, l[i - 1].exit + gap);
        gapMerges += static_cast<long>(active.size() - a.size());
      }
      ++rays;
      intervals += static_cast<long>(active.size());
    }
  }
  std::printf("[merge] %ld rays, %ld active intervals, %ld more merged by gaps 0.5/1/3\n", rays,
    intervals, gapMerges);
  EXPECT_GT(intervals, rays);
  EXPECT_GT(gapMerges, 0);
}

TEST_F(FirstLeaves, RecollectEqualsActiveIntervals)
{
  const int k = 4;
  long rays = 0, collects = 0, intervals = 0, multi = 0;
  TraversalCounters counters;
  for (const Case& c : Cases)
  {
    std::mt19937 rng(19);
    for (int r = 0; r < kRaysPerCase; ++r)
    {
      const RayCase rc = makeRay(r, rng, c);
      const std::vector<Interval> active = activeIntervals(c.bvh, rc.ray, rc.tmin, rc.tmax);
      std::vector<Interval> pieces, got;
      float t = rc.tmin;
      int n = 0;
      bool more = true;
      while (more && t < rc.tmax)
      {
        ASSERT_LT(n, 100000) << describe(c, rc, t); // each collect moves t forward
        more = firstLeaves(c.bvh, rc.ray, t, rc.tmax, k, got, &counters);
        ++n;
        mergeIntervals(got, 0.0f);
        if (got.empty())
        {
          ASSERT_FALSE(more);
          break;
        }
        for (const Interval& iv : got)
        {
          ASSERT_GE(iv.enter, t) << describe(c, rc, t);
          ASSERT_LT(iv.enter, iv.exit) << describe(c, rc, t);
          if (!pieces.empty())
          {
            ASSERT_GE(iv.enter, pieces.back().exit) << describe(c, rc, t); // front to back
          }
          pieces.push_back(iv);
        }
        ASSERT_GT(got.back().exit, t) << describe(c, rc, t);
        t = got.back().exit;
      }
      mergeIntervals(pieces, 0.0f);
      ASSERT_TRUE(same(pieces, active)) << describe(c, rc, rc.tmin) << " (" << n
                                        << " collects)\n  re-collected:" << show(pieces)
                                        << "\n  activeIntervals:" << show(active);
      ++rays;
      collects += n;
      multi += n > 1;
      intervals += static_cast<long>(active.size());
    }
  }
  std::printf("[re-collect k=%d] %ld rays, %ld collects (%ld rays needed more than one), "
              "%ld intervals, %.1f nodes per collect\n",
    k, rays, collects, multi, intervals,
    double(counters.nodesVisited) / double(std::max(1ull, counters.queries)));
  EXPECT_GT(multi, rays / 10);
}
