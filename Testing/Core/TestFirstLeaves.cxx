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
// outer faces; t = 0, t = -1e4, t > 0, integer t, short tmax (the BVHs and
// rays are made in BvhTestCases.h).
#include "BvhTestCases.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

using namespace bvhv;
using namespace bvhv::test;

namespace
{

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
