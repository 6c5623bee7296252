// SPDX-License-Identifier: BSD-3-Clause
#include "VolumeView.h"

#include <cstdint>

namespace bvhv
{

std::size_t scalarSize(ScalarType type)
{
  switch (type)
  {
    case ScalarType::Int8:
    case ScalarType::UInt8:
      return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16:
      return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32:
      return 4;
    case ScalarType::Float64:
      return 8;
  }
  return 0;
}

const char* scalarTypeName(ScalarType type)
{
  switch (type)
  {
    case ScalarType::Int8:
      return "int8";
    case ScalarType::UInt8:
      return "uint8";
    case ScalarType::Int16:
      return "int16";
    case ScalarType::UInt16:
      return "uint16";
    case ScalarType::Int32:
      return "int32";
    case ScalarType::UInt32:
      return "uint32";
    case ScalarType::Float32:
      return "float32";
    case ScalarType::Float64:
      return "float64";
  }
  return "?";
}

namespace
{
template <typename T>
double typedAt(const VolumeView& v, std::size_t at)
{
  return static_cast<double>(static_cast<const T*>(v.data)[at]);
}
} // namespace

double scalarAt(const VolumeView& v, std::size_t element, int component)
{
  const std::size_t at = element * static_cast<std::size_t>(v.components) + component;
  switch (v.type)
  {
    case ScalarType::Int8: return typedAt<std::int8_t>(v, at);
    case ScalarType::UInt8: return typedAt<std::uint8_t>(v, at);
    case ScalarType::Int16: return typedAt<std::int16_t>(v, at);
    case ScalarType::UInt16: return typedAt<std::uint16_t>(v, at);
    case ScalarType::Int32: return typedAt<std::int32_t>(v, at);
    case ScalarType::UInt32: return typedAt<std::uint32_t>(v, at);
    case ScalarType::Float32: return typedAt<float>(v, at);
    case ScalarType::Float64: return typedAt<double>(v, at);
  }
  return 0.0;
}

} // namespace bvhv
