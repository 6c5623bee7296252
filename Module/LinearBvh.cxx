// SPDX-License-Identifier: BSD-3-Clause
#include "LinearBvh.h"

namespace bvhv
{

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
  // Skip indices: the root's is the node count; a left child's is its
  // sibling (the parent's right child); a right child's is its parent's.
  if (!out.nodes.empty())
  {
    out.nodes[0].payload = static_cast<std::uint32_t>(out.nodes.size());
    for (std::size_t i = 0; i < out.nodes.size(); ++i)
    {
      const GpuBvhNode& g = out.nodes[i];
      if (g.link != kLeafLink)
      {
        out.nodes[i + 1].payload = g.link;
        out.nodes[g.link].payload = g.payload;
      }
    }
  }
  return out;
}

} // namespace bvhv
