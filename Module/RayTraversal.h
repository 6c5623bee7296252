// SPDX-License-Identifier: BSD-3-Clause
/// @file RayTraversal.h
/// @brief CPU reference of the shader's BVH query, on the very array the GPU reads.
///
/// Rays live in voxel index space. The ray/box test is the slab test with one
/// stated rule for zero direction components: the ray is inside that slab
/// iff its origin coordinate lies in the closed [lo, hi]. Intervals are
/// clipped to [tmin, tmax] and count only when t_enter < t_exit (a ray that
/// only touches an edge or corner takes no sample there; the sample would lie
/// on an inactive neighbour's closed box and read zero opacity). A box with
/// lo > hi on some axis is empty.
///
/// `nextInterval` is the shader's query: the box entered first after t. The
/// shader calls it at ray start and whenever it leaves an interval.
#pragma once

#include "LinearBvh.h"

#include <glm/vec3.hpp>

#include <vector>

namespace bvhv
{

struct Ray
{
  glm::vec3 origin{ 0.0f };
  glm::vec3 direction{ 0.0f, 0.0f, 1.0f };
};

struct Interval
{
  float enter;
  float exit;
};

/// Slab test of `ray` against the closed box [lo, hi], clipped to [tmin, tmax].
/// Returns false when the clipped interval is empty (enter >= exit).
bool intersectBox(
  const Ray& ray, glm::vec3 lo, glm::vec3 hi, float tmin, float tmax, Interval& out);

struct TraversalCounters
{
  unsigned long long nodesVisited = 0;
  unsigned long long queries = 0;
};

/// Among leaves whose clipped interval over [t, tmax] is non-empty, the one
/// entered first; false when there is none. Binary or collapsed trees
/// (collapseForArrayWalk); the GLSL bvhNextInterval, a test fixture's, reads
/// binary trees only.
bool nextInterval(const LinearBvh& bvh, const Ray& ray, float t, float tmax, Interval& out,
  TraversalCounters* counters = nullptr);

/// The ray's active intervals over [tmin, tmax], front to back, by repeated
/// nextInterval queries; touching or overlapping intervals are merged, so
/// the result is sorted and disjoint.
std::vector<Interval> activeIntervals(const LinearBvh& bvh, const Ray& ray, float tmin,
  float tmax, TraversalCounters* counters = nullptr);

/// The first `k` leaves the ray enters over [t, tmax], sorted by enter (ties
/// in array order), by a stackless walk in array order over the skip
/// indices: what the ray caster collects once per ray. Returns true when
/// `k` leaves were found (more may follow, none entered before the last).
bool firstLeaves(const LinearBvh& bvh, const Ray& ray, float t, float tmax, int k,
  std::vector<Interval>& out, TraversalCounters* counters = nullptr);

/// Merges sorted intervals whose gap is at most `gap`, in place.
void mergeIntervals(std::vector<Interval>& intervals, float gap);

/// The same answer by testing every box: the brute-force reference.
std::vector<Interval> bruteForceIntervals(
  const std::vector<VoxelBox>& boxes, const Ray& ray, float tmin, float tmax);

} // namespace bvhv
