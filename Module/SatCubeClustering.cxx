// SPDX-License-Identifier: BSD-3-Clause
/// The paper's clustering: greedy fully active cubes over a summed-area table.
#include "Clustering.h"
#include "SummedAreaTable.h"

#include <algorithm>
#include <stdexcept>

namespace bvhv
{

std::vector<RegionBox> clusterSatCubes(
  const ActivityMask& mask, int largestCube, const ParallelFor& parallel)
{
  if (largestCube < 1 || (largestCube & (largestCube - 1)) != 0)
  {
    throw std::invalid_argument("clusterSatCubes: largestCube must be a power of two");
  }
  const glm::ivec3 n = mask.counts();
  const std::size_t total = mask.size();
  // Regions still free to join a cube: active and not yet clustered.
  std::vector<std::uint8_t> avail(total);
  parallel(total, 1 << 16, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
    {
      avail[i] = mask.test(i) ? 1 : 0;
    }
  });
  auto at = [&](int x, int y, int z) -> std::uint8_t& {
    return avail[(static_cast<std::size_t>(z) * n.y + y) * n.x + x];
  };

  std::vector<RegionBox> boxes;
  SummedAreaTable sat;
  const int smallest = std::min(largestCube, 2);
  for (int c = largestCube; c >= smallest; c /= 2)
  {
    if (c > n.x || c > n.y || c > n.z)
    {
      continue;
    }
    // The table holds the regions free when this size's pass starts; a cube
    // taken during the pass is seen through `avail`: two equal cubes overlap
    // only if one holds a corner of the other, so checking the candidate's
    // corners against `avail` rules out overlap with this pass's cubes.
    sat.build(avail, n, parallel);
    const std::uint32_t full = static_cast<std::uint32_t>(c) * c * c;
    for (int z = 0; z + c <= n.z; ++z)
    {
      for (int y = 0; y + c <= n.y; ++y)
      {
        for (int x = 0; x + c <= n.x; ++x)
        {
          const int x1 = x + c - 1, y1 = y + c - 1, z1 = z + c - 1;
          if (!at(x, y, z) || !at(x1, y, z) || !at(x, y1, z) || !at(x1, y1, z) ||
            !at(x, y, z1) || !at(x1, y, z1) || !at(x, y1, z1) || !at(x1, y1, z1))
          {
            continue;
          }
          const glm::ivec3 lo(x, y, z), hi(x + c, y + c, z + c);
          if (sat.sum(lo, hi) != full)
          {
            continue;
          }
          for (int k = z; k < hi.z; ++k)
          {
            for (int j = y; j < hi.y; ++j)
            {
              std::fill_n(&at(x, j, k), c, std::uint8_t(0));
            }
          }
          boxes.push_back({ lo, hi, full });
          x += c - 1; // the next c-1 positions on this row overlap the cube
        }
      }
    }
  }
  // Whatever is left becomes 1-region cubes.
  for (int z = 0; z < n.z; ++z)
  {
    for (int y = 0; y < n.y; ++y)
    {
      for (int x = 0; x < n.x; ++x)
      {
        if (at(x, y, z))
        {
          boxes.push_back({ glm::ivec3(x, y, z), glm::ivec3(x + 1, y + 1, z + 1), 1 });
        }
      }
    }
  }
  return boxes;
}

} // namespace bvhv
