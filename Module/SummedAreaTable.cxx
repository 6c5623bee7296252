// SPDX-License-Identifier: BSD-3-Clause
#include "SummedAreaTable.h"

namespace bvhv
{

void SummedAreaTable::build(
  const std::vector<std::uint8_t>& flags, glm::ivec3 counts, const ParallelFor& parallel)
{
  this->Dims = counts + glm::ivec3(1);
  const glm::ivec3 D = this->Dims;
  this->Table.assign(static_cast<std::size_t>(D.x) * D.y * D.z, 0);
  auto T = [this, D](int x, int y, int z) -> std::uint32_t& {
    return this->Table[(static_cast<std::size_t>(z) * D.y + y) * D.x + x];
  };
  // Separable prefix sums: along x per row, then y per slice column, then z.
  parallel(static_cast<std::size_t>(counts.z), 1, [&](std::size_t zb, std::size_t ze) {
    for (int z = static_cast<int>(zb); z < static_cast<int>(ze); ++z)
    {
      for (int y = 0; y < counts.y; ++y)
      {
        const std::uint8_t* row =
          &flags[(static_cast<std::size_t>(z) * counts.y + y) * counts.x];
        std::uint32_t run = 0;
        for (int x = 0; x < counts.x; ++x)
        {
          run += row[x];
          T(x + 1, y + 1, z + 1) = run;
        }
      }
      for (int y = 1; y <= counts.y; ++y)
      {
        for (int x = 1; x <= counts.x; ++x)
        {
          T(x, y, z + 1) += T(x, y - 1, z + 1);
        }
      }
    }
  });
  parallel(static_cast<std::size_t>(counts.y), 1, [&](std::size_t yb, std::size_t ye) {
    for (int y = static_cast<int>(yb) + 1; y <= static_cast<int>(ye); ++y)
    {
      for (int z = 1; z <= counts.z; ++z)
      {
        for (int x = 1; x <= counts.x; ++x)
        {
          T(x, y, z) += T(x, y, z - 1);
        }
      }
    }
  });
}

} // namespace bvhv
