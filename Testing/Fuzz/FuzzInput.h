// SPDX-License-Identifier: BSD-3-Clause
/// @file FuzzInput.h
/// @brief Reads fuzzer bytes as decisions; a PRNG seeded from them fills in.
///
/// Every decision of a fuzz case (dims, scalar type, voxel values, transfer
/// function, region size, rays, ...) is one call here. The first calls read
/// the input bytes in order, so libFuzzer's mutations map onto decisions;
/// once the bytes are used up a splitmix64 stream seeded with a hash of the
/// whole input continues, so a short input still decodes to a full scene
/// and the same bytes always decode to the same scene.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>

namespace bvhv::fuzz
{

class ByteSource
{
public:
  ByteSource(const std::uint8_t* data, std::size_t size)
    : Data(data)
    , Size(size)
  {
    std::uint64_t h = 1469598103934665603ull; // FNV-1a
    for (std::size_t i = 0; i < size; ++i)
    {
      h = (h ^ data[i]) * 1099511628211ull;
    }
    this->State = h;
  }

  std::uint8_t byte()
  {
    if (this->Pos < this->Size)
    {
      return this->Data[this->Pos++];
    }
    return static_cast<std::uint8_t>(this->next() >> 56);
  }

  std::uint32_t u32()
  {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
    {
      v = (v << 8) | this->byte();
    }
    return v;
  }

  /// Uniform-ish integer in [lo, hi] (inclusive).
  int range(int lo, int hi)
  {
    const std::uint32_t span = static_cast<std::uint32_t>(hi - lo) + 1u;
    const std::uint32_t v = span <= 256u ? this->byte() : this->u32();
    return lo + static_cast<int>(v % span);
  }

  /// In [0, 1).
  double unit() { return this->u32() * (1.0 / 4294967296.0); }

  /// True with probability about percent/100.
  bool chance(int percent) { return this->range(0, 99) < percent; }

  template <typename T>
  T pick(std::initializer_list<T> options)
  {
    return options.begin()[this->range(0, static_cast<int>(options.size()) - 1)];
  }

  /// Bytes of the input consumed so far (the rest came from the PRNG).
  std::size_t consumed() const { return this->Pos; }

private:
  std::uint64_t next()
  {
    std::uint64_t z = (this->State += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  const std::uint8_t* Data;
  std::size_t Size;
  std::size_t Pos = 0;
  std::uint64_t State;
};

} // namespace bvhv::fuzz
