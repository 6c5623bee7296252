// SPDX-License-Identifier: BSD-3-Clause
// RegionGrid against brute force: every scalar type, 1..4 components,
// cubic and non-cubic regions, slab-wise accumulation, NaN and Inf.
#include "RegionGrid.h"
#include "ScalarConvert.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <limits>

using namespace bvhv;

namespace
{

template <typename T>
std::vector<T> randomData(std::size_t n, std::mt19937& rng)
{
  std::vector<T> v(n);
  if constexpr (std::is_floating_point_v<T>)
  {
    std::uniform_real_distribution<double> u(-1e6, 1e6);
    for (auto& x : v)
      x = static_cast<T>(u(rng));
  }
  else
  {
    std::uniform_int_distribution<long long> u(std::numeric_limits<T>::lowest(), std::numeric_limits<T>::max());
    for (auto& x : v)
      x = static_cast<T>(u(rng));
  }
  return v;
}

/// Exact min/max over a region's apron box, in double.
template <typename T>
void bruteRange(const std::vector<T>& v, glm::ivec3 d, int comps, const RegionGrid& g, glm::ivec3 r,
  int c, double& lo, double& hi)
{
  glm::ivec3 blo, bhi;
  g.regionBounds(r, blo, bhi);
  const int a = g.config().apron;
  blo = glm::max(blo - glm::ivec3(a), glm::ivec3(0));
  bhi = glm::min(bhi + glm::ivec3(a), d - glm::ivec3(1));
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (int k = blo.z; k <= bhi.z; ++k)
    for (int j = blo.y; j <= bhi.y; ++j)
      for (int i = blo.x; i <= bhi.x; ++i)
      {
        const double x = double(v[((static_cast<std::size_t>(k) * d.y + j) * d.x + i) * comps + c]);
        if (x == x)
        {
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
      }
}

template <typename T>
void checkType(ScalarType type)
{
  std::mt19937 rng(42 + static_cast<int>(type));
  const glm::ivec3 dims(23, 17, 11);
  for (int comps = 1; comps <= 4; ++comps)
  {
    const std::vector<T> data = randomData<T>(static_cast<std::size_t>(dims.x) * dims.y * dims.z * comps, rng);
    VolumeView view;
    view.data = data.data();
    view.type = type;
    view.dims = dims;
    view.components = comps;
    for (glm::ivec3 size : { glm::ivec3(8), glm::ivec3(4, 5, 3), glm::ivec3(1), glm::ivec3(32, 2, 7) })
    {
      for (int apron : { 0, 1, 2 })
      {
        RegionGridConfig cfg;
        cfg.regionSize = size;
        cfg.apron = apron;
        const RegionGrid g = RegionGrid::build(view, cfg);
        ASSERT_EQ(g.regionCounts(), glm::ivec3(regionsAlongAxis(dims.x, size.x),
                                      regionsAlongAxis(dims.y, size.y), regionsAlongAxis(dims.z, size.z)));
        for (int z = 0; z < g.regionCounts().z; ++z)
          for (int y = 0; y < g.regionCounts().y; ++y)
            for (int x = 0; x < g.regionCounts().x; ++x)
              for (int c = 0; c < comps; ++c)
              {
                double lo, hi;
                bruteRange(data, dims, comps, g, glm::ivec3(x, y, z), c, lo, hi);
                const ValueRange r = g.range(g.index(glm::ivec3(x, y, z)), c);
                // Conservative and as tight as float allows.
                ASSERT_EQ(r.lo, floatDown(lo)) << scalarTypeName(type) << " comps " << comps;
                ASSERT_EQ(r.hi, floatUp(hi)) << scalarTypeName(type) << " comps " << comps;
                ASSERT_LE(double(r.lo), lo);
                ASSERT_GE(double(r.hi), hi);
              }
      }
    }
  }
}

} // namespace

TEST(RegionGrid, AllScalarTypesMatchBruteForce)
{
  checkType<std::int8_t>(ScalarType::Int8);
  checkType<std::uint8_t>(ScalarType::UInt8);
  checkType<std::int16_t>(ScalarType::Int16);
  checkType<std::uint16_t>(ScalarType::UInt16);
  checkType<std::int32_t>(ScalarType::Int32);
  checkType<std::uint32_t>(ScalarType::UInt32);
  checkType<float>(ScalarType::Float32);
  checkType<double>(ScalarType::Float64);
}

TEST(RegionGrid, Int32RoundsOutward)
{
  // 2^24 + 1 has no float; the stored range must still contain it.
  std::vector<std::int32_t> v(8, (1 << 24) + 1);
  VolumeView view{ v.data(), ScalarType::Int32, glm::ivec3(2), 1, glm::ivec3(0) };
  const RegionGrid g = RegionGrid::build(view, RegionGridConfig{});
  EXPECT_LT(g.range(0, 0).lo, float((1 << 24) + 2));
  EXPECT_LE(double(g.range(0, 0).lo), double((1 << 24) + 1));
  EXPECT_GE(double(g.range(0, 0).hi), double((1 << 24) + 1));
}

TEST(RegionGrid, SlabsEqualWholeVolume)
{
  std::mt19937 rng(7);
  const glm::ivec3 dims(40, 33, 29);
  const std::vector<float> v = test::blobVolume(dims, rng);
  RegionGridConfig cfg;
  cfg.regionSize = glm::ivec3(8, 6, 5);
  const RegionGrid whole = RegionGrid::build(test::floatView(v, dims), cfg);
  RegionGrid parts(dims, 1, cfg);
  // Uneven slabs, fed in reverse order.
  const int cuts[] = { 0, 3, 4, 13, 21, 29 };
  for (int s = 4; s >= 0; --s)
  {
    VolumeView part = test::floatView(v, dims);
    part.offset = glm::ivec3(0, 0, cuts[s]);
    part.dims = glm::ivec3(dims.x, dims.y, cuts[s + 1] - cuts[s]);
    part.data = v.data() + static_cast<std::size_t>(cuts[s]) * dims.x * dims.y;
    parts.accumulate(part, serialFor());
  }
  EXPECT_EQ(whole.ranges(), parts.ranges());
}

TEST(RegionGrid, CoarsenedEqualsBuild)
{
  // coarsened(f) of a grid of edge S is build() at edge f*S: ranges, NaN
  // flags and compact ranges; odd dims, non-cubic regions, 1-voxel axes,
  // every apron, NaN under both policies, types with and without compact ranges.
  std::mt19937 rng(11);
  for (glm::ivec3 dims : { glm::ivec3(23, 17, 11), glm::ivec3(1, 37, 50), glm::ivec3(33, 2, 9) })
  {
    const std::size_t n = static_cast<std::size_t>(dims.x) * dims.y * dims.z;
    std::vector<std::uint8_t> u8(n);
    std::vector<std::int16_t> i16(n);
    std::vector<double> f64(n);
    std::uniform_int_distribution<int> byte(0, 255), word(-30000, 30000);
    std::uniform_real_distribution<double> real(-1e3, 1e3);
    for (std::size_t i = 0; i < n; ++i)
    {
      u8[i] = static_cast<std::uint8_t>(byte(rng));
      i16[i] = static_cast<std::int16_t>(word(rng));
      f64[i] = i % 97 == 5 ? std::numeric_limits<double>::quiet_NaN() : real(rng);
    }
    for (int t = 0; t < 3; ++t)
    {
      VolumeView view;
      view.dims = dims;
      view.components = 1;
      view.type = t == 0 ? ScalarType::UInt8 : t == 1 ? ScalarType::Int16 : ScalarType::Float64;
      view.data = t == 0 ? static_cast<const void*>(u8.data())
        : t == 1         ? static_cast<const void*>(i16.data())
                         : static_cast<const void*>(f64.data());
      for (glm::ivec3 size : { glm::ivec3(1), glm::ivec3(4, 5, 3), glm::ivec3(2) })
      {
        for (int apron : { 0, 1, 2 })
        {
          for (NonFinitePolicy policy : { NonFinitePolicy::MarkActive, NonFinitePolicy::Ignore })
          {
            RegionGridConfig cfg;
            cfg.regionSize = size;
            cfg.apron = apron;
            cfg.nanPolicy = policy;
            const RegionGrid fine = RegionGrid::build(view, cfg);
            for (int f : { 1, 2, 3, 4 })
            {
              RegionGridConfig big = cfg;
              big.regionSize = size * f;
              const RegionGrid want = RegionGrid::build(view, big);
              const RegionGrid got = fine.coarsened(f);
              const std::string where = std::string(scalarTypeName(view.type)) + " factor " +
                std::to_string(f) + " apron " + std::to_string(apron);
              ASSERT_EQ(got.regionCounts(), want.regionCounts()) << where;
              ASSERT_EQ(got.regionSize(), want.regionSize()) << where;
              EXPECT_EQ(got.ranges(), want.ranges()) << where;
              EXPECT_EQ(got.forcedActiveCount(), want.forcedActiveCount()) << where;
              for (std::size_t r = 0; r < want.regionCount(); ++r)
              {
                ASSERT_EQ(got.forcedActive(r), want.forcedActive(r)) << where;
              }
              EXPECT_EQ(got.compactRanges().base, want.compactRanges().base) << where;
              EXPECT_EQ(got.compactRanges().span, want.compactRanges().span) << where;
              EXPECT_EQ(got.compactRanges().values8, want.compactRanges().values8) << where;
              EXPECT_EQ(got.compactRanges().values16, want.compactRanges().values16) << where;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(RegionGrid::build(test::floatView(std::vector<float>(8, 1.0f), glm::ivec3(2)),
              RegionGridConfig{})
              .coarsened(2)
              .regionCount(),
    0u);
  EXPECT_THROW(RegionGrid(glm::ivec3(8), 1, RegionGridConfig{}).coarsened(0), std::invalid_argument);
}

TEST(RegionGrid, NaNForcesActiveOrIsIgnored)
{
  const glm::ivec3 dims(16, 8, 8);
  std::vector<float> v(static_cast<std::size_t>(dims.x) * dims.y * dims.z, 1.0f);
  v[3] = std::numeric_limits<float>::quiet_NaN();           // region x=0 (and only it: apron 1)
  v[15] = std::numeric_limits<float>::infinity();           // region x=1
  RegionGridConfig cfg;
  cfg.regionSize = glm::ivec3(8);
  const RegionGrid marked = RegionGrid::build(test::floatView(v, dims), cfg);
  ASSERT_EQ(marked.regionCount(), 2u);
  EXPECT_TRUE(marked.forcedActive(0));
  EXPECT_FALSE(marked.forcedActive(1));
  EXPECT_EQ(marked.forcedActiveCount(), 1u);
  // NaN never poisons the range itself.
  EXPECT_EQ(marked.range(0, 0).lo, 1.0f);
  EXPECT_EQ(marked.range(0, 0).hi, 1.0f);
  // Inf is an ordinary value.
  EXPECT_EQ(marked.range(1, 0).hi, std::numeric_limits<float>::infinity());
  cfg.nanPolicy = NonFinitePolicy::Ignore;
  const RegionGrid ignored = RegionGrid::build(test::floatView(v, dims), cfg);
  EXPECT_EQ(ignored.forcedActiveCount(), 0u);
  // A region of NaN only has an empty range under Ignore.
  std::vector<float> allNaN(8, std::numeric_limits<float>::quiet_NaN());
  const RegionGrid g = RegionGrid::build(test::floatView(allNaN, glm::ivec3(2)), cfg);
  EXPECT_TRUE(g.range(0, 0).empty());
}

TEST(RegionGrid, DegenerateVolumes)
{
  // 1x1x1 and 1-voxel-thick volumes still have one region per axis.
  std::vector<float> one{ 5.0f };
  const RegionGrid g1 = RegionGrid::build(test::floatView(one, glm::ivec3(1)), RegionGridConfig{});
  EXPECT_EQ(g1.regionCount(), 1u);
  EXPECT_EQ(g1.range(0, 0).lo, 5.0f);
  std::vector<float> thin(50 * 37, 2.0f);
  const RegionGrid g2 = RegionGrid::build(test::floatView(thin, glm::ivec3(50, 37, 1)), RegionGridConfig{});
  EXPECT_EQ(g2.regionCounts(), glm::ivec3(4, 3, 1));
}

TEST(RegionGrid, RejectsBadInput)
{
  RegionGridConfig cfg;
  cfg.regionSize = glm::ivec3(0, 8, 8);
  EXPECT_THROW(RegionGrid(glm::ivec3(8), 1, cfg), std::invalid_argument);
  EXPECT_THROW(RegionGrid(glm::ivec3(8), 5, RegionGridConfig{}), std::invalid_argument);
  EXPECT_THROW(RegionGrid(glm::ivec3(0, 8, 8), 1, RegionGridConfig{}), std::invalid_argument);
  RegionGrid g(glm::ivec3(8), 1, RegionGridConfig{});
  std::vector<float> v(8 * 8 * 9);
  VolumeView tooBig = test::floatView(v, glm::ivec3(8, 8, 9));
  EXPECT_THROW(g.accumulate(tooBig), std::invalid_argument);
}

// The automatic region size and the tight-box rule, at the grid sizes the
// mapper meets: the real volumes (ch2better 301x370x316: 8^3 is 71,440
// regions, inside 2^18) and the paper's resampled 1024^3 / 2048^3.
TEST(RegionGrid, AutomaticRegionSizeKeepsTheCap)
{
  EXPECT_EQ(regionCount(glm::ivec3(301, 370, 316), 8), 38u * 47u * 40u);
  EXPECT_EQ(automaticRegionSize(glm::ivec3(301, 370, 316)), 8);
  EXPECT_EQ(automaticRegionSize(glm::ivec3(1)), 8);
  // 1024^3: 8^3 gives 2^21 regions, 16^3 2^18 (exactly the cap: kept).
  EXPECT_EQ(automaticRegionSize(glm::ivec3(1025)), 16);
  EXPECT_EQ(automaticRegionSize(glm::ivec3(1026)), 32);
  EXPECT_EQ(automaticRegionSize(glm::ivec3(2048)), 32);
  // Past the largest size the choice stops at it, whatever the count.
  EXPECT_EQ(automaticRegionSize(glm::ivec3(1 << 16)), kAutoRegionMaxSize);
  for (int n : { 2, 100, 513, 1025, 3000 })
  {
    const int s = automaticRegionSize(glm::ivec3(n, n / 2 + 1, 7));
    EXPECT_LE(regionCount(glm::ivec3(n, n / 2 + 1, 7), s), kAutoRegionLimit) << n;
    if (s > 8)
    {
      EXPECT_GT(regionCount(glm::ivec3(n, n / 2 + 1, 7), s / 2), kAutoRegionLimit) << n;
    }
  }
}

TEST(RegionGrid, TightBoxesApplyToEvenEdgesUnderTheCap)
{
  const glm::ivec3 ch2(301, 370, 316);
  EXPECT_TRUE(tightBoxesApply(ch2, 8)); // 4^3 halves: 75 x 93 x 79 = 551 K
  EXPECT_FALSE(tightBoxesApply(ch2, 4)); // 2^3 halves: 150 x 185 x 158 = 4.4 M > 2^21
  EXPECT_FALSE(tightBoxesApply(ch2, 2));
  EXPECT_FALSE(tightBoxesApply(ch2, 9));
  // 2048^3: at 32^3 the 16^3 halves are 2^21 (the cap, kept); at 16^3 they are 2^24.
  EXPECT_TRUE(tightBoxesApply(glm::ivec3(2049), 32));
  EXPECT_FALSE(tightBoxesApply(glm::ivec3(2049), 16));
  // 1024^3 at 16^3: 2^21 halves, exactly the cap; one voxel more is past it.
  EXPECT_TRUE(tightBoxesApply(glm::ivec3(1025), 16));
  EXPECT_FALSE(tightBoxesApply(glm::ivec3(1026), 16));
}
