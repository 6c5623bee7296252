// SPDX-License-Identifier: BSD-3-Clause
/// @file TestRays.h
/// @brief The rays the BVH walk tests cast at a set of boxes (TestFirstLeaves
/// on the CPU walk, TestGlslBvhQuery on the shader's): ray `r` of a case,
/// r % 10 picks the kind (general, half of them aimed through the volume;
/// axis-parallel from a lattice point; diagonal; in a lattice plane; inside a
/// box; grazing a face; along an edge; across a face; on the grid's faces;
/// negative-heavy), (r / 10) % 6 the [tmin, tmax] (t = 0, -1e4, t > 0,
/// integer t, short tmax, tmax past the diagonal).
#pragma once

#include "Bvh.h"
#include "RayTraversal.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace bvhv::test
{

struct RayCase
{
  Ray ray;
  float tmin;
  float tmax;
};

inline RayCase makeRay(
  int r, std::mt19937& rng, glm::ivec3 dims, const std::vector<VoxelBox>& boxes)
{
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const glm::vec3 ext = glm::vec3(dims - 1);
  const float diag = std::max(1.0f, glm::length(ext));
  auto rnd3 = [&]() { return glm::vec3(u(rng), u(rng), u(rng)); };
  auto randomDir = [&]() {
    glm::vec3 d = rnd3() * 2.0f - 1.0f;
    return glm::length(d) > 1e-3f ? glm::normalize(d) : glm::vec3(0.0f, 0.0f, -1.0f);
  };
  auto sign = [&]() { return u(rng) < 0.5f ? -1.0f : 1.0f; };
  auto lattice = [&](float pad) { return glm::floor(rnd3() * (ext + 2.0f * pad + 1.0f) - pad); };
  auto pickBox = [&]() -> const VoxelBox& {
    return boxes[std::uniform_int_distribution<std::size_t>(0, boxes.size() - 1)(rng)];
  };
  auto boxCoord = [&](const VoxelBox& b, int a) {
    const float k = u(rng);
    if (k < 0.3f)
      return float(b.lo[a]);
    if (k < 0.6f)
      return float(b.hi[a]);
    if (k < 0.8f)
      return std::floor(glm::mix(float(b.lo[a]), float(b.hi[a]) + 1.0f, u(rng)));
    return glm::mix(float(b.lo[a]), float(b.hi[a]), u(rng));
  };
  RayCase rc{ Ray{}, 0.0f, 1e4f };
  Ray& ray = rc.ray;
  const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
  switch (r % 10)
  {
    case 0: // from anywhere around the volume, half of them aimed through it
      ray.origin = rnd3() * ext * 3.0f - ext;
      ray.direction = randomDir();
      if (u(rng) < 0.5f && glm::length(rnd3() * ext - ray.origin) > 1e-3f)
        ray.direction = glm::normalize(rnd3() * ext - ray.origin);
      break;
    case 1: // axis-parallel from a lattice point (on faces, edges, corners)
      ray.origin = lattice(3.0f);
      ray.direction = glm::vec3(0.0f);
      ray.direction[axis] = sign() * (u(rng) < 0.5f ? 1.0f : 2.5f);
      break;
    case 2: // diagonal through lattice corners
      ray.origin = lattice(2.0f);
      ray.direction = glm::normalize(glm::vec3(sign(), sign(), sign()));
      break;
    case 3: // one zero component, origin on a lattice plane
      ray.origin = lattice(2.0f);
      ray.direction = randomDir();
      ray.direction[axis] = 0.0f;
      break;
    case 4: // starting inside a box (or on its boundary)
    {
      const VoxelBox& b = pickBox();
      ray.origin = glm::mix(glm::vec3(b.lo), glm::vec3(b.hi), rnd3());
      ray.direction = randomDir();
      break;
    }
    case 5: // grazing: in a box's face plane, moving within that plane
    {
      const VoxelBox& b = pickBox();
      for (int a = 0; a < 3; ++a)
        ray.origin[a] = boxCoord(b, a);
      ray.origin[axis] = u(rng) < 0.5f ? float(b.lo[axis]) : float(b.hi[axis]);
      ray.direction = randomDir();
      ray.direction[axis] = 0.0f;
      ray.origin -= 10.0f * ray.direction;
      break;
    }
    case 6: // along a box edge (two coordinates on the box's planes)
    {
      const VoxelBox& b = pickBox();
      for (int a = 0; a < 3; ++a)
        ray.origin[a] = u(rng) < 0.5f ? float(b.lo[a]) : float(b.hi[a]);
      ray.origin[axis] = sign() < 0.0f ? float(b.lo[axis]) - 4.0f : float(b.hi[axis]) + 4.0f;
      ray.direction = glm::vec3(0.0f);
      ray.direction[axis] = ray.origin[axis] < float(b.lo[axis]) ? 1.0f : -1.0f;
      if (u(rng) < 0.3f)
        ray.direction = -ray.direction;
      break;
    }
    case 7: // origin exactly on a box face, moving across it
    {
      const VoxelBox& b = pickBox();
      for (int a = 0; a < 3; ++a)
        ray.origin[a] = boxCoord(b, a);
      ray.origin[axis] = u(rng) < 0.5f ? float(b.lo[axis]) : float(b.hi[axis]);
      ray.direction = u(rng) < 0.5f ? glm::vec3(0.0f) : randomDir();
      ray.direction[axis] = sign();
      break;
    }
    case 8: // on the grid's outer faces, axis-parallel or within the face
      ray.origin = lattice(0.0f);
      ray.origin[axis] = u(rng) < 0.5f ? 0.0f : ext[axis];
      ray.direction = randomDir();
      if (u(rng) < 0.5f)
        ray.direction[axis] = 0.0f;
      else
        ray.direction[(axis + 1) % 3] = 0.0f;
      break;
    default: // inside the volume, negative-heavy direction
      ray.origin = rnd3() * ext;
      ray.direction = -glm::abs(randomDir());
      ray.direction[axis] = -ray.direction[axis];
      break;
  }
  if (ray.direction == glm::vec3(0.0f))
    ray.direction = glm::vec3(0.0f, 0.0f, 1.0f);
  switch ((r / 10) % 6)
  {
    case 0: rc.tmin = 0.0f; break;
    case 1: rc.tmin = -1e4f; break;
    case 2: rc.tmin = u(rng) * diag; break;
    case 3: rc.tmin = std::floor(u(rng) * diag); break;
    case 4: rc.tmin = 0.0f; rc.tmax = u(rng) * diag; break;
    default: rc.tmin = 0.5f * u(rng); rc.tmax = 2.0f * diag; break;
  }
  return rc;
}

/// A ray and its start t, for failure reports.
inline std::string describe(const RayCase& rc, float t)
{
  char s[256];
  std::snprintf(s, sizeof(s), "o=(%.9g, %.9g, %.9g) d=(%.9g, %.9g, %.9g) t=%.9g tmax=%.9g",
    rc.ray.origin.x, rc.ray.origin.y, rc.ray.origin.z, rc.ray.direction.x, rc.ray.direction.y,
    rc.ray.direction.z, t, rc.tmax);
  return s;
}

/// Intervals as " [enter, exit]..." for failure reports.
inline std::string show(const std::vector<Interval>& v)
{
  std::ostringstream s;
  s.precision(9);
  for (const Interval& iv : v)
    s << " [" << iv.enter << ", " << iv.exit << "]";
  return s.str();
}

} // namespace bvhv::test
