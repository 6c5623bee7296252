// SPDX-License-Identifier: BSD-3-Clause
// The GlslBvhQuery fixture's BVH cases, rays and brute-force leaves.
#include "GlslBvhQueryFixture.h"

#include "Clustering.h"
#include "EmptySpaceSkipper.h"
#include "TestHelpers.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bvhv::glsl
{

std::unique_ptr<GlslRunner> GlslBvhQuery::Runner;
std::vector<BvhCase> GlslBvhQuery::Cases;

namespace
{

/// Disjoint region boxes of a random mask, through the real clustering
/// (as Testing/Core/TestBvh.cxx builds them).
BvhCase randomMaskCase(const std::string& name, std::mt19937& rng, glm::ivec3 regions,
  glm::ivec3 size, glm::ivec3 dims, double density, const ClusteringConfig& clustering,
  int texWidth)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ActivityMask m(regions);
  for (std::size_t i = 0; i < m.size(); ++i)
    m.set(i, u(rng) < density);
  BvhCase c;
  c.name = name;
  c.dims = dims;
  for (const RegionBox& b : clusterRegions(m, clustering))
    c.boxes.push_back(voxelBounds(b, size, dims));
  c.bvh = linearize(buildBvh(c.boxes));
  c.texWidth = texWidth;
  return c;
}

/// A blob volume through the whole pipeline (region grid, activity under a
/// random transfer function with zero gaps, clustering, BVH).
BvhCase blobCase(const std::string& name, std::mt19937& rng, glm::ivec3 dims,
  glm::ivec3 regionSize, const ClusteringConfig& clustering, int texWidth)
{
  const std::vector<float> v = test::blobVolume(dims, rng, 8);
  RegionGridConfig cfg;
  cfg.regionSize = regionSize;
  EmptySpaceSkipper ess;
  ess.setRegionGrid(RegionGrid::build(test::floatView(v, dims), cfg));
  BvhCase c;
  c.name = name;
  c.dims = dims;
  for (int attempt = 0; attempt < 20; ++attempt)
  {
    ActivityParams p;
    p.transfers.push_back(
      { 0, samplePiecewiseLinear(test::randomTransfer(0.0, 260.0, rng), 0.0, 260.0, 1024) });
    ess.update(p, clustering);
    // want a mix: neither (almost) nothing nor everything active
    const std::size_t n = ess.regionGrid().regionCount();
    if (ess.activeRegions() > n / 10 && ess.activeRegions() < n * 8 / 10)
      break;
  }
  c.boxes = ess.voxelBoxes();
  c.bvh = ess.bvh();
  c.texWidth = texWidth;
  return c;
}

/// The shader's BVH_OUTSIDE: where boundary faces of widened nodes move.
constexpr float kBvhOutside = 1.0e6f;

} // namespace

std::vector<BvhCase> makeCases()
{
  std::mt19937 rng(4242);
  ClusteringConfig greedy;
  ClusteringConfig greedyLoose;
  greedyLoose.maxEmptyFraction = 0.3;
  ClusteringConfig sat;
  sat.method = ClusteringMethod::SatCubes;
  std::vector<BvhCase> cases;
  cases.push_back(randomMaskCase("mask 10x12x9 of 3x5x7", rng, { 10, 12, 9 }, { 3, 5, 7 },
    glm::ivec3(10, 12, 9) * glm::ivec3(3, 5, 7), 0.3, greedy, 1024));
  cases.push_back(randomMaskCase("mask 16^3 of 8^3 ragged, SAT cubes", rng, { 16, 16, 16 },
    glm::ivec3(8), glm::ivec3(16 * 8 - 2), 0.5, sat, 37)); // odd width: nodes straddle rows
  cases.push_back(randomMaskCase("mask 30x7x20 of 4x16x2, 30% empty", rng, { 30, 7, 20 },
    { 4, 16, 2 }, glm::ivec3(30 * 4, 7 * 16, 20 * 2 - 1), 0.15, greedyLoose, 2));
  cases.push_back(randomMaskCase("mask 24x24x24 of 1^3", rng, { 24, 24, 24 }, glm::ivec3(1),
    glm::ivec3(25), 0.2, greedy, 4096));
  {
    BvhCase one;
    one.name = "single box";
    one.dims = glm::ivec3(40, 30, 20);
    one.boxes = { VoxelBox{ glm::ivec3(8, 0, 5), glm::ivec3(24, 29, 12) } };
    one.bvh = linearize(buildBvh(one.boxes));
    cases.push_back(one);
  }
  cases.push_back(blobCase("blobs 64x48x40, regions 8", rng, { 64, 48, 40 }, glm::ivec3(8), greedy, 1024));
  cases.push_back(blobCase("blobs 97x80x71, regions 16x8x4, SAT", rng, { 97, 80, 71 },
    { 16, 8, 4 }, sat, 1000));
  return cases;
}

RayCase makeRay(int r, std::mt19937& rng, const BvhCase& c)
{
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const glm::vec3 ext = glm::vec3(c.dims - 1);
  const float diag = glm::length(ext);
  auto rnd3 = [&]() { return glm::vec3(u(rng), u(rng), u(rng)); };
  auto randomDir = [&]() {
    glm::vec3 d = rnd3() * 2.0f - 1.0f;
    return glm::length(d) > 1e-3f ? glm::normalize(d) : glm::vec3(0.0f, 0.0f, -1.0f);
  };
  auto sign = [&]() { return u(rng) < 0.5f ? -1.0f : 1.0f; };
  auto lattice = [&](float pad) {
    return glm::floor(rnd3() * (ext + 2.0f * pad + 1.0f) - pad);
  };
  auto pickBox = [&]() -> const VoxelBox& {
    return c.boxes[std::uniform_int_distribution<std::size_t>(0, c.boxes.size() - 1)(rng)];
  };
  auto boxCoord = [&](const VoxelBox& b, int a) {
    // on the box's lo or hi plane, or strictly inside, or an integer inside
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
    case 0: // general ray from anywhere around the volume
      ray.origin = rnd3() * ext * 3.0f - ext;
      ray.direction = randomDir();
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
      ray.origin -= 10.0f * ray.direction; // start a little outside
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
        ray.direction = -ray.direction; // moving away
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
    case 2: rc.tmin = u(rng) * diag; break; // t > 0 start
    case 3: rc.tmin = std::floor(u(rng) * diag); break; // integer t: often on a face
    case 4: rc.tmin = 0.0f; rc.tmax = u(rng) * diag; break; // short tmax
    default: rc.tmin = 0.5f * u(rng); rc.tmax = 2.0f * diag; break;
  }
  return rc;
}

float tolerance(float v)
{
  return 1e-4f * std::max(1.0f, std::fabs(v));
}

std::string describe(const RayCase& rc, float t)
{
  char s[256];
  std::snprintf(s, sizeof(s), "o=(%.9g, %.9g, %.9g) d=(%.9g, %.9g, %.9g) t=%.9g tmax=%.9g",
    rc.ray.origin.x, rc.ray.origin.y, rc.ray.origin.z, rc.ray.direction.x, rc.ray.direction.y,
    rc.ray.direction.z, t, rc.tmax);
  return s;
}

std::string showIntervals(const std::vector<Interval>& v)
{
  std::ostringstream s;
  s.precision(9);
  for (const Interval& iv : v)
    s << " [" << iv.enter << ", " << iv.exit << "]";
  return s.str();
}

std::vector<Leaf> leaves(const LinearBvh& bvh, glm::vec3 gridMax, float margin)
{
  std::vector<Leaf> out;
  for (const GpuBvhNode& n : bvh.nodes)
  {
    if (n.link != kLeafLink)
      continue;
    Leaf l;
    for (int a = 0; a < 3; ++a)
    {
      // the shader's widening, in float: faces on the grid's boundary move
      // out to +-BVH_OUTSIDE, the others by the margin (no grid below 1e30:
      // no boundary faces)
      l.lo[a] = n.lo[a] == 0u && gridMax[a] < 1e30f ? -kBvhOutside : float(n.lo[a]) - margin;
      l.hi[a] = float(n.hi[a]) >= gridMax[a] ? kBvhOutside : float(n.hi[a]) + margin;
    }
    out.push_back(l);
  }
  return out;
}

bool leafExplains(
  const std::vector<Leaf>& ls, const RayCase& rc, float t, float enter, float exit)
{
  for (const Leaf& l : ls)
  {
    Interval iv;
    if (intersectBox(rc.ray, l.lo, l.hi, t, rc.tmax, iv) &&
      std::fabs(iv.enter - enter) <= tolerance(enter) && std::fabs(iv.exit - exit) <= tolerance(exit))
      return true;
  }
  return false;
}

} // namespace bvhv::glsl
