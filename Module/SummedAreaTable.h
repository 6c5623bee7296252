// SPDX-License-Identifier: BSD-3-Clause
/// @file SummedAreaTable.h
/// @brief 3D summed-area table of 0/1 region flags (the paper's clustering tool).
#pragma once

#include "Parallel.h"

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bvhv
{

class SummedAreaTable
{
public:
  /// Builds the table of `flags` (one byte per region, x fastest, `counts` regions).
  void build(const std::vector<std::uint8_t>& flags, glm::ivec3 counts, const ParallelFor& parallel);

  /// Sum of flags in the half-open box [lo, hi).
  std::uint32_t sum(glm::ivec3 lo, glm::ivec3 hi) const
  {
    auto at = [this](int x, int y, int z) {
      return this->Table[(static_cast<std::size_t>(z) * this->Dims.y + y) * this->Dims.x + x];
    };
    return at(hi.x, hi.y, hi.z) - at(lo.x, hi.y, hi.z) - at(hi.x, lo.y, hi.z) -
      at(hi.x, hi.y, lo.z) + at(lo.x, lo.y, hi.z) + at(lo.x, hi.y, lo.z) + at(hi.x, lo.y, lo.z) -
      at(lo.x, lo.y, lo.z);
  }

  std::size_t memoryBytes() const { return this->Table.size() * sizeof(std::uint32_t); }

private:
  glm::ivec3 Dims{ 0 }; // counts + 1
  std::vector<std::uint32_t> Table;
};

} // namespace bvhv
