// SPDX-License-Identifier: BSD-3-Clause
// The BVH is valid, and the reference traversal over the GPU array returns
// exactly the brute-force intervals on thousands of rays, including
// axis-parallel ones, rays along faces, edges and corners, and rays starting
// inside boxes.
#include "BvhTestCases.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

using namespace bvhv;

using test::expectSame;
using test::randomBoxes;

TEST(Bvh, ValidOnRandomBoxSets)
{
  std::mt19937 rng(17);
  for (int trial = 0; trial < 20; ++trial)
  {
    std::uniform_int_distribution<int> d(1, 40);
    const glm::ivec3 regions(d(rng), d(rng), d(rng));
    const glm::ivec3 size(8, 4, 16);
    const auto boxes = randomBoxes(rng, regions, size, regions * size + 1);
    const Bvh bvh = buildBvh(boxes);
    EXPECT_EQ(validateBvh(bvh, boxes), "");
    const LinearBvh lin = linearize(bvh);
    EXPECT_EQ(lin.nodes.size(), bvh.nodes.size());
    EXPECT_EQ(validateLinearBvh(lin, boxes), "");
  }
  EXPECT_TRUE(buildBvh({}).nodes.empty());
  EXPECT_EQ(validateLinearBvh(LinearBvh{}, {}), "");
}

TEST(Bvh, LinearValidatorCatchesEachBrokenInvariant)
{
  // One valid tree, then one corruption at a time: the check must name each.
  std::mt19937 rng(3);
  const glm::ivec3 regions(9, 7, 5), size(4, 4, 4);
  const auto boxes = randomBoxes(rng, regions, size, regions * size + 1);
  ASSERT_GE(boxes.size(), 4u);
  const LinearBvh good = linearize(buildBvh(boxes));
  ASSERT_EQ(validateLinearBvh(good, boxes), "");
  std::size_t leaf = 0, interior = 0;
  while (good.nodes[leaf].link != kLeafLink)
    ++leaf;
  interior = 1;
  while (good.nodes[interior].link == kLeafLink)
    ++interior;

  auto broken = [&](const char* what, auto&& mutate) {
    LinearBvh b = good;
    std::vector<VoxelBox> bx = boxes;
    mutate(b, bx);
    EXPECT_NE(validateLinearBvh(b, bx), "") << what;
  };
  broken("leaf bound", [&](LinearBvh& b, auto&) { b.nodes[leaf].hi[0] += 1; });
  broken("root skip", [&](LinearBvh& b, auto&) { b.nodes[0].payload -= 1; });
  broken("left skip", [&](LinearBvh& b, auto&) { b.nodes[interior + 1].payload += 1; });
  broken("right link", [&](LinearBvh& b, auto&) { b.nodes[interior].link += 1; });
  broken("leaf box index", [&](LinearBvh& b, auto&) {
    b.leafBox[leaf] = b.leafBox[leaf] == 0 ? 1 : 0;
  });
  broken("interior box index", [&](LinearBvh& b, auto&) { b.leafBox[interior] = 0; });
  broken("parent too small", [&](LinearBvh& b, auto&) { b.nodes[0].lo[1] += 1; });
  broken("missing box", [&](LinearBvh&, std::vector<VoxelBox>& bx) { bx.push_back(bx.front()); });
  broken("leafBox size", [&](LinearBvh& b, auto&) { b.leafBox.pop_back(); });
  broken("depth", [&](LinearBvh& b, auto&) { b.depth = kMaxBvhDepth + 1; });
  EXPECT_NE(validateLinearBvh(LinearBvh{}, boxes), "");
}

TEST(Bvh, CompactNodesHoldTheSameTree)
{
  std::mt19937 rng(29);
  for (int trial = 0; trial < 10; ++trial)
  {
    std::uniform_int_distribution<int> d(1, 30);
    const glm::ivec3 regions(d(rng), d(rng), d(rng));
    const glm::ivec3 size(8, 4, 16);
    const auto boxes = randomBoxes(rng, regions, size, regions * size + 1);
    const LinearBvh lin = linearize(buildBvh(boxes));
    ASSERT_TRUE(compactRepresentable(lin.nodes));
    const std::vector<CompactBvhNode> c = packCompactNodes(lin.nodes);
    ASSERT_EQ(c.size(), lin.nodes.size());
    for (std::size_t i = 0; i < c.size(); ++i)
    {
      const GpuBvhNode& n = lin.nodes[i];
      const std::uint32_t* v = c[i].v;
      const std::uint32_t lo[3] = { v[0] & 0xFFFFu, v[0] >> 16, v[1] & 0xFFFFu };
      const std::uint32_t hi[3] = { v[1] >> 16, v[2] & 0xFFFFu, v[2] >> 16 };
      for (int a = 0; a < 3; ++a)
      {
        EXPECT_EQ(lo[a], n.lo[a]) << "node " << i;
        EXPECT_EQ(hi[a], n.hi[a]) << "node " << i;
      }
      const bool leaf = (v[3] & kCompactLeafBit) != 0;
      EXPECT_EQ(leaf, n.link == kLeafLink) << "node " << i;
      EXPECT_EQ(v[3] & ~kCompactLeafBit, n.payload) << "node " << i;
      if (!leaf) // the right child is the left child's skip index
      {
        EXPECT_EQ(c[i + 1].v[3] & ~kCompactLeafBit, n.link) << "node " << i;
      }
    }
  }
  // Out of range: a bound past 16 bits, a skip index past 31.
  GpuBvhNode big{};
  big.link = kLeafLink;
  big.payload = 1;
  EXPECT_TRUE(compactRepresentable({ big }));
  big.hi[2] = kCompactMaxCoord + 1;
  EXPECT_FALSE(compactRepresentable({ big }));
  big.hi[2] = 0;
  big.payload = kCompactLeafBit;
  EXPECT_FALSE(compactRepresentable({ big }));
  // The renderer's empty placeholder (lo > hi) stays empty once saturated.
  GpuBvhNode none{};
  none.lo[0] = none.lo[1] = none.lo[2] = 0x7FFFFFFFu;
  none.link = kLeafLink;
  none.payload = 1;
  const CompactBvhNode p = packCompactNodes({ none }).front();
  EXPECT_EQ(p.v[0], 0xFFFFFFFFu);
  EXPECT_EQ(p.v[1], 0x0000FFFFu);
  EXPECT_EQ(p.v[2], 0u);
  EXPECT_EQ(p.v[3], 1u | kCompactLeafBit);
}

TEST(Bvh, WidenedFloatNodesAreTheShadersWidening)
{
  // Layout 3's texels: bvhWiden's floats (faces at 0 and at or past gridMax
  // out to +-kNodeOutside, others out by the margin), links kept; the empty
  // placeholder a point box at -1e30.
  auto f = [](std::uint32_t u) {
    float x;
    std::memcpy(&x, &u, sizeof x);
    return x;
  };
  GpuBvhNode n{ { 0u, 5u, 1000u }, 7u, { 3u, 9u, 2047u }, 11u };
  GpuBvhNode none{};
  none.lo[0] = none.lo[1] = none.lo[2] = 0x7FFFFFFFu;
  none.link = kLeafLink;
  none.payload = 1;
  const float m = kNodeMargin;
  const auto w = widenedFloatNodes({ n, none }, glm::vec3(3.0f, 100.0f, 2046.0f), m);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(f(w[0].lo[0]), -kNodeOutside);
  EXPECT_EQ(f(w[0].lo[1]), 5.0f - m);
  EXPECT_EQ(f(w[0].lo[2]), 1000.0f - m);
  EXPECT_EQ(f(w[0].hi[0]), kNodeOutside); // at gridMax
  EXPECT_EQ(f(w[0].hi[1]), 9.0f + m);
  EXPECT_EQ(f(w[0].hi[2]), kNodeOutside); // beyond it
  EXPECT_EQ(w[0].link, 7u);
  EXPECT_EQ(w[0].payload, 11u);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_EQ(f(w[1].lo[a]), -1.0e30f);
    EXPECT_EQ(f(w[1].hi[a]), -1.0e30f);
  }
  EXPECT_EQ(w[1].link, kLeafLink);
  // No grid on an axis (gridMax 1e30, the reference's): a face at 0 stays.
  const auto r = widenedFloatNodes({ n }, glm::vec3(1.0e30f), 0.0f);
  EXPECT_EQ(f(r[0].lo[0]), 0.0f);
  EXPECT_EQ(f(r[0].hi[2]), 2047.0f);
}

TEST(Bvh, OrderForEyeKeepsTheTreeAndPutsTheNearChildFirst)
{
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> u(-40.0f, 200.0f);
  long swapped = 0, interior = 0;
  for (int trial = 0; trial < 12; ++trial)
  {
    std::uniform_int_distribution<int> d(1, 25);
    const glm::ivec3 regions(d(rng), d(rng), d(rng));
    const glm::ivec3 size(4, 8, 4);
    const auto boxes = randomBoxes(rng, regions, size, regions * size + 1);
    const LinearBvh lin = linearize(buildBvh(boxes));
    const glm::vec3 eye(u(rng), u(rng), u(rng));
    const LinearBvh o = orderForEye(lin, eye);
    ASSERT_EQ(validateLinearBvh(o, boxes), "") << "trial " << trial;
    EXPECT_EQ(o.depth, lin.depth);
    auto d2 = [&](const GpuBvhNode& n) {
      double s2 = 0.0;
      for (int a = 0; a < 3; ++a)
      {
        const double c = 0.5 * (double(n.lo[a]) + double(n.hi[a])) - double(eye[a]);
        s2 += c * c;
      }
      return s2;
    };
    for (std::size_t i = 0; i < o.nodes.size(); ++i)
    {
      if (o.nodes[i].link == kLeafLink)
        continue;
      ++interior;
      EXPECT_LE(d2(o.nodes[i + 1]), d2(o.nodes[o.nodes[i].link])) << "node " << i;
    }
    for (std::size_t i = 1; i < o.nodes.size(); ++i)
      swapped += o.leafBox[i] != lin.leafBox[i];
    // The same leaves for any ray, in entry order (ties aside).
    test::expectSameEntersFromEye(lin, o, eye, rng, 200, "trial " + std::to_string(trial));
  }
  EXPECT_GT(interior, 0);
  EXPECT_GT(swapped, 0); // some eyes do reorder
  EXPECT_TRUE(orderForEye(LinearBvh{}, glm::vec3(0.0f)).empty());
}

TEST(Bvh, ParallelBuildEqualsSerialBuild)
{
  // Enough boxes (about 19 k of a 48x40x20 tiling) that the top levels are
  // split serially and the subtrees go parallel.
  std::mt19937 rng(29);
  std::vector<VoxelBox> boxes;
  for (int z = 0; z < 20; ++z)
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 48; ++x)
        if (rng() % 2)
        {
          const glm::ivec3 lo(x * 8, y * 8, z * 8);
          boxes.push_back({ lo, lo + glm::ivec3(8, 8, static_cast<int>(1 + rng() % 8)) });
        }
  ASSERT_GT(boxes.size(), 8 * 2048u);
  const Bvh serial = buildBvh(boxes, serialFor());
  const Bvh parallel = buildBvh(boxes, threadParallelFor(4));
  EXPECT_EQ(validateBvh(parallel, boxes), "");
  ASSERT_EQ(serial.nodes.size(), parallel.nodes.size());
  EXPECT_EQ(serial.depth, parallel.depth);
  for (std::size_t i = 0; i < serial.nodes.size(); ++i)
  {
    const BvhNode& a = serial.nodes[i];
    const BvhNode& b = parallel.nodes[i];
    ASSERT_TRUE(a.bounds.lo == b.bounds.lo && a.bounds.hi == b.bounds.hi && a.left == b.left &&
      a.right == b.right && a.box == b.box)
      << "node " << i;
  }
}

TEST(Bvh, TraversalEqualsBruteForce)
{
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  long rays = 0, intervals = 0;
  TraversalCounters counters;
  for (int trial = 0; trial < 12; ++trial)
  {
    const glm::ivec3 regions(10 + trial, 12, 9 + 2 * trial);
    const glm::ivec3 size = trial % 2 ? glm::ivec3(8) : glm::ivec3(3, 5, 7);
    const glm::ivec3 dims = regions * size - glm::ivec3(trial % 3); // ragged last region
    const auto boxes = randomBoxes(rng, regions, size, dims);
    const LinearBvh bvh = linearize(buildBvh(boxes));
    const glm::vec3 ext = glm::vec3(dims - 1);
    auto integerPoint = [&]() {
      return glm::floor(glm::vec3(u(rng), u(rng), u(rng)) * ext);
    };
    for (int r = 0; r < 600; ++r)
    {
      Ray ray;
      switch (r % 6)
      {
        case 0: // general ray from outside
          ray.origin = glm::vec3(u(rng), u(rng), u(rng)) * ext * 3.0f - ext;
          ray.direction = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) * 2.0f - 1.0f);
          break;
        case 1: // axis-parallel, origin on integer (face/edge) coordinates
        {
          ray.origin = integerPoint();
          ray.direction = glm::vec3(0.0f);
          ray.direction[r % 3] = (r / 3) % 2 ? 1.0f : -1.0f;
          break;
        }
        case 2: // diagonal through lattice corners
          ray.origin = integerPoint();
          ray.direction = glm::normalize(glm::vec3(1.0f, (r / 6) % 2 ? 1.0f : -1.0f, 1.0f));
          break;
        case 3: // in a coordinate plane: one zero component, origin on a face plane
          ray.origin = integerPoint();
          ray.direction = glm::normalize(glm::vec3(u(rng) - 0.5f, 0.0f, u(rng) - 0.5f));
          break;
        case 4: // starting inside a box
        {
          const VoxelBox& b = boxes[static_cast<std::size_t>(r) % boxes.size()];
          ray.origin = glm::mix(glm::vec3(b.lo), glm::vec3(b.hi), glm::vec3(u(rng), u(rng), u(rng)));
          ray.direction = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) * 2.0f - 1.0f);
          break;
        }
        default: // grazing: origin on a box face, direction along it
        {
          const VoxelBox& b = boxes[static_cast<std::size_t>(r) % boxes.size()];
          ray.origin = glm::vec3(b.lo) - glm::vec3(5.0f, 0.0f, 0.0f);
          ray.direction = glm::vec3(1.0f, 0.0f, 0.0f);
          break;
        }
      }
      if (glm::length(ray.direction) == 0.0f)
        ray.direction = glm::vec3(0.0f, 0.0f, 1.0f);
      const float tmin = (r % 4 == 0) ? 0.0f : -1e4f;
      const auto ref = activeIntervals(bvh, ray, tmin, 1e4f, &counters);
      const auto brute = bruteForceIntervals(boxes, ray, tmin, 1e4f);
      expectSame(ref, brute, ray);
      ++rays;
      intervals += static_cast<long>(ref.size());
    }
  }
  std::printf("%ld rays, %ld intervals, %.1f nodes per query\n", rays, intervals,
    double(counters.nodesVisited) / double(std::max(1ull, counters.queries)));
  EXPECT_GT(intervals, rays); // the rays do hit boxes
}

TEST(Bvh, DeepChainsStayWithinStack)
{
  // A long row of unit boxes: a degenerate input for SAH.
  std::vector<VoxelBox> boxes;
  for (int i = 0; i < 20000; ++i)
    boxes.push_back({ glm::ivec3(2 * i, 0, 0), glm::ivec3(2 * i + 1, 1, 1) });
  const Bvh bvh = buildBvh(boxes);
  EXPECT_EQ(validateBvh(bvh, boxes), "");
  EXPECT_LE(bvh.depth, kMaxBvhDepth);
  Ray ray{ glm::vec3(-1.0f, 0.5f, 0.5f), glm::vec3(1.0f, 0.0f, 0.0f) };
  EXPECT_EQ(activeIntervals(linearize(bvh), ray, 0.0f, 1e6f).size(), 20000u);
}

TEST(Bvh, WrapLowFacesCopiesFaceBoxesToTheLastLayer)
{
  const glm::ivec3 dims(10, 8, 1);
  std::vector<VoxelBox> boxes = {
    { glm::ivec3(0, 2, 0), glm::ivec3(3, 5, 0) },  // x's first layer (z has one voxel)
    { glm::ivec3(0, 0, 0), glm::ivec3(9, 1, 0) },  // x's and y's
    { glm::ivec3(4, 3, 0), glm::ivec3(6, 7, 0) },  // neither
    { glm::ivec3(0, 0, 0), glm::ivec3(-1, 0, 0) }, // empty: no copy
  };
  const std::vector<VoxelBox> original = boxes;
  wrapLowFaces(boxes, dims);
  ASSERT_EQ(boxes.size(), original.size() + 1 + 3);
  for (std::size_t i = 0; i < original.size(); ++i)
  {
    EXPECT_EQ(boxes[i].lo, original[i].lo);
    EXPECT_EQ(boxes[i].hi, original[i].hi);
  }
  auto has = [&](glm::ivec3 lo, glm::ivec3 hi) {
    for (std::size_t i = original.size(); i < boxes.size(); ++i)
      if (boxes[i].lo == lo && boxes[i].hi == hi)
        return true;
    return false;
  };
  EXPECT_TRUE(has(glm::ivec3(9, 2, 0), glm::ivec3(9, 5, 0)));
  EXPECT_TRUE(has(glm::ivec3(9, 0, 0), glm::ivec3(9, 1, 0)));
  EXPECT_TRUE(has(glm::ivec3(0, 7, 0), glm::ivec3(9, 7, 0)));
  EXPECT_TRUE(has(glm::ivec3(9, 7, 0), glm::ivec3(9, 7, 0)));
  // The wrapped set still builds a valid tree over every box.
  const Bvh bvh = buildBvh(boxes);
  EXPECT_EQ(validateBvh(bvh, boxes), "");
}
