// SPDX-License-Identifier: BSD-3-Clause
// OpacityQuery is conservative against the shader's linear-filtered lookup
// (both texel-centre conventions) and tight up to two entries.
#include "OpacityTable.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <limits>

using namespace bvhv;

TEST(OpacityTable, SamplesLikeVtkGetTable)
{
  const OpacityTable t = samplePiecewiseLinear({ { 10.0, 0.0 }, { 20.0, 1.0 } }, 0.0, 30.0, 4);
  ASSERT_EQ(t.values.size(), 4u);
  EXPECT_FLOAT_EQ(t.values[0], 0.0f);  // s = 0
  EXPECT_FLOAT_EQ(t.values[1], 0.0f);  // s = 10
  EXPECT_FLOAT_EQ(t.values[2], 1.0f);  // s = 20
  EXPECT_FLOAT_EQ(t.values[3], 1.0f);  // s = 30, clamped
}

TEST(OpacityTable, SamplesHugeFiniteRanges)
{
  // (hi - lo) * i overflowed to Inf for ranges near DBL_MAX, so later
  // entries read the clamped last node (found by Testing/Fuzz).
  const OpacityTable t = samplePiecewiseLinear({ { 0.0, 0.0 }, { 1e308, 1.0 } }, 0.0, 1e308, 16);
  for (int i = 0; i < 16; ++i)
  {
    EXPECT_NEAR(t.values[static_cast<std::size_t>(i)], i / 15.0, 1e-6) << i;
  }
}

TEST(OpacityTable, ConservativeAndTightOnRandomTables)
{
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long falseNegatives = 0, checks = 0, farButTrue = 0, farChecks = 0;
  for (int trial = 0; trial < 300; ++trial)
  {
    const double lo = -100.0 + 50.0 * u(rng), hi = lo + 1.0 + 500.0 * u(rng);
    const int n = trial % 3 == 0 ? 16 : (trial % 3 == 1 ? 256 : 1024);
    const OpacityTable t = samplePiecewiseLinear(test::randomTransfer(lo, hi, rng), lo, hi, n);
    const OpacityQuery q(t);
    const double width = (hi - lo) / n;
    for (int k = 0; k < 200; ++k)
    {
      // Intervals inside, across and outside the table range.
      double a = lo - 0.2 * (hi - lo) + 1.4 * (hi - lo) * u(rng);
      double b = a + (u(rng) < 0.5 ? width * 3 * u(rng) : (hi - lo) * 0.2 * u(rng));
      const bool any = q.anyPositive(a, b);
      if (!any)
      {
        // Dense samples of both lookups must all read zero.
        for (int s = 0; s <= 64; ++s)
        {
          const double x = a + (b - a) * s / 64.0;
          ++checks;
          falseNegatives += test::lookupTexelCentred(t, x) > 0.0;
          falseNegatives += test::lookupEndpointAligned(t, x) > 0.0;
        }
      }
      else
      {
        // Tightness: true only if a positive entry lies within the widened span.
        const auto span = q.entrySpan(a, b);
        ++farChecks;
        bool positiveInSpan = false;
        for (long e = span.first; e <= span.second; ++e)
          positiveInSpan |= t.values[static_cast<std::size_t>(e)] > 0.0f;
        farButTrue += !positiveInSpan;
        const long spanWidth = span.second - span.first + 1;
        const long exactWidth =
          static_cast<long>(std::floor(std::clamp((b - lo) / width - 0.5, -1.0, double(n)))) -
          static_cast<long>(std::floor(std::clamp((a - lo) / width - 0.5, -1.0, double(n)))) + 2;
        EXPECT_LE(spanWidth, exactWidth + 2); // at most one extra entry each side
      }
    }
  }
  std::printf("opacity query: %ld dense checks, %ld answered positive spans\n", checks, farChecks);
  EXPECT_EQ(falseNegatives, 0);
  EXPECT_EQ(farButTrue, 0);
}

TEST(OpacityTable, InfiniteAndDegenerateRanges)
{
  const double inf = std::numeric_limits<double>::infinity();
  const OpacityTable t = samplePiecewiseLinear({ { 0.0, 0.0 }, { 0.5, 0.0 }, { 0.6, 1.0 }, { 1.0, 1.0 } }, 0.0, 1.0, 100);
  const OpacityQuery q(t);
  EXPECT_TRUE(q.anyPositive(0.9, inf));   // clamps to the last entry
  EXPECT_TRUE(q.anyPositive(-inf, inf));
  EXPECT_FALSE(q.anyPositive(-inf, 0.3));
  EXPECT_FALSE(q.anyPositive(0.4, 0.3));  // empty interval
  // A zero-width scalar range: the coordinate is undefined, so any positive entry counts.
  OpacityTable flat = t;
  flat.rangeMax = flat.rangeMin;
  EXPECT_TRUE(OpacityQuery(flat).anyPositive(0.0, 0.0));
  // Widths double arithmetic cannot scale (found by Testing/Fuzz): one
  // denormal wide (entries per unit overflow) and 1e300-apart ends (the
  // width overflows). Both used to compute NaN entry positions (UB when
  // converted to long) and answer false for a table that is all positive.
  const OpacityTable one = samplePiecewiseLinear({ { 0.0, 1.0 } }, 0.0, 1.0, 16);
  OpacityTable tiny = one;
  tiny.rangeMax = std::numeric_limits<double>::denorm_min();
  EXPECT_TRUE(OpacityQuery(tiny).anyPositive(0.0, 0.0));
  OpacityTable huge = one;
  huge.rangeMin = -1e300;
  huge.rangeMax = std::numeric_limits<double>::max();
  EXPECT_TRUE(OpacityQuery(huge).anyPositive(1e308, std::numeric_limits<double>::max()));
  OpacityTable zero = samplePiecewiseLinear({ { 0.0, 0.0 } }, 0.0, 1.0, 64);
  EXPECT_FALSE(OpacityQuery(zero).anyPositive(-inf, inf));
  EXPECT_THROW(OpacityQuery(OpacityTable{}), std::invalid_argument);
}

TEST(OpacityTable, ConservativeTableOverNonFiniteRanges)
{
  // The mapper's table range is vtkDataArray::GetRange, which keeps +-Inf
  // voxels. With lo = -Inf every entry position was NaN, converted to long
  // (UB; on x86 LONG_MIN, so the write to entry LONG_MIN wrapped onto entry 0).
  // Found by Testing/Fuzz under UBSan; now every entry is marked.
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<double, double>> ramp = { { 0.0, 0.0 }, { 10.0, 1.0 } };
  for (const auto& range : { std::make_pair(-inf, 100.0), std::make_pair(0.0, inf),
         std::make_pair(-inf, inf), std::make_pair(-1e300, std::numeric_limits<double>::max()) })
  {
    const OpacityTable t = conservativeTable(ramp, true, range.first, range.second, 1024);
    EXPECT_EQ(std::count(t.values.begin(), t.values.end(), 1.0f), 1024)
      << range.first << ".." << range.second;
    EXPECT_TRUE(OpacityQuery(t).anyPositive(5.0, 5.0));
  }
  // A NaN node: nothing is known about where the function is positive.
  const OpacityTable n = conservativeTable(
    { { std::numeric_limits<double>::quiet_NaN(), 1.0 } }, false, 0.0, 1.0, 64);
  EXPECT_EQ(std::count(n.values.begin(), n.values.end(), 1.0f), 64);
  // Without positive nodes nothing is marked, whatever the range.
  const OpacityTable z = conservativeTable({ { 0.0, 0.0 } }, true, -inf, inf, 64);
  EXPECT_EQ(std::count(z.values.begin(), z.values.end(), 1.0f), 0);
}

TEST(OpacityTable, SamplingOverNonFiniteRanges)
{
  // Entry scalars of an infinite range are NaN (-Inf + Inf * 0): upper_bound
  // then returned end() and the interpolation read the node past the end
  // (found by Testing/Fuzz; ASan reports it). Such entries take the first
  // node's value now, and a NaN node cannot send the search out either.
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<double, double>> pts = { { 0.0, 0.25 }, { 1.0, 0.5 }, { 2.0, 0.75 } };
  for (const auto& range : { std::make_pair(-inf, inf), std::make_pair(0.0, inf), std::make_pair(-inf, 0.0) })
  {
    const OpacityTable t = samplePiecewiseLinear(pts, range.first, range.second, 16);
    for (float v : t.values)
    {
      EXPECT_TRUE(v == 0.25f || v == 0.5f || v == 0.75f) << v;
    }
  }
  const OpacityTable n = samplePiecewiseLinear(
    { { 0.0, 0.25 }, { std::numeric_limits<double>::quiet_NaN(), 1.0 }, { 2.0, 0.75 } }, 0.0, 2.0, 9);
  for (float v : n.values)
  {
    EXPECT_TRUE(v >= 0.0f && v <= 1.0f) << v;
  }
}
