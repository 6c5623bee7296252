// SPDX-License-Identifier: BSD-3-Clause
/// @file RegionGrid.h
/// @brief Per-volume work: the min/max of every region of a volume.
///
/// Geometry (voxel index space: voxel i's centre is at coordinate i, the
/// volume spans [0, dims-1] on each axis):
/// - region r along an axis covers [r*S, min((r+1)*S, dims-1)], S = regionSize;
///   there are max(1, ceil((dims-1)/S)) regions per axis, so neighbouring
///   regions share their boundary plane;
/// - its range is the min/max over voxels [r*S - apron, (r+1)*S + apron]
///   (clamped to the volume). With apron 1 this bounds every trilinear sample
///   taken anywhere in the closed region box, including samples that GPU
///   filtering rounds into the next voxel; gradients (central differences one
///   voxel away) need apron 2.
///
/// Non-finite scalars: +-Inf are ordinary values (the opacity lookup clamps
/// them to the table's edge entries). NaN has no defined opacity on the GPU,
/// so by default a region that reads a NaN voxel is flagged and treated as
/// active whatever the transfer function (`NonFinitePolicy::MarkActive`);
/// `NonFinitePolicy::Ignore` leaves NaN voxels out of the range instead.
///
/// Ranges are stored as float, rounded outward for types a float cannot hold
/// exactly (32-bit ints, double), so they stay conservative. When every range
/// of a 1-component grid is integer-valued and spans at most 65536 values
/// (8- and 16-bit data), build() also keeps them as 8- or 16-bit offsets
/// from the smallest value (`CompactRanges`): per-TF activity then reads 2 or
/// 4 bytes per region instead of 8 and looks its answer up in tables.
#pragma once

#include "Parallel.h"
#include "VolumeView.h"

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bvhv
{

enum class NonFinitePolicy
{
  MarkActive, ///< a region reading a NaN voxel is always active (lossless)
  Ignore      ///< NaN voxels do not take part in ranges
};

struct RegionGridConfig
{
  /// Voxels per region edge on x, y, z; each >= 1 (8..128 in practice).
  glm::ivec3 regionSize{ 16 };
  /// Neighbour voxels each region's range includes: 1 for trilinear
  /// sampling, 2 when gradients are read (shading, gradient opacity).
  int apron = 1;
  NonFinitePolicy nanPolicy = NonFinitePolicy::MarkActive;
};

/// Closed scalar interval; empty when lo > hi (a region of NaN only).
struct ValueRange
{
  float lo;
  float hi;
  bool empty() const { return !(lo <= hi); }
};

/// The ranges of a 1-component grid as offsets from `base`: lo, hi of region
/// i are base + values[2i], base + values[2i+1], exactly. One of the two
/// vectors is filled (8-bit when the span fits in 256 values).
struct CompactRanges
{
  double base = 0.0;
  int span = 0; ///< largest offset + 1
  std::vector<std::uint8_t> values8;
  std::vector<std::uint16_t> values16;
  bool empty() const { return this->values8.empty() && this->values16.empty(); }
};

class RegionGrid
{
public:
  RegionGrid() = default;

  /// Allocates the grid for a whole volume with every range empty; feed it
  /// voxels with accumulate().
  RegionGrid(glm::ivec3 volumeDims, int components, const RegionGridConfig& config);

  /// Builds the grid of a whole volume in one call (and its compact ranges
  /// where they exist).
  static RegionGrid build(const VolumeView& volume, const RegionGridConfig& config,
    const ParallelFor& parallel = threadParallelFor());

  /// The grid of regions `factor` times larger on each axis (same volume,
  /// apron and NaN policy), from this grid's ranges in O(regions): coarse
  /// region R's apron box is exactly the union of the apron boxes of the fine
  /// regions R*factor .. R*factor + factor - 1, so the result equals build()
  /// at that size (its compact ranges included).
  RegionGrid coarsened(int factor, const ParallelFor& parallel = threadParallelFor()) const;

  /// Widens the ranges of every region whose apron box meets `part` by the
  /// voxels of `part` (a sub-box of the volume, placed by `part.offset`).
  /// Feeding disjoint parts that tile the volume gives the same grid as
  /// build(); the parts may come in any order. Drops the compact ranges:
  /// call compact() after the last part.
  void accumulate(const VolumeView& part, const ParallelFor& parallel = threadParallelFor());

  glm::ivec3 volumeDims() const { return this->VolumeDims; }
  glm::ivec3 regionSize() const { return this->Config.regionSize; }
  const RegionGridConfig& config() const { return this->Config; }
  /// Regions along x, y, z.
  glm::ivec3 regionCounts() const { return this->Counts; }
  std::size_t regionCount() const
  {
    return static_cast<std::size_t>(this->Counts.x) * this->Counts.y * this->Counts.z;
  }
  int components() const { return this->Components; }

  /// Linear index of region r (x fastest).
  std::size_t index(glm::ivec3 r) const
  {
    return (static_cast<std::size_t>(r.z) * this->Counts.y + r.y) * this->Counts.x + r.x;
  }

  ValueRange range(std::size_t region, int component) const
  {
    const float* p = &this->Ranges[(region * this->Components + component) * 2];
    return { p[0], p[1] };
  }
  /// Interleaved lo, hi per region and component: [region][component][2].
  const std::vector<float>& ranges() const { return this->Ranges; }

  /// Derives the compact ranges from the float ranges when they are exact
  /// (see CompactRanges); otherwise leaves them empty.
  void compact(const ParallelFor& parallel = threadParallelFor());
  /// The compact ranges, empty when the grid has none.
  const CompactRanges& compactRanges() const { return this->Compact; }

  /// True when the region read a NaN voxel under NonFinitePolicy::MarkActive.
  bool forcedActive(std::size_t region) const { return this->Forced[region] != 0; }
  std::size_t forcedActiveCount() const { return this->ForcedCount; }

  /// Closed voxel-index box the region covers: [lo, hi] per axis.
  void regionBounds(glm::ivec3 r, glm::ivec3& lo, glm::ivec3& hi) const;

  /// Bytes held by the grid.
  std::size_t memoryBytes() const;

private:
  glm::ivec3 VolumeDims{ 0 };
  glm::ivec3 Counts{ 0 };
  int Components = 1;
  RegionGridConfig Config;
  std::vector<float> Ranges;
  std::vector<std::uint8_t> Forced;
  std::size_t ForcedCount = 0;
  CompactRanges Compact;
};

/// Regions along one axis of `dims` voxels with regions of `size` voxels.
int regionsAlongAxis(int dims, int size);

/// Regions of edge `size` covering a volume of `dims` voxels.
std::size_t regionCount(glm::ivec3 dims, int size);

/// The automatic region size keeps the grid at or below this many regions
/// (2^18: per-TF work stays under a few ms on two CPU cores at any volume size).
constexpr std::size_t kAutoRegionLimit = std::size_t(1) << 18;
/// The largest region edge the automatic choice takes.
constexpr int kAutoRegionMaxSize = 128;
/// The smallest of 8, 16, ..., kAutoRegionMaxSize whose grid has at most
/// kAutoRegionLimit regions (kAutoRegionMaxSize when none has).
int automaticRegionSize(glm::ivec3 dims);

/// Tight boxes test activity per half-edge region; past this many half-edge
/// regions (2^21) the grid's host memory and per-TF pass outweigh the gain.
constexpr std::size_t kTightRegionLimit = std::size_t(1) << 21;
/// Whether tight boxes apply to regions of edge `size`: even, at least 4,
/// and at most kTightRegionLimit half-edge regions.
bool tightBoxesApply(glm::ivec3 dims, int size);

} // namespace bvhv
