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

struct Builder
{
  const std::vector<VoxelBox>& boxes;
  std::vector<glm::dvec3> centroid;
  std::vector<int> order;

  /// Splits order[begin, end) (at least two boxes); returns mid, begin < mid < end.
  int split(int begin, int end, int depth)
  {
    glm::dvec3 cmin(std::numeric_limits<double>::max());
    glm::dvec3 cmax(-std::numeric_limits<double>::max());
    for (int i = begin; i < end; ++i)
    {
      cmin = glm::min(cmin, centroid[order[i]]);
      cmax = glm::max(cmax, centroid[order[i]]);
    }
    const glm::dvec3 ext = cmax - cmin;
    int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    if (ext[axis] > 0.0 && depth < kMedianSplitDepth)
    {
      int bestAxis = -1;
      double bestPos = 0.0;
      double bestCost = std::numeric_limits<double>::max();
      // Binning every axis with a usable centroid extent, in one pass over
      // the boxes: 20% fewer nodes visited per ray than the longest axis
      // alone (ch2better, 512^2), for about twice the build work.
      std::array<std::array<Bounds, kBins>, 3> bins;
      std::array<std::array<int, kBins>, 3> counts{};
      glm::dvec3 scale(0.0);
      for (int a = 0; a < 3; ++a)
      {
        scale[a] = ext[a] > 0.0 ? kBins / ext[a] : 0.0;
      }
      for (int i = begin; i < end; ++i)
      {
        const glm::dvec3& c = centroid[order[i]];
        for (int a = 0; a < 3; ++a)
        {
          const int b = std::min(kBins - 1, int((c[a] - cmin[a]) * scale[a]));
          counts[a][b]++;
          bins[a][b].grow(boxes[order[i]]);
        }
      }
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
        auto it = std::partition(order.begin() + begin, order.begin() + end,
          [&](int i) { return centroid[i][bestAxis] < bestPos; });
        const int mid = static_cast<int>(it - order.begin());
        if (mid > begin && mid < end)
        {
          return mid;
        }
      }
    }
    // Object median on the longest axis: always makes progress.
    const int mid = (begin + end) / 2;
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
      [&](int l, int r) { return centroid[l][axis] < centroid[r][axis]; });
    return mid;
  }
};

struct Task
{
  int begin, end;
  int parent; // node whose right child this task becomes, -1 for the root and left children
  int depth;
};

} // namespace

Bvh buildBvh(const std::vector<VoxelBox>& boxes)
{
  Bvh bvh;
  const int n = static_cast<int>(boxes.size());
  if (n == 0)
  {
    return bvh;
  }
  Builder b{ boxes, {}, {} };
  b.centroid.resize(boxes.size());
  b.order.resize(boxes.size());
  for (int i = 0; i < n; ++i)
  {
    b.centroid[i] = (glm::dvec3(boxes[i].lo) + glm::dvec3(boxes[i].hi)) * 0.5;
    b.order[i] = i;
  }
  bvh.nodes.reserve(2 * boxes.size() - 1);
  // Depth-first: the left task is popped right after its parent, so it lands
  // at parent + 1; the right child's index is patched into the parent later.
  std::vector<Task> stack{ { 0, n, -1, 1 } };
  while (!stack.empty())
  {
    const Task t = stack.back();
    stack.pop_back();
    const int index = static_cast<int>(bvh.nodes.size());
    bvh.nodes.emplace_back();
    if (t.parent >= 0)
    {
      bvh.nodes[t.parent].right = index;
    }
    bvh.depth = std::max(bvh.depth, t.depth);
    Bounds bounds;
    for (int i = t.begin; i < t.end; ++i)
    {
      bounds.grow(boxes[b.order[i]]);
    }
    bvh.nodes[index].bounds = VoxelBox{ bounds.lo, bounds.hi };
    if (t.end - t.begin == 1)
    {
      bvh.nodes[index].box = b.order[t.begin];
      continue;
    }
    const int mid = b.split(t.begin, t.end, t.depth);
    bvh.nodes[index].left = index + 1;
    stack.push_back({ mid, t.end, index, t.depth + 1 });
    stack.push_back({ t.begin, mid, -1, t.depth + 1 });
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
