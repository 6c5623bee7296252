// SPDX-License-Identifier: BSD-3-Clause
/// @file ScalarConvert.h
/// @brief Outward rounding of scalars to float, so stored ranges stay conservative.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

namespace bvhv
{

/// Largest float <= v (v not NaN).
template <typename T>
inline float floatDown(T v)
{
  const float f = static_cast<float>(v);
  if constexpr (sizeof(T) >= 4 && !std::is_same_v<T, float>)
  {
    if (static_cast<double>(f) > static_cast<double>(v))
    {
      return std::nextafter(f, -std::numeric_limits<float>::infinity());
    }
  }
  return f;
}

/// Smallest float >= v (v not NaN).
template <typename T>
inline float floatUp(T v)
{
  const float f = static_cast<float>(v);
  if constexpr (sizeof(T) >= 4 && !std::is_same_v<T, float>)
  {
    if (static_cast<double>(f) < static_cast<double>(v))
    {
      return std::nextafter(f, std::numeric_limits<float>::infinity());
    }
  }
  return f;
}

} // namespace bvhv
