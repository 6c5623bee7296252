// SPDX-License-Identifier: BSD-3-Clause
/// @file FuzzScene.h
/// @brief One fuzz case decoded from bytes: a small volume, its region grid
/// settings, transfer functions, blend mode, clustering settings and rays.
///
/// What a case may hold (all chosen by FuzzInput.h's ByteSource):
/// - dims 1..24 per axis (1-voxel-thick, prime, non-power-of-two sizes
///   favoured), any of the core's 8 scalar types, 1..4 components; values
///   from constant / uniform / blocky levels / blobs / ramps, plus NaN, +-Inf,
///   denormals, -0, type extremes, and sometimes a whole NaN slab;
/// - region sizes 1..64 (cubic or not), apron 0..2, both NaN policies, the
///   grid built in one call or accumulated from random sub-boxes, serially
///   or on threads;
/// - per transfer: a piecewise-linear function with zero gaps, steps and
///   spikes, turned into the table activity uses either as the mapper does
///   (conservativeTable, while the renderer reads a VTK-like sampled table of
///   at least as many entries) or directly (sampled or raw entries, the
///   renderer reading the same table); table ranges are the data range as
///   VTK computes it (NaN ignored, +-Inf kept), random, degenerate, inverted
///   or one ulp wide;
/// - every blend mode (isovalues, average ranges), both clusterings,
///   MaxEmptyFraction 0..0.9;
/// - rays (decodeRays, once the boxes are known): axis-parallel, in a plane,
///   diagonal, random, aimed at box corners, starting on box corners, edges
///   and faces or inside boxes, with various [tmin, tmax].
#pragma once

#include "FuzzInput.h"

#include "Activity.h"
#include "Bvh.h"
#include "Clustering.h"
#include "RayTraversal.h"
#include "RegionGrid.h"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace bvhv::fuzz
{

struct RayCase
{
  Ray ray;
  float tmin = 0.0f;
  float tmax = 1e4f;
  int k = 1; ///< firstLeaves list length
};

struct FuzzScene
{
  glm::ivec3 dims{ 1 };
  ScalarType type = ScalarType::UInt8;
  int components = 1;
  /// The voxels as the core reads them (8-byte aligned storage).
  std::vector<std::uint64_t> storage;
  /// Element i of the volume (x fastest, components interleaved) as a double.
  std::vector<double> values;

  RegionGridConfig gridConfig;
  /// Cut positions per axis: the grid is accumulated from the sub-boxes they
  /// make; none on every axis = RegionGrid::build.
  std::array<std::vector<int>, 3> cuts;
  /// 0 = serialFor, else threadParallelFor(threads).
  unsigned threads = 0;

  ActivityParams params;
  /// Per transfer of params: the table the renderer reads (the very same
  /// table in direct mode; a VTK-like sampled one in mapper mode).
  std::vector<OpacityTable> readTables;
  /// Mapper mode: params' tables are conservativeTable()s.
  bool mapperTables = false;
  /// Per transfer: the function's nodes and whether it clamps outside them.
  std::vector<std::vector<std::pair<double, double>>> functions;
  std::vector<bool> clamps;

  ClusteringConfig clustering;

  VolumeView view() const;
  double value(glm::ivec3 voxel, int component) const
  {
    return this->values[(static_cast<std::size_t>(voxel.z) * this->dims.y + voxel.y) *
        this->dims.x * this->components +
      static_cast<std::size_t>(voxel.x) * this->components + component];
  }
  /// One line per setting, for failure reports.
  std::string describe() const;
};

FuzzScene decodeScene(ByteSource& src);

/// decodeScene's parts in FuzzTransfer.cxx: the transfer function of one
/// component (its table range, nodes, clamping and the table the renderer
/// reads), and the blend mode with its settings.
void pickTransfer(ByteSource& src, FuzzScene& s, int component, bool mapperMode);
void pickBlend(ByteSource& src, FuzzScene& s);

/// Rays for the boxes of a scene (voxel index space).
std::vector<RayCase> decodeRays(
  ByteSource& src, const std::vector<VoxelBox>& boxes, glm::ivec3 dims);

std::string describe(const RayCase& r);

} // namespace bvhv::fuzz
