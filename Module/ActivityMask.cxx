// SPDX-License-Identifier: BSD-3-Clause
#include "ActivityMask.h"

#include <algorithm>
#include <stdexcept>

namespace bvhv
{

ActivityMask::ActivityMask(glm::ivec3 counts, bool value)
  : Counts(counts)
  , Size(static_cast<std::size_t>(counts.x) * counts.y * counts.z)
  , Words((Size + 63) / 64, value ? ~std::uint64_t(0) : 0)
{
  // Bits past the end stay zero so word comparisons and popcounts are exact.
  if (value && (this->Size & 63))
  {
    this->Words.back() = (std::uint64_t(1) << (this->Size & 63)) - 1;
  }
}

std::size_t ActivityMask::activeCount() const
{
  std::size_t n = 0;
  for (std::uint64_t w : this->Words)
  {
    n += static_cast<std::size_t>(__builtin_popcountll(w));
  }
  return n;
}

ActivityMask reduceActivity(const ActivityMask& fine, int factor)
{
  if (factor < 1)
  {
    throw std::invalid_argument("reduceActivity: factor must be >= 1");
  }
  if (factor == 1)
  {
    return fine;
  }
  const glm::ivec3 n = fine.counts();
  const glm::ivec3 m = (n + factor - 1) / factor;
  ActivityMask out(m);
  for (int z = 0; z < n.z; ++z)
  {
    for (int y = 0; y < n.y; ++y)
    {
      const std::size_t row = fine.index(glm::ivec3(0, y, z));
      const std::size_t outRow = out.index(glm::ivec3(0, y / factor, z / factor));
      for (int x = 0; x < n.x; ++x)
      {
        if (fine.test(row + x))
        {
          out.set(outRow + x / factor, true);
        }
      }
    }
  }
  return out;
}

} // namespace bvhv
