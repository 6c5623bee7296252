// SPDX-License-Identifier: BSD-3-Clause
// Fuzz invariants of the clustering, the BVH, its GPU layout and the
// reference traversals, against brute force over regions and boxes.
#include "FuzzInvariants.h"

#include "SkipCost.h"
#include "TestHelpers.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace bvhv::fuzz
{

namespace
{

bool sameInterval(const Interval& a, const Interval& b)
{
  return a.enter == b.enter && a.exit == b.exit;
}

std::string str(const VoxelBox& b)
{
  std::ostringstream o;
  o << "[" << b.lo.x << "," << b.lo.y << "," << b.lo.z << " .. " << b.hi.x << "," << b.hi.y
    << "," << b.hi.z << "]";
  return o.str();
}

/// Walks the subtree of node i; returns its leaf count. skip: the node
/// after the subtree (what the GPU layout's payload must hold).
int walk(const Bvh& bvh, const LinearBvh& lin, const std::vector<VoxelBox>& boxes, int i,
  std::uint32_t skip, int depth, int& maxDepth, std::vector<int>& seen)
{
  const int count = static_cast<int>(bvh.nodes.size());
  FUZZ_CHECK(i >= 0 && i < count, "node index " << i);
  FUZZ_CHECK(depth <= kMaxBvhDepth, "depth " << depth);
  maxDepth = std::max(maxDepth, depth);
  const BvhNode& n = bvh.nodes[i];
  const GpuBvhNode& g = lin.nodes[i];
  for (int a = 0; a < 3; ++a)
  {
    FUZZ_CHECK(n.bounds.lo[a] >= 0 && g.lo[a] == std::uint32_t(n.bounds.lo[a]) &&
        g.hi[a] == std::uint32_t(n.bounds.hi[a]),
      "GPU node " << i << " bounds differ from the BVH's");
  }
  FUZZ_CHECK(g.payload == skip, "node " << i << " skip index " << g.payload << ", expected " << skip);
  if (n.box >= 0)
  {
    FUZZ_CHECK(n.left == -1 && n.right == -1 && n.box < static_cast<int>(boxes.size()),
      "leaf " << i << " malformed");
    FUZZ_CHECK(n.bounds.lo == boxes[n.box].lo && n.bounds.hi == boxes[n.box].hi,
      "leaf " << i << " bounds " << str(n.bounds) << " != box " << str(boxes[n.box]));
    FUZZ_CHECK(g.link == kLeafLink && lin.leafBox[i] == n.box, "GPU leaf " << i);
    seen[n.box]++;
    return 1;
  }
  FUZZ_CHECK(n.left == i + 1 && n.right > n.left && n.right < count,
    "interior " << i << " children " << n.left << "," << n.right);
  FUZZ_CHECK(g.link == std::uint32_t(n.right) && lin.leafBox[i] == -1, "GPU interior " << i);
  const VoxelBox& l = bvh.nodes[n.left].bounds;
  const VoxelBox& r = bvh.nodes[n.right].bounds;
  FUZZ_CHECK(glm::min(l.lo, r.lo) == n.bounds.lo && glm::max(l.hi, r.hi) == n.bounds.hi,
    "interior " << i << " bounds " << str(n.bounds) << " are not the union of " << str(l)
                << " and " << str(r));
  const int left = walk(bvh, lin, boxes, n.left, std::uint32_t(n.right), depth + 1, maxDepth, seen);
  // The left subtree ends where the right child starts (depth-first order).
  const int right = walk(bvh, lin, boxes, n.right, skip, depth + 1, maxDepth, seen);
  return left + right;
}

} // namespace

void checkClusters(const FuzzScene& s, const ActivityMask& mask, const std::vector<RegionBox>& boxes)
{
  const glm::ivec3 n = mask.counts();
  std::vector<int> owner(mask.size(), 0);
  const bool sat = s.clustering.method == ClusteringMethod::SatCubes;
  const double f = sat ? 0.0 : s.clustering.maxEmptyFraction;
  std::uint64_t empty = 0, activeCovered = 0;
  for (std::size_t b = 0; b < boxes.size(); ++b)
  {
    const RegionBox& x = boxes[b];
    FUZZ_CHECK(glm::all(glm::lessThan(x.lo, x.hi)) && glm::all(glm::greaterThanEqual(x.lo, glm::ivec3(0))) &&
        glm::all(glm::lessThanEqual(x.hi, n)),
      "box " << b << " [" << x.lo.x << "," << x.lo.y << "," << x.lo.z << ")..[" << x.hi.x << ","
             << x.hi.y << "," << x.hi.z << ") is empty or outside the grid");
    std::uint64_t act = 0;
    for (int z = x.lo.z; z < x.hi.z; ++z)
      for (int y = x.lo.y; y < x.hi.y; ++y)
        for (int xx = x.lo.x; xx < x.hi.x; ++xx)
        {
          const std::size_t i = mask.index(glm::ivec3(xx, y, z));
          FUZZ_CHECK(owner[i] == 0, "boxes overlap at region " << xx << "," << y << "," << z);
          owner[i] = 1;
          act += mask.test(i);
        }
    FUZZ_CHECK(act == x.activeRegions, "box " << b << " says " << x.activeRegions
                                              << " active regions, holds " << act);
    FUZZ_CHECK(act > 0, "box " << b << " holds no active region");
    const std::uint64_t vol = x.volume();
    FUZZ_CHECK(double(vol - act) <= f * double(vol) + 1e-9,
      "box " << b << " has " << vol - act << " inactive of " << vol << " regions, maxEmptyFraction " << f);
    if (sat)
    {
      const glm::ivec3 e = x.hi - x.lo;
      FUZZ_CHECK(e.x == e.y && e.y == e.z && (e.x & (e.x - 1)) == 0 &&
          (e.x == 1 || e.x <= s.clustering.largestCube),
        "SAT box " << b << " is not a cube of a power-of-two edge <= largestCube");
    }
    empty += vol - act;
    activeCovered += act;
  }
  for (std::size_t i = 0; i < mask.size(); ++i)
  {
    FUZZ_CHECK(!mask.test(i) || owner[i] == 1, "active region " << i << " is in no box");
  }
  FUZZ_CHECK(activeCovered == mask.activeCount(), "active regions covered " << activeCovered);
  // The documented bound on the whole clustering: empty <= f / (1 - f) * active.
  FUZZ_CHECK(double(empty) <= f / (1.0 - f) * double(activeCovered) + 1e-9,
    "empty regions " << empty << " exceed the bound for " << activeCovered << " active");
}

void checkBvh(const Bvh& bvh, const LinearBvh& lin, const std::vector<VoxelBox>& boxes)
{
  const std::string v = validateBvh(bvh, boxes);
  FUZZ_CHECK(v.empty(), "validateBvh: " << v);
  const std::string lv = validateLinearBvh(lin, boxes);
  FUZZ_CHECK(lv.empty(), "validateLinearBvh: " << lv);
  FUZZ_CHECK(lin.nodes.size() == bvh.nodes.size() && lin.leafBox.size() == bvh.nodes.size(),
    "GPU layout has " << lin.nodes.size() << " nodes, BVH " << bvh.nodes.size());
  if (boxes.empty())
  {
    FUZZ_CHECK(bvh.nodes.empty(), "nodes without boxes");
    return;
  }
  FUZZ_CHECK(bvh.nodes.size() == 2 * boxes.size() - 1, "node count " << bvh.nodes.size());
  std::vector<int> seen(boxes.size(), 0);
  int depth = 0;
  const int leaves =
    walk(bvh, lin, boxes, 0, static_cast<std::uint32_t>(bvh.nodes.size()), 1, depth, seen);
  FUZZ_CHECK(leaves == static_cast<int>(boxes.size()), "leaves " << leaves);
  FUZZ_CHECK(depth == bvh.depth && lin.depth == bvh.depth, "depth " << depth << " vs " << bvh.depth);
  for (std::size_t b = 0; b < boxes.size(); ++b)
  {
    FUZZ_CHECK(seen[b] == 1, "box " << b << " is in " << seen[b] << " leaves");
  }
}

namespace
{

/// Is p inside box b grown by eps (eps < 0: strictly inside, shrunk)?
bool inBox(const VoxelBox& b, const glm::dvec3& p, double eps)
{
  for (int a = 0; a < 3; ++a)
  {
    if (!(p[a] >= b.lo[a] - eps && p[a] <= b.hi[a] + eps))
    {
      return false;
    }
  }
  return true;
}

/// Geometry: an interval's midpoint lies in some box; a gap's in none.
void checkGeometry(const std::vector<VoxelBox>& boxes, const RayCase& r,
  const std::vector<Interval>& iv)
{
  const glm::dvec3 o(r.ray.origin), d(r.ray.direction);
  auto at = [&](double t) { return o + t * d; };
  auto eps = [&](double t) {
    return 1e-4 * (1.0 + std::abs(t) * glm::length(d) + glm::length(o));
  };
  auto covered = [&](double t, double e) {
    for (const VoxelBox& b : boxes)
      if (inBox(b, at(t), e))
        return true;
    return false;
  };
  const std::size_t n = std::min<std::size_t>(iv.size(), 8);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!std::isfinite(iv[i].enter))
    {
      continue;
    }
    const double t = std::isfinite(iv[i].exit) ? 0.5 * (double(iv[i].enter) + iv[i].exit)
                                               : double(iv[i].enter) + 1.0;
    FUZZ_CHECK(covered(t, eps(t)), "interval " << i << " [" << iv[i].enter << ", " << iv[i].exit
                                               << "] midpoint lies in no box; " << describe(r));
  }
  // Gaps: before the first interval, between intervals, after the last.
  std::vector<std::pair<double, double>> gaps;
  double from = r.tmin;
  for (std::size_t i = 0; i <= n; ++i)
  {
    const double to = i < iv.size() ? double(iv[i].enter) : double(r.tmax);
    if (std::isfinite(from) && std::isfinite(to) && to > from)
    {
      gaps.emplace_back(from, to);
    }
    if (i < iv.size())
    {
      from = iv[i].exit;
    }
  }
  for (const auto& g : gaps)
  {
    const double t = 0.5 * (g.first + g.second);
    const double e = eps(t);
    if (g.second - g.first > 4.0 * e)
    {
      FUZZ_CHECK(!covered(t, -e), "gap [" << g.first << ", " << g.second
                                          << "] midpoint lies inside a box; " << describe(r));
    }
  }
}

} // namespace

void checkRay(const LinearBvh& lin, const std::vector<VoxelBox>& boxes, const RayCase& r)
{
  const std::vector<Interval> got = activeIntervals(lin, r.ray, r.tmin, r.tmax);
  const std::vector<Interval> ref = bruteForceIntervals(boxes, r.ray, r.tmin, r.tmax);
  FUZZ_CHECK(got.size() == ref.size(),
    "activeIntervals gives " << got.size() << " intervals, brute force " << ref.size() << "; " << describe(r));
  for (std::size_t i = 0; i < ref.size(); ++i)
  {
    FUZZ_CHECK(sameInterval(got[i], ref[i]),
      "interval " << i << ": traversal [" << got[i].enter << ", " << got[i].exit
                  << "], brute force [" << ref[i].enter << ", " << ref[i].exit << "]; " << describe(r));
    FUZZ_CHECK(ref[i].enter < ref[i].exit && ref[i].enter >= r.tmin && ref[i].exit <= r.tmax,
      "interval " << i << " [" << ref[i].enter << ", " << ref[i].exit << "] is empty or outside [tmin, tmax]; " << describe(r));
    FUZZ_CHECK(i == 0 || ref[i - 1].exit < ref[i].enter,
      "intervals " << i - 1 << " and " << i << " overlap or are out of order; " << describe(r));
  }

  // firstLeaves: the k first box intervals by enter.
  std::vector<Interval> hits;
  for (const VoxelBox& b : boxes)
  {
    Interval iv;
    if (intersectBox(r.ray, glm::vec3(b.lo), glm::vec3(b.hi), r.tmin, r.tmax, iv))
    {
      hits.push_back(iv);
    }
  }
  auto byEnterExit = [](const Interval& a, const Interval& b) {
    return a.enter < b.enter || (a.enter == b.enter && a.exit < b.exit);
  };
  std::sort(hits.begin(), hits.end(), byEnterExit);
  std::vector<Interval> first;
  const bool full = firstLeaves(lin, r.ray, r.tmin, r.tmax, r.k, first);
  const std::size_t expect = std::min<std::size_t>(static_cast<std::size_t>(r.k), hits.size());
  FUZZ_CHECK(first.size() == expect && full == (expect == static_cast<std::size_t>(r.k)),
    "firstLeaves found " << first.size() << " (" << full << "), expected " << expect << "; " << describe(r));
  for (std::size_t i = 0; i < first.size(); ++i)
  {
    FUZZ_CHECK(first[i].enter == hits[i].enter,
      "firstLeaves entry " << i << " enters at " << first[i].enter << ", expected " << hits[i].enter << "; " << describe(r));
    FUZZ_CHECK(std::binary_search(hits.begin(), hits.end(), first[i], byEnterExit),
      "firstLeaves entry " << i << " is no box's interval; " << describe(r));
  }
  if (hits.size() <= 256)
  {
    std::vector<Interval> all;
    firstLeaves(lin, r.ray, r.tmin, r.tmax, static_cast<int>(hits.size()) + 1, all);
    mergeIntervals(all, 0.0f);
    FUZZ_CHECK(all.size() == ref.size() &&
        std::equal(all.begin(), all.end(), ref.begin(), sameInterval),
      "merged firstLeaves differ from brute force; " << describe(r));
  }
  if (boxes.size() <= 512)
  {
    checkGeometry(boxes, r, ref);
  }

  // The cost model's replay of the shader's loop (SkipCost.h) on the ray
  // from tmin: with every leaf in one query, its samples are the integer
  // steps inside the merged box intervals (brute force).
  const float span = r.tmax - r.tmin;
  if (boxes.size() <= 512 && std::isfinite(r.tmin) && span >= 0.0f && span <= 4096.0f)
  {
    const Ray from{ r.ray.origin + r.tmin * r.ray.direction, r.ray.direction };
    const float last = std::floor(span);
    SkipLoopConfig loop;
    loop.k = 1 << 20;
    const SkipCounts got = walkLikeTheShader(lin, from, last, last, loop);
    const double want = test::bruteSkipSamples(boxes, from, last, last, loop.mergeGap);
    FUZZ_CHECK(got.samples == want,
      "walkLikeTheShader takes " << got.samples << " samples, brute force " << want << "; " << describe(r));
  }
}

void checkRayEnd(const FuzzScene& s, const LinearBvh& lin, const RayCase& r)
{
  if (s.params.blend != BlendMode::Composite || s.components != 1 || s.readTables.empty() ||
    s.params.transfers.size() != 1 || s.params.transfers[0].component != 0)
  {
    return;
  }
  const float span = r.tmax - r.tmin;
  if (!std::isfinite(r.tmin) || !(span >= 0.0f) || span > 4096.0f)
  {
    return;
  }
  const Ray from{ r.ray.origin + r.tmin * r.ray.direction, r.ray.direction };
  const float last = std::floor(span);
  const VolumeView view = s.view();
  const float full = rayEnd(view, s.readTables[0], from, last);
  const float over = rayEnd(view, s.readTables[0], from, last, &lin);
  FUZZ_CHECK(full == over || (std::isnan(full) && std::isnan(over)),
    "rayEnd over the boxes ends at " << over << ", the full march at " << full << "; " << describe(r));
}

} // namespace bvhv::fuzz
