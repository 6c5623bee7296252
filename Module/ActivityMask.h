// SPDX-License-Identifier: BSD-3-Clause
/// @file ActivityMask.h
/// @brief One bit per region: may a sample in this region contribute?
///
/// Bits are packed 64 to a word in the grid's linear region order (x fastest),
/// so a parallel pass that owns whole words never races.
#pragma once

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bvhv
{

class ActivityMask
{
public:
  ActivityMask() = default;
  explicit ActivityMask(glm::ivec3 counts, bool value = false);

  glm::ivec3 counts() const { return this->Counts; }
  std::size_t size() const { return this->Size; }

  bool test(std::size_t i) const { return (this->Words[i >> 6] >> (i & 63)) & 1u; }
  bool test(glm::ivec3 r) const { return this->test(this->index(r)); }
  void set(std::size_t i, bool v)
  {
    const std::uint64_t bit = std::uint64_t(1) << (i & 63);
    this->Words[i >> 6] = v ? (this->Words[i >> 6] | bit) : (this->Words[i >> 6] & ~bit);
  }
  std::size_t index(glm::ivec3 r) const
  {
    return (static_cast<std::size_t>(r.z) * this->Counts.y + r.y) * this->Counts.x + r.x;
  }

  std::size_t activeCount() const;
  std::vector<std::uint64_t>& words() { return this->Words; }
  const std::vector<std::uint64_t>& words() const { return this->Words; }

  bool operator==(const ActivityMask& o) const
  {
    return this->Counts == o.Counts && this->Words == o.Words;
  }
  bool operator!=(const ActivityMask& o) const { return !(*this == o); }

private:
  glm::ivec3 Counts{ 0 };
  std::size_t Size = 0;
  std::vector<std::uint64_t> Words;
};

/// The mask of blocks of `factor`^3 regions of `fine` (the last block on an
/// axis may be shorter): a block is active when any of its regions is.
/// Counts: ceil(fine.counts() / factor). factor 1 returns a copy; factor < 1
/// throws std::invalid_argument.
ActivityMask reduceActivity(const ActivityMask& fine, int factor);

} // namespace bvhv
