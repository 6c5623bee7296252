// SPDX-License-Identifier: BSD-3-Clause
/// @file FuzzInvariants.h
/// @brief The invariants one fuzz case checks, each by code independent of
/// the function under test (brute force over voxels, regions, boxes).
///
/// - grid: every region's stored range is the tightest float range holding
///   every non-NaN voxel of its apron box; NaN flags exactly where the policy
///   says; accumulating sub-boxes equals build(); threads equal serial;
/// - activity: conservative against what the renderer reads (both entry
///   centre conventions, linear filtering reads both neighbours), judged on
///   the true value interval of each region's apron box, which bounds every
///   trilinear sample in the region; per voxel as TestActivity.cxx does it;
///   and tight up to the documented widening;
/// - clustering: boxes inside the grid, non-empty, disjoint, covering every
///   active region, exact (or within maxEmptyFraction per box), SAT boxes
///   are cubes no larger than largestCube, activeRegions counts right;
/// - BVH: validateBvh, plus an independent walk: node bounds are the union
///   of the children's, leaves are the boxes (each once), depth; the GPU
///   layout's links and skip indices;
/// - traversal: activeIntervals == bruteForceIntervals exactly, sorted,
///   disjoint, inside [tmin, tmax]; firstLeaves' enters are the k smallest
///   box enters and each list entry is a box's interval; merged first leaves
///   equal the brute force; interval midpoints lie in a box and gap midpoints
///   in none (geometry, with a tolerance);
/// - the cost model's loop replay (SkipCost.h) samples the integer steps
///   inside the merged box intervals;
/// - EmptySpaceSkipper gives the same bits, boxes and nodes and does not
///   re-cluster for the same TF.
/// A failed check throws Failure (FUZZ_CHECK).
#pragma once

#include "FuzzScene.h"

#include "LinearBvh.h"

#include <sstream>
#include <stdexcept>
#include <string>

namespace bvhv::fuzz
{

struct Failure : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

#define FUZZ_CHECK(cond, what)                                                                     \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      std::ostringstream fuzzMessage_;                                                             \
      fuzzMessage_.precision(9);                                                                   \
      fuzzMessage_ << __FILE__ << ":" << __LINE__ << ": CHECK(" #cond ") failed: " << what;        \
      throw ::bvhv::fuzz::Failure(fuzzMessage_.str());                                             \
    }                                                                                              \
  } while (0)

struct CaseStats
{
  std::size_t regions = 0;
  std::size_t active = 0;
  std::size_t boxes = 0;
  std::size_t rays = 0;
};

/// Brute force over each region's apron box (clamped to the volume), from
/// the voxels themselves: per region and component the non-NaN value
/// interval (lo > hi when there is none), per region whether it read a NaN.
struct Truth
{
  glm::ivec3 counts{ 0 };
  std::vector<double> lo, hi; ///< [region * components + component]
  std::vector<char> nan;      ///< [region]
  /// Closed voxel box of region r's apron (axis a).
  static void apronBox(const FuzzScene& s, glm::ivec3 r, glm::ivec3& lo, glm::ivec3& hi);
};
Truth computeTruth(const FuzzScene& s);

/// Decodes one case from the bytes and checks every invariant above.
/// Throws Failure (or whatever the core throws) when one does not hold.
CaseStats runCase(const std::uint8_t* data, std::size_t size);

void checkGrid(const FuzzScene& s, const Truth& truth, const RegionGrid& grid);
void checkActivity(
  const FuzzScene& s, const Truth& truth, const RegionGrid& grid, const ActivityMask& mask);
void checkClusters(const FuzzScene& s, const ActivityMask& mask, const std::vector<RegionBox>& boxes);
void checkBvh(const Bvh& bvh, const LinearBvh& lin, const std::vector<VoxelBox>& boxes);
void checkRay(const LinearBvh& lin, const std::vector<VoxelBox>& boxes, const RayCase& r);
/// The cost model's ray end marched over the boxes only equals the full
/// march (composite, one component: where rayEnd applies).
void checkRayEnd(const FuzzScene& s, const LinearBvh& lin, const RayCase& r);

} // namespace bvhv::fuzz
