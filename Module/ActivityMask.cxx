// SPDX-License-Identifier: BSD-3-Clause
#include "ActivityMask.h"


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

} // namespace bvhv
