// SPDX-License-Identifier: BSD-3-Clause
#include "LinearBvh.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace bvhv
{

namespace
{
/// Skip indices of a depth-first array whose links are set: the root's is
/// the node count; a left child's is its sibling (the parent's right child);
/// a right child's is its parent's.
void setSkipIndices(LinearBvh& bvh)
{
  if (bvh.nodes.empty())
  {
    return;
  }
  bvh.nodes[0].payload = static_cast<std::uint32_t>(bvh.nodes.size());
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i)
  {
    const GpuBvhNode& g = bvh.nodes[i];
    if (g.link != kLeafLink)
    {
      bvh.nodes[i + 1].payload = g.link;
      bvh.nodes[g.link].payload = g.payload;
    }
  }
}
/// Skip indices of a depth-first array from each node's parent (-1 for the
/// root): i + the size of i's subtree. Any arity.
void setSkipIndicesFromParents(LinearBvh& bvh, const std::vector<std::int64_t>& parent)
{
  std::vector<std::uint32_t> size(bvh.nodes.size(), 1u);
  for (std::size_t i = bvh.nodes.size(); i-- > 1;)
  {
    size[static_cast<std::size_t>(parent[i])] += size[i];
  }
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i)
  {
    bvh.nodes[i].payload = static_cast<std::uint32_t>(i) + size[i];
  }
}
} // namespace

LinearBvh linearize(const Bvh& bvh)
{
  LinearBvh out;
  out.depth = bvh.depth;
  out.nodes.resize(bvh.nodes.size());
  out.leafBox.resize(bvh.nodes.size());
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i)
  {
    const BvhNode& n = bvh.nodes[i];
    GpuBvhNode& g = out.nodes[i];
    for (int a = 0; a < 3; ++a)
    {
      g.lo[a] = static_cast<std::uint32_t>(n.bounds.lo[a]);
      g.hi[a] = static_cast<std::uint32_t>(n.bounds.hi[a]);
    }
    // Build order is already depth-first with the left child next.
    g.link = n.box >= 0 ? kLeafLink : static_cast<std::uint32_t>(n.right);
    out.leafBox[i] = n.box >= 0 ? n.box : -1;
  }
  setSkipIndices(out);
  return out;
}

LinearBvh orderForEye(const LinearBvh& bvh, glm::vec3 eye)
{
  LinearBvh out;
  out.depth = bvh.depth;
  const std::size_t count = bvh.nodes.size();
  out.nodes.reserve(count);
  out.leafBox.reserve(count);
  auto dist2 = [&](std::uint32_t i) {
    const GpuBvhNode& n = bvh.nodes[i];
    // In double: an eye far away (a parallel projection's) still orders.
    double d2 = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      const double d = 0.5 * (double(n.lo[a]) + double(n.hi[a])) - double(eye[a]);
      d2 += d * d;
    }
    return d2;
  };
  // Depth first over an explicit stack (binary or collapsed trees: the
  // children through linearChildren); an entry is (source node, its new
  // parent or -1, whether it is that parent's second child: its `link`).
  struct Entry
  {
    std::uint32_t src;
    std::int64_t parent;
    bool second;
  };
  std::vector<Entry> stack;
  std::vector<std::int64_t> parents;
  parents.reserve(count);
  if (count)
    stack.push_back({ 0u, -1, false });
  while (!stack.empty())
  {
    const Entry e = stack.back();
    stack.pop_back();
    const std::uint32_t dst = static_cast<std::uint32_t>(out.nodes.size());
    if (e.second)
      out.nodes[static_cast<std::size_t>(e.parent)].link = dst;
    out.nodes.push_back(bvh.nodes[e.src]);
    out.leafBox.push_back(bvh.leafBox[e.src]);
    parents.push_back(e.parent);
    if (bvh.nodes[e.src].link == kLeafLink)
      continue;
    std::vector<std::uint32_t> kids = linearChildren(bvh, e.src);
    // Nearest first; ties keep the old order.
    std::stable_sort(kids.begin(), kids.end(),
      [&](std::uint32_t l, std::uint32_t r) { return dist2(l) < dist2(r); });
    // Pushed last to first: the first is emitted next (dst + 1).
    for (std::size_t k = kids.size(); k-- > 0;)
      stack.push_back({ kids[k], static_cast<std::int64_t>(dst), k == 1 });
  }
  setSkipIndicesFromParents(out, parents);
  return out;
}

std::vector<std::uint32_t> linearChildren(const LinearBvh& bvh, std::uint32_t i)
{
  std::vector<std::uint32_t> out;
  const std::uint32_t end = bvh.nodes[i].payload;
  for (std::uint32_t c = i + 1; c < end; c = bvh.nodes[c].payload)
  {
    out.push_back(c);
  }
  return out;
}

double nodeSurfaceArea(const GpuBvhNode& n)
{
  double e[3];
  for (int a = 0; a < 3; ++a)
  {
    e[a] = double(n.hi[a]) - double(n.lo[a]) + 1.0;
  }
  return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
}

LinearBvh collapseForArrayWalk(const LinearBvh& bvh, double minAreaRatio)
{
  const std::size_t count = bvh.nodes.size();
  if (count == 0 || !(minAreaRatio < 1.0))
  {
    return bvh;
  }
  if (count >= kLeafLink)
  {
    throw std::length_error("collapseForArrayWalk: more nodes than 32-bit indices hold");
  }
  // Removing interior nodes keeps the depth-first order of the others (a
  // removed node's children take its place, in order), so one pass in array
  // order (parents before children) decides, and the kept nodes' new
  // indices are their ranks: O(nodes), no allocation per node (a TF edit
  // at 16.8 M regions rebuilds a tree of about 135 K nodes).
  struct Seen
  {
    std::uint32_t parent = 0; // the nearest kept ancestor
    std::uint32_t rank = 0;   // kept nodes before this one
    int depth = 1;            // in the collapsed tree (kept nodes)
    bool kept = true;
  };
  std::vector<Seen> w(count + 1); // one past the end: rank = the kept count
  for (std::size_t i = 0; i < count; ++i)
  {
    const GpuBvhNode& n = bvh.nodes[i];
    Seen& x = w[i];
    if (i > 0 && n.link != kLeafLink &&
      nodeSurfaceArea(n) > minAreaRatio * nodeSurfaceArea(bvh.nodes[x.parent]))
    {
      x.kept = false;
    }
    w[i + 1].rank = x.rank + (x.kept ? 1u : 0u);
    if (i > 0 && x.kept)
    {
      x.depth = w[x.parent].depth + 1;
    }
    if (n.link != kLeafLink)
    {
      // The children (i + 1, then through the skip indices: any arity);
      // those of a removed node hang from its kept ancestor.
      const std::uint32_t up = x.kept ? static_cast<std::uint32_t>(i) : x.parent;
      for (std::uint32_t c = static_cast<std::uint32_t>(i) + 1; c < n.payload;
           c = bvh.nodes[c].payload)
      {
        w[c].parent = up;
      }
    }
  }
  LinearBvh out;
  out.nodes.reserve(w[count].rank);
  out.leafBox.reserve(w[count].rank);
  for (std::size_t i = 0; i < count; ++i)
  {
    if (!w[i].kept)
    {
      continue;
    }
    GpuBvhNode n = bvh.nodes[i];
    n.payload = w[n.payload].rank; // the first kept node after the subtree
    out.nodes.push_back(n);
    out.leafBox.push_back(bvh.leafBox[i]);
    out.depth = std::max(out.depth, w[i].depth);
  }
  // An interior node's `link`: its second child, the first child's skip index.
  for (std::size_t i = 0; i < out.nodes.size(); ++i)
  {
    if (out.nodes[i].link != kLeafLink)
    {
      out.nodes[i].link = out.nodes[i + 1].payload;
    }
  }
  return out;
}

bool compactRepresentable(const std::vector<GpuBvhNode>& nodes)
{
  for (const GpuBvhNode& n : nodes)
  {
    for (int a = 0; a < 3; ++a)
    {
      if (n.lo[a] > kCompactMaxCoord || n.hi[a] > kCompactMaxCoord)
        return false;
    }
    if (n.payload >= kCompactLeafBit)
      return false;
  }
  return true;
}

std::vector<CompactBvhNode> packCompactNodes(const std::vector<GpuBvhNode>& nodes)
{
  std::vector<CompactBvhNode> out(nodes.size());
  auto c = [](std::uint32_t x) { return x > kCompactMaxCoord ? kCompactMaxCoord : x; };
  for (std::size_t i = 0; i < nodes.size(); ++i)
  {
    const GpuBvhNode& n = nodes[i];
    CompactBvhNode& o = out[i];
    o.v[0] = c(n.lo[0]) | (c(n.lo[1]) << 16);
    o.v[1] = c(n.lo[2]) | (c(n.hi[0]) << 16);
    o.v[2] = c(n.hi[1]) | (c(n.hi[2]) << 16);
    o.v[3] = (n.payload & ~kCompactLeafBit) | (n.link == kLeafLink ? kCompactLeafBit : 0u);
  }
  return out;
}

std::vector<GpuBvhNode> widenedFloatNodes(
  const std::vector<GpuBvhNode>& nodes, glm::vec3 gridMax, float margin)
{
  auto bits = [](float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
  };
  std::vector<GpuBvhNode> out(nodes);
  for (GpuBvhNode& n : out)
  {
    const bool empty = n.lo[0] > n.hi[0] || n.lo[1] > n.hi[1] || n.lo[2] > n.hi[2];
    for (int a = 0; a < 3; ++a)
    {
      const float lo = static_cast<float>(n.lo[a]);
      const float hi = static_cast<float>(n.hi[a]);
      const float wideLo = n.lo[a] == 0u && gridMax[a] < 1.0e30f ? -kNodeOutside : lo - margin;
      const float wideHi = hi >= gridMax[a] ? kNodeOutside : hi + margin;
      n.lo[a] = bits(empty ? -1.0e30f : wideLo);
      n.hi[a] = bits(empty ? -1.0e30f : wideHi);
    }
  }
  return out;
}

std::string validateLinearBvh(const LinearBvh& bvh, const std::vector<VoxelBox>& boxes)
{
  const std::size_t count = bvh.nodes.size();
  if (count == 0)
  {
    return boxes.empty() ? std::string() : "no nodes for a non-empty box list";
  }
  if (bvh.leafBox.size() != count)
  {
    return "leafBox has " + std::to_string(bvh.leafBox.size()) + " entries for " +
      std::to_string(count) + " nodes";
  }
  if (count > 2 * boxes.size() - 1)
  {
    return "node count " + std::to_string(count) + " > 2 * boxes - 1";
  }
  if (bvh.depth > kMaxBvhDepth)
  {
    return "depth " + std::to_string(bvh.depth) + " exceeds " + std::to_string(kMaxBvhDepth);
  }
  if (bvh.nodes[0].payload != count)
  {
    return "root skip index " + std::to_string(bvh.nodes[0].payload) + " != node count";
  }
  auto inside = [](const GpuBvhNode& c, const GpuBvhNode& p) {
    for (int a = 0; a < 3; ++a)
    {
      if (c.lo[a] < p.lo[a] || c.hi[a] > p.hi[a])
        return false;
    }
    return true;
  };
  std::vector<int> seen(boxes.size(), 0);
  for (std::size_t i = 0; i < count; ++i)
  {
    const GpuBvhNode& n = bvh.nodes[i];
    const std::string at = "node " + std::to_string(i);
    if (n.payload <= i || n.payload > count)
    {
      return at + ": skip index " + std::to_string(n.payload) + " outside (i, count]";
    }
    if (n.link == kLeafLink)
    {
      const int b = bvh.leafBox[i];
      if (b < 0 || b >= static_cast<int>(boxes.size()))
      {
        return at + ": leaf names box " + std::to_string(b);
      }
      for (int a = 0; a < 3; ++a)
      {
        if (n.lo[a] != static_cast<std::uint32_t>(boxes[b].lo[a]) ||
          n.hi[a] != static_cast<std::uint32_t>(boxes[b].hi[a]))
        {
          return at + ": leaf bounds differ from box " + std::to_string(b);
        }
      }
      ++seen[b];
      continue;
    }
    if (bvh.leafBox[i] != -1)
    {
      return at + ": interior node names box " + std::to_string(bvh.leafBox[i]);
    }
    if (n.link <= i + 1 || n.link >= n.payload)
    {
      return at + ": second child " + std::to_string(n.link) + " outside its subtree";
    }
    if (bvh.nodes[i + 1].payload != n.link)
    {
      return at + ": children's skip indices do not chain";
    }
    // The children: i + 1, then through the skip indices to exactly n's own.
    std::size_t c = i + 1;
    while (c < n.payload)
    {
      if (!inside(bvh.nodes[c], n))
      {
        return at + ": does not contain its children";
      }
      if (bvh.nodes[c].payload <= c)
      {
        return at + ": a child's skip index goes back";
      }
      c = bvh.nodes[c].payload;
    }
    if (c != n.payload)
    {
      return at + ": children's skip indices do not chain";
    }
  }
  for (std::size_t b = 0; b < seen.size(); ++b)
  {
    if (seen[b] != 1)
    {
      return "box " + std::to_string(b) + " is in " + std::to_string(seen[b]) + " leaves";
    }
  }
  return std::string();
}

} // namespace bvhv
