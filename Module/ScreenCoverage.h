// SPDX-License-Identifier: BSD-3-Clause
/// @file ScreenCoverage.h
/// @brief Which screen cells a ray can meet a BVH leaf from (issue 7).
///
/// Of the rays that enter the volume's box, most enter no leaf at all (60-75%
/// of the drawn pixels on the benchmark's sparse volumes at 1024^2), and
/// their walk is 15-39% of the frame's node visits, 14-35% in whole 8x4-pixel
/// tiles (bvhv_egl_bench's counts, gpu-opt-notes-2026-12-22.md, "Twenty-seventh
/// session"). The shader can leave those walks out if it knows beforehand
/// that no leaf lies under its pixel: this grid of cells over the viewport
/// marks every cell that the screen rectangle of some leaf's box (its eight
/// corners projected, widened by a margin in pixels) overlaps.
///
/// Conservative by construction: a ray through a pixel centre that meets a
/// box in front of the eye meets it at a point whose projection is that
/// centre, and every point of a box projects inside the rectangle of its
/// corners when all of them lie in front of the eye (w > 0); a box with a
/// corner at or behind the eye plane marks every cell.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace bvhv
{

struct ScreenCoverageConfig
{
  /// Viewport size in pixels and cell size in pixels.
  int width = 0;
  int height = 0;
  int cellWidth = 4;
  int cellHeight = 4;
  /// Pixels added on each side of every rectangle (rounding of the
  /// projection against the shader's ray set-up).
  double marginPixels = 1.5;
};

struct ScreenCoverage
{
  int cellsX = 0;
  int cellsY = 0;
  /// cellsX * cellsY bytes, row by row from the viewport's bottom: 255 where
  /// a leaf may lie under the cell, 0 where none can.
  std::vector<std::uint8_t> cells;
  /// Fraction of the cells marked.
  double covered = 0.0;
};

/// The cells of `config`'s viewport that the boxes (closed, in a space that
/// `toClip` maps to clip coordinates, column vectors: clip = toClip * (p, 1))
/// can be seen in. No box: every cell 0.
ScreenCoverage screenCoverage(const std::vector<glm::dvec3>& boxLo,
  const std::vector<glm::dvec3>& boxHi, const glm::dmat4& toClip, const ScreenCoverageConfig& config);

} // namespace bvhv
