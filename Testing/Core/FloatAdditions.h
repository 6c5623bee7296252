// SPDX-License-Identifier: BSD-3-Clause
/// @file FloatAdditions.h
/// @brief The reference the exact-jump tests compare with: n plain float
/// additions. A file that includes it must be compiled with
/// -ffp-contract=off (the CMakeLists do), or the loop could be fused.
#pragma once

#include "ExactSteps.h"

#include <glm/vec3.hpp>

#include <cstdint>

namespace bvhv::test
{

/// p after n additions p += d, one by one.
inline glm::vec3 additions(glm::vec3 p, glm::vec3 d, std::uint32_t n)
{
  for (std::uint32_t i = 0; i < n; ++i)
  {
    p += d;
  }
  return p;
}

inline bool sameBits(glm::vec3 a, glm::vec3 b)
{
  return floatBits(a.x) == floatBits(b.x) && floatBits(a.y) == floatBits(b.y) &&
    floatBits(a.z) == floatBits(b.z);
}

} // namespace bvhv::test
