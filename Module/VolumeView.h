// SPDX-License-Identifier: BSD-3-Clause
/// @file VolumeView.h
/// @brief A non-owning view of voxel scalars: the core's only input from VTK.
///
/// Voxel (i, j, k), component c of a view lives at element
/// `((k * dims.y + j) * dims.x + i) * components + c` of `data`, i.e. x fastest,
/// components interleaved: the layout of vtkImageData point scalars.
#pragma once

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>

namespace bvhv
{

/// Scalar types the VTK GPU ray caster accepts (VTK_CHAR .. VTK_DOUBLE, no 64-bit ints).
enum class ScalarType
{
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Float32,
  Float64
};

/// Most components per voxel the mapper supports (as VTK's GPU mapper).
constexpr int kMaxComponents = 4;

/// Size in bytes of one scalar of `type`.
std::size_t scalarSize(ScalarType type);

/// Printable name of `type` ("uint8", ...).
const char* scalarTypeName(ScalarType type);

struct VolumeView
{
  const void* data = nullptr;
  ScalarType type = ScalarType::UInt8;
  /// Voxels along x, y, z held by `data`.
  glm::ivec3 dims{ 0 };
  /// Components per voxel, 1..kMaxComponents.
  int components = 1;
  /// Index of data's first voxel within the whole volume; non-zero when the
  /// view is one slab of a volume that is fed to RegionGrid piece by piece.
  glm::ivec3 offset{ 0 };

  std::size_t voxelCount() const
  {
    return static_cast<std::size_t>(dims.x) * dims.y * dims.z;
  }
};

/// Component `component` of element `element` (a voxel index, x fastest)
/// of `v` as a double: one switch per call, for the few reads that are not
/// in a typed inner loop (the cost model's ray ends, tests).
double scalarAt(const VolumeView& v, std::size_t element, int component = 0);

} // namespace bvhv
