// SPDX-License-Identifier: BSD-3-Clause
// Activity rules: conservative against what the shader samples, and exact per
// blend mode: a CPU ray caster that takes only samples inside active regions
// produces the same result as one that takes every sample.
#include "Activity.h"
#include "RayTraversal.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <limits>

using namespace bvhv;
using test::lookupEndpointAligned;
using test::lookupTexelCentred;

namespace
{

struct Scene
{
  glm::ivec3 dims;
  std::vector<float> voxels;
  RegionGrid grid;
  OpacityTable table;
};

Scene makeScene(std::mt19937& rng, glm::ivec3 size)
{
  Scene s;
  std::uniform_int_distribution<int> d(9, 40);
  s.dims = glm::ivec3(d(rng), d(rng), d(rng));
  s.voxels = test::blobVolume(s.dims, rng);
  RegionGridConfig cfg;
  cfg.regionSize = size;
  s.grid = RegionGrid::build(test::floatView(s.voxels, s.dims), cfg);
  s.table = samplePiecewiseLinear(test::randomTransfer(0.0, 260.0, rng), 0.0, 260.0,
    std::uniform_int_distribution<int>(32, 1024)(rng));
  return s;
}

/// Is voxel-space point p inside the closed box of some active region?
bool inActiveRegion(const Scene& s, const ActivityMask& m, glm::dvec3 p)
{
  const glm::ivec3 S = s.grid.regionSize();
  const glm::ivec3 n = s.grid.regionCounts();
  glm::ivec3 r0, r1;
  for (int a = 0; a < 3; ++a)
  {
    const double q = p[a] / S[a];
    r1[a] = std::min(n[a] - 1, static_cast<int>(std::floor(q)));
    r0[a] = std::max(0, q == std::floor(q) ? r1[a] - 1 : r1[a]); // on a boundary: both sides
  }
  for (int z = r0.z; z <= r1.z; ++z)
    for (int y = r0.y; y <= r1.y; ++y)
      for (int x = r0.x; x <= r1.x; ++x)
        if (m.test(glm::ivec3(x, y, z)))
          return true;
  return false;
}

/// Does the closed segment [p, q] meet the closed box of an active region?
bool segmentMeetsActive(const Scene& s, const ActivityMask& m, glm::dvec3 p, glm::dvec3 q)
{
  const glm::ivec3 S = s.grid.regionSize();
  const glm::ivec3 n = s.grid.regionCounts();
  const glm::ivec3 r0 = glm::max(glm::ivec3(glm::floor(glm::min(p, q) / glm::dvec3(S))) - 1, 0);
  const glm::ivec3 r1 = glm::min(glm::ivec3(glm::floor(glm::max(p, q) / glm::dvec3(S))), n - 1);
  for (int z = r0.z; z <= r1.z; ++z)
    for (int y = r0.y; y <= r1.y; ++y)
      for (int x = r0.x; x <= r1.x; ++x)
      {
        if (!m.test(glm::ivec3(x, y, z)))
          continue;
        glm::ivec3 lo, hi;
        s.grid.regionBounds(glm::ivec3(x, y, z), lo, hi);
        double t0 = 0.0, t1 = 1.0;
        bool hit = true;
        for (int a = 0; a < 3 && hit; ++a)
        {
          const double d = q[a] - p[a];
          if (d == 0.0)
          {
            hit = p[a] >= lo[a] && p[a] <= hi[a];
            continue;
          }
          double ta = (lo[a] - p[a]) / d, tb = (hi[a] - p[a]) / d;
          t0 = std::max(t0, std::min(ta, tb));
          t1 = std::min(t1, std::max(ta, tb));
          hit = t0 <= t1;
        }
        if (hit)
          return true;
      }
  return false;
}

using Lookup = double (*)(const OpacityTable&, double);

/// What one ray accumulates under `mode`, from the samples it is given.
struct RayResult
{
  double r = 0, g = 0, b = 0, a = 0;
  std::vector<std::pair<int, double>> isoHits;
  bool operator==(const RayResult& o) const
  {
    return r == o.r && g == o.g && b == o.b && a == o.a && isoHits == o.isoHits;
  }
};

RayResult castRay(const Scene& s, const ActivityParams& params, Lookup lookup,
  const std::vector<glm::dvec3>& pos, const std::vector<bool>& take)
{
  RayResult out;
  const BlendMode mode = params.blend;
  bool first = true, haveExtreme = false;
  double extreme = 0.0, sum = 0.0;
  long count = 0;
  std::vector<double> iso = params.isoValues;
  std::sort(iso.begin(), iso.end());
  int index = 0;
  bool gap = true;
  for (std::size_t k = 0; k < pos.size(); ++k)
  {
    if (!take[k])
    {
      gap = true;
      continue;
    }
    const double v = test::trilinear(s.voxels, s.dims, pos[k]);
    const double op = lookup(s.table, v);
    switch (mode)
    {
      case BlendMode::Composite:
      {
        const double c = v / 255.0;
        out.r += (1 - out.a) * op * c;
        out.g += (1 - out.a) * op * (1 - c);
        out.a += (1 - out.a) * op;
        break;
      }
      case BlendMode::MaximumIntensity:
        extreme = (first || v > extreme) ? v : extreme;
        haveExtreme = true;
        break;
      case BlendMode::MinimumIntensity:
        extreme = (first || v < extreme) ? v : extreme;
        haveExtreme = true;
        break;
      case BlendMode::AverageIntensity:
        if (params.averageLo <= v && v <= params.averageHi)
        {
          sum += op * v;
          ++count;
        }
        break;
      case BlendMode::Additive:
        sum += op * v;
        break;
      case BlendMode::Isosurface:
      {
        // VTK's bracket tracking; a gap in the samples restarts it.
        auto bracket = [&](double x) {
          return static_cast<int>(std::lower_bound(iso.begin(), iso.end(), x) - iso.begin());
        };
        if (gap)
        {
          index = bracket(v);
        }
        else
        {
          if (index > 0 && v < iso[index - 1])
          {
            out.isoHits.emplace_back(static_cast<int>(k), iso[--index]);
          }
          if (index < static_cast<int>(iso.size()) && v > iso[index])
          {
            out.isoHits.emplace_back(static_cast<int>(k), iso[index++]);
          }
        }
        break;
      }
      case BlendMode::Slice:
        break;
    }
    first = false;
    gap = false;
  }
  if (mode == BlendMode::MaximumIntensity || mode == BlendMode::MinimumIntensity)
  {
    // The pixel shows lookup(extreme); nothing taken reads as zero opacity.
    out.a = haveExtreme ? lookup(s.table, extreme) : 0.0;
    out.r = out.a > 0 ? extreme : 0.0;
  }
  if (mode == BlendMode::AverageIntensity)
  {
    out.r = count ? sum / count : 0.0;
  }
  if (mode == BlendMode::Additive)
  {
    out.r = sum;
  }
  return out;
}

/// Casts random rays through the scene with every sample and with only the
/// samples ESS keeps; returns the number of rays that differ.
int compareRays(const Scene& s, const ActivityParams& params, const ActivityMask& mask,
  Lookup lookup, std::mt19937& rng, int rays, long& kept, long& total)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const glm::dvec3 hi = glm::dvec3(s.dims - glm::ivec3(1));
  // Steps up to 2.4 voxels: beyond one voxel the apron alone no longer
  // protects MIP and isosurfaces, so the rules themselves are tested.
  const double dt = 0.37 + 2.0 * u(rng);
  int differ = 0;
  // Isosurface needs the samples one step around each active interval too:
  // the shader pads its intervals by a step for that blend mode.
  const bool pad = params.blend == BlendMode::Isosurface;
  for (int r = 0; r < rays; ++r)
  {
    const glm::dvec3 a = glm::dvec3(u(rng), u(rng), u(rng)) * hi;
    glm::dvec3 dir = glm::dvec3(u(rng), u(rng), u(rng)) - 0.5;
    if (r % 7 == 0)
      dir = glm::dvec3(r % 3 == 0, r % 3 == 1, r % 3 == 2); // axis-parallel
    dir = glm::normalize(dir);
    std::vector<glm::dvec3> pos;
    for (double t = -2.0 * glm::length(hi); t < 2.0 * glm::length(hi); t += dt)
    {
      const glm::dvec3 p = a + t * dir;
      if (glm::all(glm::greaterThanEqual(p, glm::dvec3(0.0))) && glm::all(glm::lessThanEqual(p, hi)))
        pos.push_back(p);
    }
    std::vector<bool> all(pos.size(), true), take(pos.size(), false);
    for (std::size_t k = 0; k < pos.size(); ++k)
    {
      bool in = inActiveRegion(s, mask, pos[k]);
      if (pad && !in)
      {
        // Within one step of an active interval: a segment to a neighbour sample meets one.
        in = (k > 0 && segmentMeetsActive(s, mask, pos[k - 1], pos[k])) ||
          (k + 1 < pos.size() && segmentMeetsActive(s, mask, pos[k], pos[k + 1]));
      }
      take[k] = in;
      kept += in;
    }
    total += static_cast<long>(pos.size());
    differ += !(castRay(s, params, lookup, pos, all) == castRay(s, params, lookup, pos, take));
  }
  return differ;
}

ActivityParams paramsFor(BlendMode mode, const Scene& s, std::mt19937& rng)
{
  ActivityParams p;
  p.blend = mode;
  p.transfers.push_back({ 0, s.table });
  std::uniform_real_distribution<double> u(0.0, 260.0);
  const int isoCount = 1 + static_cast<int>(u(rng)) % 3;
  for (int i = 0; i < isoCount; ++i)
    p.isoValues.push_back(u(rng));
  // Half the time the averaged range takes in the (invisible) background,
  // whose samples count for the average even though their opacity is zero.
  p.averageLo = u(rng) < 130.0 ? 0.0 : u(rng);
  p.averageHi = p.averageLo + u(rng) * 0.5;
  return p;
}

} // namespace

TEST(Activity, ConservativeForEveryPositiveVoxel)
{
  std::mt19937 rng(99);
  long positive = 0, occupied = 0, active = 0;
  for (int trial = 0; trial < 40; ++trial)
  {
    const glm::ivec3 size = trial % 2 ? glm::ivec3(8) : glm::ivec3(4, 7, 3);
    Scene s = makeScene(rng, size);
    ActivityParams p;
    p.transfers.push_back({ 0, s.table });
    const ActivityMask m = computeActivity(s.grid, p);
    std::vector<bool> occ(s.grid.regionCount(), false);
    const int apron = s.grid.config().apron;
    for (int k = 0; k < s.dims.z; ++k)
      for (int j = 0; j < s.dims.y; ++j)
        for (int i = 0; i < s.dims.x; ++i)
        {
          const double v = s.voxels[(static_cast<std::size_t>(k) * s.dims.y + j) * s.dims.x + i];
          if (lookupTexelCentred(s.table, v) <= 0 && lookupEndpointAligned(s.table, v) <= 0)
            continue;
          ++positive;
          // Every region whose apron box holds this voxel must be active.
          for (int z = 0; z < s.grid.regionCounts().z; ++z)
            for (int y = 0; y < s.grid.regionCounts().y; ++y)
              for (int x = 0; x < s.grid.regionCounts().x; ++x)
              {
                glm::ivec3 lo, hi;
                s.grid.regionBounds(glm::ivec3(x, y, z), lo, hi);
                const glm::ivec3 v3(i, j, k);
                if (glm::all(glm::greaterThanEqual(v3, lo)) && glm::all(glm::lessThanEqual(v3, hi)))
                  occ[s.grid.index(glm::ivec3(x, y, z))] = true;
                if (glm::all(glm::greaterThanEqual(v3, lo - apron)) && glm::all(glm::lessThanEqual(v3, hi + apron)))
                {
                  ASSERT_TRUE(m.test(glm::ivec3(x, y, z))) << "voxel " << i << "," << j << "," << k;
                }
              }
        }
    occupied += std::count(occ.begin(), occ.end(), true);
    active += static_cast<long>(m.activeCount());
  }
  // Tightness: active regions per region that holds a positive voxel itself.
  std::printf("positive voxels %ld; regions holding one %ld; active %ld; ratio %.3f\n", positive,
    occupied, active, occupied ? double(active) / occupied : 0.0);
  EXPECT_GE(active, occupied);
}

TEST(Activity, EveryBlendModeIsExactOnRandomRays)
{
  const BlendMode modes[] = { BlendMode::Composite, BlendMode::MaximumIntensity,
    BlendMode::MinimumIntensity, BlendMode::AverageIntensity, BlendMode::Additive,
    BlendMode::Isosurface };
  for (BlendMode mode : modes)
  {
    std::mt19937 rng(2024 + static_cast<int>(mode));
    long kept = 0, total = 0;
    int differ = 0, rays = 0;
    for (int trial = 0; trial < 24; ++trial)
    {
      const glm::ivec3 size = trial % 3 == 0 ? glm::ivec3(8) : (trial % 3 == 1 ? glm::ivec3(3, 5, 4) : glm::ivec3(16, 2, 6));
      Scene s = makeScene(rng, size);
      if (mode == BlendMode::AverageIntensity)
      {
        // An invisible background (zero opacity below 20).
        auto pts = test::randomTransfer(20.0, 260.0, rng);
        pts.insert(pts.begin(), { 19.0, 0.0 });
        s.table = samplePiecewiseLinear(pts, 0.0, 260.0, static_cast<int>(s.table.values.size()));
      }
      if (mode == BlendMode::MinimumIntensity || mode == BlendMode::MaximumIntensity)
      {
        // Make the bright blob cores invisible: MinIP can then skip them, and
        // MIP must not (their maximum hides what lies behind with opacity 0).
        auto pts = test::randomTransfer(0.0, 120.0, rng);
        pts.emplace_back(121.0, 0.0);
        s.table = samplePiecewiseLinear(pts, 0.0, 260.0, static_cast<int>(s.table.values.size()));
      }
      const ActivityParams p = paramsFor(mode, s, rng);
      const ActivityMask m = computeActivity(s.grid, p);
      for (Lookup lookup : { &lookupTexelCentred, &lookupEndpointAligned })
      {
        differ += compareRays(s, p, m, lookup, rng, 60, kept, total);
        rays += 60;
      }
    }
    std::printf("%-10s rays %d differ %d, samples kept %.1f%%\n", blendModeName(mode), rays,
      differ, total ? 100.0 * kept / total : 0.0);
    EXPECT_EQ(differ, 0) << blendModeName(mode);
    EXPECT_LT(kept, total) << blendModeName(mode) << ": nothing was skipped, the test proves nothing";
  }
}

TEST(Activity, SliceKeepsEverythingAndNaNForces)
{
  std::mt19937 rng(5);
  Scene s = makeScene(rng, glm::ivec3(8));
  ActivityParams p;
  p.blend = BlendMode::Slice;
  EXPECT_EQ(computeActivity(s.grid, p).activeCount(), s.grid.regionCount());
  std::vector<float> v(16 * 16 * 16, 0.0f);
  v[0] = std::numeric_limits<float>::quiet_NaN();
  RegionGridConfig cfg;
  cfg.regionSize = glm::ivec3(8);
  const RegionGrid g = RegionGrid::build(test::floatView(v, glm::ivec3(16)), cfg);
  ActivityParams c;
  c.transfers.push_back({ 0, samplePiecewiseLinear({ { 0.0, 0.0 }, { 1.0, 0.0 } }, 0.0, 1.0, 16) });
  EXPECT_EQ(computeActivity(g, c).activeCount(), 1u);
}

TEST(Activity, IndependentComponentsAndBadParams)
{
  // Two components: component 1 alone is visible.
  const glm::ivec3 d(16, 8, 8);
  std::vector<float> v(static_cast<std::size_t>(d.x) * d.y * d.z * 2, 0.0f);
  for (std::size_t i = 0; i < v.size() / 2; ++i)
    v[2 * i + 1] = (i % d.x) < 4 ? 10.0f : 0.0f; // only region x=0 holds 10
  VolumeView view{ v.data(), ScalarType::Float32, d, 2, glm::ivec3(0) };
  RegionGridConfig cfg;
  cfg.regionSize = glm::ivec3(8);
  const RegionGrid g = RegionGrid::build(view, cfg);
  const OpacityTable ramp = samplePiecewiseLinear({ { 0.0, 0.0 }, { 5.0, 0.0 }, { 10.0, 1.0 } }, 0.0, 10.0, 256);
  ActivityParams p;
  p.transfers.push_back({ 0, ramp });
  EXPECT_EQ(computeActivity(g, p).activeCount(), 0u);
  p.transfers.push_back({ 1, ramp });
  const ActivityMask m = computeActivity(g, p);
  EXPECT_EQ(m.activeCount(), 1u);
  EXPECT_TRUE(m.test(glm::ivec3(0, 0, 0)));
  p.transfers.push_back({ 2, ramp });
  EXPECT_THROW(computeActivity(g, p), std::invalid_argument);
  ActivityParams none;
  EXPECT_THROW(computeActivity(g, none), std::invalid_argument);
}

// 8- and 16-bit data: build() keeps compact ranges and activity answers from
// two lookup tables. The bits must equal the float path's (a grid fed by
// accumulate() without compact()) for every blend mode, random TFs with zero
// gaps, table ranges narrower and wider than the data, and region sizes.
template <typename T>
void compactEqualsFloat(std::mt19937& rng, int maxValue)
{
  std::uniform_int_distribution<int> d(40, 72);
  const glm::ivec3 dims(d(rng), d(rng), d(rng));
  std::vector<T> voxels(static_cast<std::size_t>(dims.x) * dims.y * dims.z);
  const std::vector<float> blobs = test::blobVolume(dims, rng);
  for (std::size_t i = 0; i < voxels.size(); ++i)
  {
    voxels[i] = static_cast<T>(std::min<double>(maxValue, std::floor(blobs[i] / 260.0 * maxValue)));
  }
  VolumeView view;
  view.data = voxels.data();
  view.type = sizeof(T) == 1 ? ScalarType::UInt8 : ScalarType::UInt16;
  view.dims = dims;
  RegionGridConfig cfg;
  cfg.regionSize = glm::ivec3(std::uniform_int_distribution<int>(2, 5)(rng));
  const RegionGrid compact = RegionGrid::build(view, cfg);
  RegionGrid plain(dims, 1, cfg);
  plain.accumulate(view);
  ASSERT_FALSE(compact.compactRanges().empty());
  ASSERT_TRUE(plain.compactRanges().empty());
  EXPECT_EQ(sizeof(T) == 1, !compact.compactRanges().values8.empty());
  for (BlendMode blend : { BlendMode::Composite, BlendMode::Additive, BlendMode::MaximumIntensity,
         BlendMode::MinimumIntensity })
  {
    for (int t = 0; t < 6; ++t)
    {
      const double lo = t % 3 == 0 ? 0.0 : -0.2 * maxValue;
      const double hi = t % 2 == 0 ? maxValue : 1.3 * maxValue;
      ActivityParams params;
      params.blend = blend;
      params.transfers.push_back({ 0,
        samplePiecewiseLinear(test::randomTransfer(lo, hi, rng), lo, hi,
          std::uniform_int_distribution<int>(16, 2048)(rng)) });
      const ActivityMask a = computeActivity(compact, params);
      const ActivityMask b = computeActivity(plain, params);
      ASSERT_EQ(a.words(), b.words()) << blendModeName(blend) << " tf " << t;
    }
  }
}

TEST(Activity, CompactRangesGiveTheFloatPathsBits)
{
  std::mt19937 rng(41);
  for (int trial = 0; trial < 4; ++trial)
  {
    compactEqualsFloat<std::uint8_t>(rng, 255);
    compactEqualsFloat<std::uint16_t>(rng, trial % 2 ? 4095 : 1500);
  }
}

TEST(RegionGrid, CompactRangesOnlyWhenExact)
{
  const glm::ivec3 dims(20, 20, 20);
  std::vector<float> v(8000, 3.0f);
  v[17] = 1003.0f;
  const RegionGrid ints = RegionGrid::build(test::floatView(v, dims), RegionGridConfig{});
  ASSERT_FALSE(ints.compactRanges().empty()); // integer-valued floats qualify
  EXPECT_EQ(ints.compactRanges().base, 3.0);
  EXPECT_EQ(ints.compactRanges().span, 1001);
  v[7999] = 3.5f; // a range end that is not an integer
  EXPECT_TRUE(RegionGrid::build(test::floatView(v, dims), RegionGridConfig{}).compactRanges().empty());
  v[7999] = 3.0f;
  v[19] = 70000.0f; // span beyond 16 bits
  EXPECT_TRUE(RegionGrid::build(test::floatView(v, dims), RegionGridConfig{}).compactRanges().empty());
  // A NaN voxel leaves the ranges integer (it is not in them) and forces its
  // region active: the compact path must keep that.
  v[19] = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> big(64 * 64 * 64, 3.0f);
  big[5] = std::numeric_limits<float>::quiet_NaN();
  RegionGridConfig small;
  small.regionSize = glm::ivec3(2);
  const RegionGrid withNaN = RegionGrid::build(test::floatView(big, glm::ivec3(64)), small);
  ASSERT_FALSE(withNaN.compactRanges().empty());
  EXPECT_GT(withNaN.forcedActiveCount(), 0u);
  ActivityParams params;
  params.transfers.push_back({ 0, samplePiecewiseLinear({ { 0.0, 0.0 }, { 10.0, 0.0 } }, 0.0, 10.0, 64) });
  EXPECT_EQ(computeActivity(withNaN, params).activeCount(), withNaN.forcedActiveCount());
  EXPECT_TRUE(computeActivity(withNaN, params).test(glm::ivec3(2, 0, 0)));
}
