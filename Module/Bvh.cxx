// SPDX-License-Identifier: BSD-3-Clause
#include "Bvh.h"

#include <algorithm>
#include <array>
#include <limits>
#include <string>

namespace bvhv
{

VoxelBox voxelBounds(const RegionBox& box, glm::ivec3 regionSize, glm::ivec3 volumeDims)
{
  VoxelBox v;
  for (int a = 0; a < 3; ++a)
  {
    v.lo[a] = box.lo[a] * regionSize[a];
    v.hi[a] = std::min(box.hi[a] * regionSize[a], volumeDims[a] - 1);
  }
  return v;
}

void wrapLowFaces(std::vector<VoxelBox>& boxes, glm::ivec3 volumeDims)
{
  const std::size_t count = boxes.size();
  for (std::size_t i = 0; i < count; ++i)
  {
    const VoxelBox b = boxes[i]; // a copy: push_back may move the array
    if (b.lo.x > b.hi.x || b.lo.y > b.hi.y || b.lo.z > b.hi.z)
    {
      continue;
    }
    int touching = 0;
    for (int a = 0; a < 3; ++a)
    {
      touching |= (b.lo[a] == 0 && volumeDims[a] > 1) ? 1 << a : 0;
    }
    for (int subset = touching; subset; subset = (subset - 1) & touching)
    {
      VoxelBox w = b;
      for (int a = 0; a < 3; ++a)
      {
        if (subset & (1 << a))
        {
          w.lo[a] = w.hi[a] = volumeDims[a] - 1;
        }
      }
      boxes.push_back(w);
    }
  }
}

VoxelBox tightVoxelBounds(const RegionBox& box, int factor, const ActivityMask& fine,
  glm::ivec3 regionSize, glm::ivec3 volumeDims)
{
  const glm::ivec3 n = fine.counts();
  const glm::ivec3 from = box.lo * factor;
  const glm::ivec3 to = glm::min(box.hi * factor, n);
  glm::ivec3 rlo(std::numeric_limits<int>::max());
  glm::ivec3 rhi(-1);
  for (int z = from.z; z < to.z; ++z)
  {
    for (int y = from.y; y < to.y; ++y)
    {
      const std::size_t row = fine.index(glm::ivec3(0, y, z));
      for (int x = from.x; x < to.x; ++x)
      {
        if (fine.test(row + x))
        {
          rlo = glm::min(rlo, glm::ivec3(x, y, z));
          rhi = glm::max(rhi, glm::ivec3(x, y, z));
        }
      }
    }
  }
  VoxelBox v; // empty: lo 0, hi -1
  if (rhi.x < 0)
  {
    return v;
  }
  RegionBox tight;
  tight.lo = rlo;
  tight.hi = rhi + 1;
  return voxelBounds(tight, regionSize, volumeDims);
}

namespace
{

constexpr int kBins = 12;

struct Bounds
{
  glm::ivec3 lo{ std::numeric_limits<int>::max() };
  glm::ivec3 hi{ std::numeric_limits<int>::min() };
  void grow(const VoxelBox& b)
  {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  void grow(const Bounds& b)
  {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  double area() const
  {
    if (hi.x < lo.x)
    {
      return 0.0;
    }
    // One voxel added per axis so flat boxes still cost something.
    const glm::dvec3 e = glm::dvec3(hi - lo) + glm::dvec3(1.0);
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

/// A box as the builder moves it: bounds, twice its centroid (lo + hi,
/// exact in integers) and its index. Partitioning this contiguous array in
/// place keeps every pass a linear scan (no indirection through an order).
struct Prim
{
  glm::ivec3 lo;
  glm::ivec3 hi;
  int id;
  int pad;
  double c2(int axis) const { return double(lo[axis]) + double(hi[axis]); }
};
static_assert(sizeof(Prim) == 32, "Prim: two per cache line pair");

/// Nodes of at most this many boxes are split by the exact SAH sweep.
constexpr int kExactSplitMax = 16;

/// A node to build: prims [begin, end), its index in the node array and its
/// depth. A subtree of k boxes takes exactly 2k - 1 nodes in depth-first
/// order, so every child's index is known before it is built: subtrees can
/// be built concurrently into one pre-sized array.
struct Job
{
  int begin, end, index, depth;
};

struct Builder
{
  std::vector<Prim>& prims;
  std::vector<BvhNode>& nodes;

  /// Splits prims[begin, end) (at least two); returns mid, begin < mid < end,
  /// and the node's bounds.
  /// Set while the top levels are built: their passes over many boxes run
  /// in chunks through it (merged in chunk order: the same result).
  const ParallelFor* top = nullptr;

  /// f(b, e) over [begin, end), in chunks through `top` when it is set and
  /// the range is large; results merged in order.
  template <typename R, typename F, typename M>
  R reduce(int begin, int end, F&& f, M&& merge) const
  {
    constexpr int chunk = 8192;
    if (!this->top || end - begin < 2 * chunk)
    {
      return f(begin, end);
    }
    const std::size_t chunks = static_cast<std::size_t>((end - begin + chunk - 1) / chunk);
    std::vector<R> parts(chunks);
    (*this->top)(chunks, 1, [&](std::size_t cb, std::size_t ce) {
      for (std::size_t c = cb; c < ce; ++c)
      {
        const int b = begin + static_cast<int>(c) * chunk;
        parts[c] = f(b, std::min(end, b + chunk));
      }
    });
    R r = parts[0];
    for (std::size_t c = 1; c < chunks; ++c)
    {
      merge(r, parts[c]);
    }
    return r;
  }

  struct Extent
  {
    Bounds bounds;
    glm::dvec3 cmin{ std::numeric_limits<double>::max() };
    glm::dvec3 cmax{ -std::numeric_limits<double>::max() };
  };

  struct Binned
  {
    std::array<std::array<Bounds, kBins>, 3> bins;
    std::array<std::array<int, kBins>, 3> counts{};
  };

  int split(int begin, int end, int depth, Bounds& bounds)
  {
    const Extent extent = this->reduce<Extent>(
      begin, end,
      [&](int b, int e) {
        Extent x;
        for (int i = b; i < e; ++i)
        {
          const Prim& p = prims[i];
          x.bounds.lo = glm::min(x.bounds.lo, p.lo);
          x.bounds.hi = glm::max(x.bounds.hi, p.hi);
          const glm::dvec3 c = glm::dvec3(p.lo) + glm::dvec3(p.hi);
          x.cmin = glm::min(x.cmin, c);
          x.cmax = glm::max(x.cmax, c);
        }
        return x;
      },
      [](Extent& a, const Extent& o) {
        a.bounds.grow(o.bounds);
        a.cmin = glm::min(a.cmin, o.cmin);
        a.cmax = glm::max(a.cmax, o.cmax);
      });
    bounds = extent.bounds;
    const glm::dvec3 cmin = extent.cmin;
    const glm::dvec3 cmax = extent.cmax;
    const glm::dvec3 ext = cmax - cmin;
    int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    if (end - begin == 2)
    {
      return begin + 1; // any split of two boxes is the same tree
    }
    if (end - begin <= kExactSplitMax && ext[axis] > 0.0 && depth < kMedianSplitDepth)
    {
      // Few boxes (most nodes of a tree): the exact SAH sweep over the
      // sorted boxes costs less than filling and sweeping 3 x kBins bins.
      return this->exactSplit(begin, end);
    }
    if (ext[axis] > 0.0 && depth < kMedianSplitDepth)
    {
      int bestAxis = -1;
      double bestPos = 0.0;
      double bestCost = std::numeric_limits<double>::max();
      // Binning every axis with a usable centroid extent, in one pass over
      // the boxes: 20% fewer nodes visited per ray than the longest axis
      // alone (ch2better, 512^2), for about twice the build work.
      glm::dvec3 scale(0.0);
      for (int a = 0; a < 3; ++a)
      {
        scale[a] = ext[a] > 0.0 ? kBins / ext[a] : 0.0;
      }
      const Binned binned = this->reduce<Binned>(
        begin, end,
        [&](int b, int e) {
          Binned x;
          for (int i = b; i < e; ++i)
          {
            const Prim& p = prims[i];
            for (int a = 0; a < 3; ++a)
            {
              const int k = std::min(kBins - 1, int((p.c2(a) - cmin[a]) * scale[a]));
              x.counts[a][k]++;
              x.bins[a][k].lo = glm::min(x.bins[a][k].lo, p.lo);
              x.bins[a][k].hi = glm::max(x.bins[a][k].hi, p.hi);
            }
          }
          return x;
        },
        [](Binned& a, const Binned& o) {
          for (int ax = 0; ax < 3; ++ax)
            for (int k = 0; k < kBins; ++k)
            {
              a.counts[ax][k] += o.counts[ax][k];
              a.bins[ax][k].grow(o.bins[ax][k]);
            }
        });
      const auto& bins = binned.bins;
      const auto& counts = binned.counts;
      for (int a = 0; a < 3; ++a)
      {
        if (!(ext[a] > 0.0))
        {
          continue;
        }
        // Sweep: cost of splitting after bin k = N_left*A_left + N_right*A_right.
        std::array<double, kBins> rightCost{};
        Bounds acc;
        int n = 0;
        for (int k = kBins - 1; k > 0; --k)
        {
          acc.grow(bins[a][k]);
          n += counts[a][k];
          rightCost[k] = n * acc.area();
        }
        acc = Bounds();
        n = 0;
        for (int k = 0; k < kBins - 1; ++k)
        {
          acc.grow(bins[a][k]);
          n += counts[a][k];
          const double cost = n * acc.area() + rightCost[k + 1];
          if (n > 0 && n < end - begin && cost < bestCost)
          {
            bestCost = cost;
            bestAxis = a;
            bestPos = cmin[a] + (k + 1) / scale[a];
          }
        }
      }
      if (bestAxis >= 0)
      {
        auto it = std::partition(prims.begin() + begin, prims.begin() + end,
          [&](const Prim& p) { return p.c2(bestAxis) < bestPos; });
        const int mid = static_cast<int>(it - prims.begin());
        if (mid > begin && mid < end)
        {
          return mid;
        }
      }
    }
    // Object median on the longest axis: always makes progress.
    const int mid = (begin + end) / 2;
    std::nth_element(prims.begin() + begin, prims.begin() + mid, prims.begin() + end,
      [&](const Prim& l, const Prim& r) { return l.c2(axis) < r.c2(axis); });
    return mid;
  }

  /// SAH over every split position of the boxes sorted by centroid on each
  /// axis (end - begin <= kExactSplitMax); reorders them along the best axis.
  int exactSplit(int begin, int end)
  {
    const int n = end - begin;
    std::array<Prim, kExactSplitMax> sorted[3];
    double bestCost = std::numeric_limits<double>::max();
    int bestAxis = 0, bestK = 1;
    for (int a = 0; a < 3; ++a)
    {
      std::copy(prims.begin() + begin, prims.begin() + end, sorted[a].begin());
      std::sort(sorted[a].begin(), sorted[a].begin() + n, [a](const Prim& l, const Prim& r) {
        return l.c2(a) < r.c2(a) || (l.c2(a) == r.c2(a) && l.id < r.id);
      });
      std::array<double, kExactSplitMax> rightArea{};
      Bounds acc;
      for (int k = n - 1; k > 0; --k)
      {
        acc.lo = glm::min(acc.lo, sorted[a][k].lo);
        acc.hi = glm::max(acc.hi, sorted[a][k].hi);
        rightArea[k] = acc.area();
      }
      acc = Bounds();
      for (int k = 1; k < n; ++k)
      {
        acc.lo = glm::min(acc.lo, sorted[a][k - 1].lo);
        acc.hi = glm::max(acc.hi, sorted[a][k - 1].hi);
        const double cost = k * acc.area() + (n - k) * rightArea[k];
        if (cost < bestCost)
        {
          bestCost = cost;
          bestAxis = a;
          bestK = k;
        }
      }
    }
    std::copy(sorted[bestAxis].begin(), sorted[bestAxis].begin() + n, prims.begin() + begin);
    return begin + bestK;
  }

  /// Builds node `j`; returns true with its children when it is interior.
  bool node(const Job& j, Job& left, Job& right)
  {
    BvhNode& nd = nodes[static_cast<std::size_t>(j.index)];
    if (j.end - j.begin == 1)
    {
      const Prim& p = prims[j.begin];
      nd.bounds = VoxelBox{ p.lo, p.hi };
      nd.box = p.id;
      return false;
    }
    Bounds bounds;
    const int mid = this->split(j.begin, j.end, j.depth, bounds);
    nd.bounds = VoxelBox{ bounds.lo, bounds.hi };
    nd.left = j.index + 1;
    nd.right = j.index + 2 * (mid - j.begin);
    left = { j.begin, mid, j.index + 1, j.depth + 1 };
    right = { mid, j.end, nd.right, j.depth + 1 };
    return true;
  }

  /// Builds the whole subtree of `j`; returns its deepest node's depth.
  int subtree(const Job& j)
  {
    std::vector<Job> stack{ j };
    int deepest = 0;
    while (!stack.empty())
    {
      const Job t = stack.back();
      stack.pop_back();
      deepest = std::max(deepest, t.depth);
      Job l{}, r{};
      if (this->node(t, l, r))
      {
        stack.push_back(r);
        stack.push_back(l);
      }
    }
    return deepest;
  }
};

/// Subtrees smaller than this are not split further before going parallel.
constexpr int kParallelMinBoxes = 2048;
/// Levels built serially at the top before the subtrees go parallel (up to
/// 2^4 = 16 subtrees: enough to balance a few threads).
constexpr int kSerialLevels = 4;

} // namespace

Bvh buildBvh(const std::vector<VoxelBox>& boxes, const ParallelFor& parallel)
{
  Bvh bvh;
  const int n = static_cast<int>(boxes.size());
  if (n == 0)
  {
    return bvh;
  }
  std::vector<Prim> prims(boxes.size());
  for (int i = 0; i < n; ++i)
  {
    prims[i] = Prim{ boxes[i].lo, boxes[i].hi, i, 0 };
  }
  bvh.nodes.resize(2 * boxes.size() - 1);
  Builder b{ prims, bvh.nodes };
  // The top levels serially (their splits scan many boxes), then the
  // subtrees below them concurrently; the result does not depend on the
  // thread count.
  std::vector<Job> jobs{ { 0, n, 0, 1 } };
  std::vector<Job> ready;
  b.top = &parallel;
  for (int level = 0; level < kSerialLevels && !jobs.empty(); ++level)
  {
    std::vector<Job> next;
    for (const Job& j : jobs)
    {
      Job l{}, r{};
      bvh.depth = std::max(bvh.depth, j.depth);
      if (j.end - j.begin < kParallelMinBoxes)
      {
        ready.push_back(j);
      }
      else if (b.node(j, l, r))
      {
        next.push_back(l);
        next.push_back(r);
      }
    }
    jobs.swap(next);
  }
  ready.insert(ready.end(), jobs.begin(), jobs.end());
  b.top = nullptr; // the subtrees run in parallel themselves
  std::vector<int> depths(ready.size(), 0);
  parallel(ready.size(), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
    {
      depths[i] = b.subtree(ready[i]);
    }
  });
  for (int d : depths)
  {
    bvh.depth = std::max(bvh.depth, d);
  }
  return bvh;
}

std::string validateBvh(const Bvh& bvh, const std::vector<VoxelBox>& boxes)
{
  if (bvh.nodes.empty())
  {
    return boxes.empty() ? std::string() : "no nodes for a non-empty box list";
  }
  if (bvh.depth > kMaxBvhDepth)
  {
    return "depth " + std::to_string(bvh.depth) + " exceeds " + std::to_string(kMaxBvhDepth);
  }
  std::vector<int> seen(boxes.size(), 0);
  auto inside = [](const VoxelBox& c, const VoxelBox& p) {
    return glm::all(glm::greaterThanEqual(c.lo, p.lo)) && glm::all(glm::lessThanEqual(c.hi, p.hi));
  };
  const int count = static_cast<int>(bvh.nodes.size());
  for (int i = 0; i < count; ++i)
  {
    const BvhNode& node = bvh.nodes[i];
    if (node.box >= 0)
    {
      if (node.left != -1 || node.right != -1 || node.box >= static_cast<int>(boxes.size()))
      {
        return "leaf " + std::to_string(i) + " is malformed";
      }
      const VoxelBox& bx = boxes[node.box];
      if (bx.lo != node.bounds.lo || bx.hi != node.bounds.hi)
      {
        return "leaf " + std::to_string(i) + " bounds differ from its box";
      }
      seen[node.box]++;
      continue;
    }
    if (node.left != i + 1 || node.right <= node.left || node.right >= count)
    {
      return "interior " + std::to_string(i) + " breaks depth-first order";
    }
    if (!inside(bvh.nodes[node.left].bounds, node.bounds) ||
      !inside(bvh.nodes[node.right].bounds, node.bounds))
    {
      return "interior " + std::to_string(i) + " does not contain its children";
    }
  }
  for (std::size_t i = 0; i < seen.size(); ++i)
  {
    if (seen[i] != 1)
    {
      return "box " + std::to_string(i) + " is in " + std::to_string(seen[i]) + " leaves";
    }
  }
  if (count != 2 * static_cast<int>(boxes.size()) - 1)
  {
    return "node count " + std::to_string(count) + " != 2 * boxes - 1";
  }
  return std::string();
}

} // namespace bvhv
