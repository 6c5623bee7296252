// SPDX-License-Identifier: BSD-3-Clause
// The BVH collapsed for the array-order walk (LinearBvh.h
// collapseForArrayWalk): the same leaves in the same order, the same
// intervals for any ray as the binary tree, the area rule on what is kept,
// node for node the recursive reference's array; orderForEye and the
// validator on n-ary trees.
#include "BvhTestCases.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

using namespace bvhv;
using test::expectSame;
using test::randomBoxes;

namespace
{

/// The leaves' boxes in array order.
std::vector<int> leafOrder(const LinearBvh& bvh)
{
  std::vector<int> out;
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i)
    if (bvh.nodes[i].link == kLeafLink)
      out.push_back(bvh.leafBox[i]);
  return out;
}

/// Longest root-to-leaf path in nodes, through linearChildren.
int treeDepth(const LinearBvh& bvh, std::uint32_t i)
{
  if (bvh.nodes[i].link == kLeafLink)
    return 1;
  int d = 0;
  for (std::uint32_t c : linearChildren(bvh, i))
    d = std::max(d, treeDepth(bvh, c));
  return 1 + d;
}

/// collapseForArrayWalk written the direct way (recursion over the kept
/// nodes, each child list built by replacing every child over the limit by
/// its own children): the module's one-pass version must give this array.
struct ReferenceCollapse
{
  const LinearBvh& in;
  double ratio;
  LinearBvh out;
  void kids(std::uint32_t src, double limit, std::vector<std::uint32_t>& k) const
  {
    for (std::uint32_t c : linearChildren(in, src))
    {
      if (in.nodes[c].link != kLeafLink && nodeSurfaceArea(in.nodes[c]) > limit)
        kids(c, limit, k);
      else
        k.push_back(c);
    }
  }
  int emit(std::uint32_t src)
  {
    const std::uint32_t dst = static_cast<std::uint32_t>(out.nodes.size());
    out.nodes.push_back(in.nodes[src]);
    out.leafBox.push_back(in.leafBox[src]);
    int depth = 1;
    if (in.nodes[src].link != kLeafLink)
    {
      std::vector<std::uint32_t> k;
      kids(src, ratio * nodeSurfaceArea(in.nodes[src]), k);
      for (std::size_t j = 0; j < k.size(); ++j)
      {
        if (j == 1)
          out.nodes[dst].link = static_cast<std::uint32_t>(out.nodes.size());
        depth = std::max(depth, 1 + emit(k[j]));
      }
    }
    out.nodes[dst].payload = static_cast<std::uint32_t>(out.nodes.size());
    return depth;
  }
};

LinearBvh referenceCollapse(const LinearBvh& bvh, double ratio)
{
  ReferenceCollapse r{ bvh, ratio, {} };
  r.out.depth = r.emit(0);
  return r.out;
}

} // namespace

TEST(CollapsedBvh, TreeKeepsTheLeavesAndTheirIntervals)
{
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::size_t binaryNodes = 0, collapsedNodes = 0, wide = 0;
  unsigned long long visitsBinary = 0, visitsCollapsed = 0;
  for (int trial = 0; trial < 12; ++trial)
  {
    std::uniform_int_distribution<int> d(2, 24);
    const glm::ivec3 regions(d(rng), d(rng), d(rng));
    const glm::ivec3 size(4, 6, 3);
    const glm::ivec3 dims = regions * size + 1;
    const auto boxes = randomBoxes(rng, regions, size, dims);
    if (boxes.size() < 2)
      continue;
    const LinearBvh lin = linearize(buildBvh(boxes));
    for (const double ratio : { 1.0, 0.9, 0.6, 0.5, 0.3, 0.0 })
    {
      const LinearBvh c = collapseForArrayWalk(lin, ratio);
      ASSERT_EQ(validateLinearBvh(c, boxes), "") << "trial " << trial << " ratio " << ratio;
      if (ratio < 1.0)
      {
        const LinearBvh ref = referenceCollapse(lin, ratio);
        ASSERT_EQ(c.nodes.size(), ref.nodes.size()) << "trial " << trial << " ratio " << ratio;
        EXPECT_EQ(std::memcmp(c.nodes.data(), ref.nodes.data(), c.nodes.size() * sizeof(GpuBvhNode)), 0)
          << "trial " << trial << " ratio " << ratio;
        EXPECT_EQ(c.leafBox, ref.leafBox);
        EXPECT_EQ(c.depth, ref.depth);
        // Collapsing a collapsed tree again at the same ratio changes nothing
        // more than the reference does on it (n-ary input).
        const LinearBvh again = collapseForArrayWalk(c, ratio);
        const LinearBvh refAgain = referenceCollapse(c, ratio);
        ASSERT_EQ(again.nodes.size(), refAgain.nodes.size());
        EXPECT_EQ(std::memcmp(again.nodes.data(), refAgain.nodes.data(),
                    again.nodes.size() * sizeof(GpuBvhNode)), 0);
      }
      EXPECT_EQ(leafOrder(c), leafOrder(lin)) << "trial " << trial << " ratio " << ratio;
      EXPECT_EQ(c.depth, treeDepth(c, 0));
      EXPECT_LE(c.depth, lin.depth);
      ASSERT_LE(c.nodes.size(), lin.nodes.size());
      if (ratio >= 1.0)
      {
        ASSERT_EQ(c.nodes.size(), lin.nodes.size());
        EXPECT_EQ(std::memcmp(c.nodes.data(), lin.nodes.data(), lin.nodes.size() * sizeof(GpuBvhNode)), 0);
      }
      if (ratio == 0.0)
      {
        // Every interior node but the root goes: the root holds every leaf.
        EXPECT_EQ(c.nodes.size(), boxes.size() + 1);
        EXPECT_EQ(c.depth, 2);
      }
      // The rule, on what is kept: an interior node's area is at most
      // `ratio` of its parent's (the nearest kept ancestor).
      for (std::uint32_t i = 0; i < c.nodes.size(); ++i)
      {
        if (c.nodes[i].link == kLeafLink)
          continue;
        const std::vector<std::uint32_t> kids = linearChildren(c, i);
        wide += kids.size() > 2;
        for (std::uint32_t k : kids)
        {
          if (c.nodes[k].link != kLeafLink)
          {
            EXPECT_LE(nodeSurfaceArea(c.nodes[k]), ratio * nodeSurfaceArea(c.nodes[i]))
              << "trial " << trial << " ratio " << ratio << " node " << k;
          }
        }
      }
      // The same leaves for any ray: the first-K walk bit for bit, and the
      // stack walk's intervals equal the brute force.
      for (int r = 0; r < 150; ++r)
      {
        Ray ray;
        ray.origin = glm::vec3(u(rng), u(rng), u(rng)) * glm::vec3(dims) * 3.0f - glm::vec3(dims);
        ray.direction = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) * 2.0f - 1.0f + 1e-3f);
        if (r % 5 == 0)
          ray.direction = glm::vec3(r % 2 ? 1.0f : -1.0f, 0.0f, 0.0f); // flat axes
        for (const int k : { 3, 1000 })
        {
          std::vector<Interval> a, b;
          TraversalCounters ca, cb;
          const bool fullA = firstLeaves(lin, ray, 0.0f, 1e4f, k, a, &ca);
          const bool fullB = firstLeaves(c, ray, 0.0f, 1e4f, k, b, &cb);
          EXPECT_EQ(fullA, fullB);
          ASSERT_EQ(a.size(), b.size()) << "trial " << trial << " ratio " << ratio << " ray " << r;
          for (std::size_t j = 0; j < a.size(); ++j)
          {
            EXPECT_EQ(a[j].enter, b[j].enter);
            EXPECT_EQ(a[j].exit, b[j].exit);
          }
          if (ratio == 0.6 && k == 1000)
          {
            visitsBinary += ca.nodesVisited;
            visitsCollapsed += cb.nodesVisited;
          }
        }
        expectSame(activeIntervals(c, ray, -1e4f, 1e4f), bruteForceIntervals(boxes, ray, -1e4f, 1e4f), ray);
      }
      if (ratio == 0.6)
      {
        binaryNodes += lin.nodes.size();
        collapsedNodes += c.nodes.size();
      }
    }
  }
  std::printf("ratio 0.6: %zu nodes against %zu binary; node visits of the full walk %llu "
              "against %llu\n",
    collapsedNodes, binaryNodes, visitsCollapsed, visitsBinary);
  EXPECT_GT(wide, 0u); // some nodes do get more than two children
  EXPECT_LT(collapsedNodes, binaryNodes);
  EXPECT_TRUE(collapseForArrayWalk(LinearBvh{}, 0.5).empty());
}

TEST(CollapsedBvh, TreeOrdersForEyeAndCatchesBrokenChains)
{
  std::mt19937 rng(37);
  const glm::ivec3 regions(14, 11, 9), size(4, 4, 4);
  const auto boxes = randomBoxes(rng, regions, size, regions * size + 1);
  const LinearBvh lin = linearize(buildBvh(boxes));
  const LinearBvh c = collapseForArrayWalk(lin, 0.4);
  ASSERT_EQ(validateLinearBvh(c, boxes), "");
  // orderForEye on an n-ary tree: valid, nearest child first, same leaves.
  const glm::vec3 eye(-20.0f, 30.0f, 70.0f);
  const LinearBvh o = orderForEye(c, eye);
  ASSERT_EQ(validateLinearBvh(o, boxes), "");
  EXPECT_EQ(o.nodes.size(), c.nodes.size());
  auto d2 = [&](const GpuBvhNode& n) {
    double s2 = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      const double x = 0.5 * (double(n.lo[a]) + double(n.hi[a])) - double(eye[a]);
      s2 += x * x;
    }
    return s2;
  };
  std::uint32_t threeOrMore = 0;
  for (std::uint32_t i = 0; i < o.nodes.size(); ++i)
  {
    if (o.nodes[i].link == kLeafLink)
      continue;
    const std::vector<std::uint32_t> kids = linearChildren(o, i);
    for (std::size_t k = 1; k < kids.size(); ++k)
      EXPECT_LE(d2(o.nodes[kids[k - 1]]), d2(o.nodes[kids[k]])) << "node " << i;
  }
  for (std::uint32_t i = 1; i < c.nodes.size() && !threeOrMore; ++i)
  {
    if (c.nodes[i].link != kLeafLink && linearChildren(c, i).size() >= 3)
      threeOrMore = i;
  }
  test::expectSameEntersFromEye(c, o, eye, rng, 100, "collapsed");
  // The validator on n-ary chains: a node of three or more children, broken
  // one way at a time.
  ASSERT_GT(threeOrMore, 0u);
  const std::vector<std::uint32_t> kids = linearChildren(c, threeOrMore);
  ASSERT_GE(kids.size(), 3u);
  auto broken = [&](const char* what, auto&& mutate) {
    LinearBvh b = c;
    mutate(b);
    EXPECT_NE(validateLinearBvh(b, boxes), "") << what;
  };
  broken("link names the third child", [&](LinearBvh& b) { b.nodes[threeOrMore].link = kids[2]; });
  broken("second child's skip past the parent",
    [&](LinearBvh& b) { b.nodes[kids[1]].payload = b.nodes[threeOrMore].payload + 1; });
  broken("second child's skip backwards", [&](LinearBvh& b) { b.nodes[kids[1]].payload = kids[1]; });
  broken("third child outside the parent", [&](LinearBvh& b) {
    b.nodes[kids[2]].hi[0] = b.nodes[threeOrMore].hi[0] + 1;
  });
}
