// SPDX-License-Identifier: BSD-3-Clause
#include "LinearBvh.h"

namespace bvhv
{

LinearBvh linearize(const Bvh& bvh)
{
  LinearBvh out;
  out.depth = bvh.depth;
  out.nodes.resize(bvh.nodes.size());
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
    g.payload = n.box >= 0 ? static_cast<std::uint32_t>(n.box) : 0u;
  }
  return out;
}

} // namespace bvhv
