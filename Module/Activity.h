// SPDX-License-Identifier: BSD-3-Clause
/// @file Activity.h
/// @brief Per-TF work, step 1: which regions can contribute, per blend mode.
///
/// The rules, each exact for the stock VTK shader (skipping an inactive
/// region never changes a pixel) and tight up to the table widening of
/// OpacityTable.h:
/// - Composite: some scalar in the region's range reads a positive opacity.
/// - Additive: as Composite (VTK adds opacity * scalar, zero where opacity is 0).
/// - Isosurface: an isovalue lies in the region's range (the field is
///   continuous, so a crossing between two samples lies in a region whose
///   range holds the isovalue).
/// - MaximumIntensity: region max >= the lowest scalar with positive opacity
///   (a skipped region's values can only win the maximum with zero opacity).
/// - MinimumIntensity: region min <= the highest scalar with positive opacity.
/// - AverageIntensity: the range meets the averaged scalar range (VTK counts
///   every sample in that range, opacity or not).
/// - Slice: no skipping; every region is active.
/// A region that read NaN (RegionGrid::forcedActive) is always active. With
/// several transfers (independent components) a region is active when any
/// component's rule holds.
#pragma once

#include "ActivityMask.h"
#include "OpacityTable.h"
#include "Parallel.h"
#include "RegionGrid.h"

#include <limits>
#include <vector>

namespace bvhv
{

enum class BlendMode
{
  Composite,
  MaximumIntensity,
  MinimumIntensity,
  AverageIntensity,
  Additive,
  Isosurface,
  Slice
};

const char* blendModeName(BlendMode mode);

/// The opacity lookup of one scalar component.
struct ComponentTransfer
{
  int component = 0;
  OpacityTable opacity;
};

struct ActivityParams
{
  BlendMode blend = BlendMode::Composite;
  /// Components that carry opacity, each with its table (one for
  /// single-component data; one per component when independent).
  std::vector<ComponentTransfer> transfers;
  /// Isosurface: the contour values (data units) and their component.
  std::vector<double> isoValues;
  int isoComponent = 0;
  /// AverageIntensity: samples in [lo, hi] are averaged.
  double averageLo = -std::numeric_limits<double>::infinity();
  double averageHi = std::numeric_limits<double>::infinity();
};

/// Evaluates the blend mode's rule for every region of `grid`.
/// Throws std::invalid_argument when the params do not fit the grid
/// (no transfer, component out of range).
ActivityMask computeActivity(
  const RegionGrid& grid, const ActivityParams& params, const ParallelFor& parallel = threadParallelFor());

} // namespace bvhv
