// SPDX-License-Identifier: BSD-3-Clause
// advanceExact (Module/ExactSteps.h) against the n float additions it
// replaces, bit for bit: random texture-space jumps like the shader's, binade
// edges, ties, zero and denormal positions, zero and tiny steps, sign changes,
// and long stalls. Built with -ffp-contract=off (CMakeLists.txt) so the
// reference loop is n plain additions.
#include "ExactSteps.h"
#include "FloatAdditions.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>

using namespace bvhv;
using bvhv::test::additions;
using bvhv::test::sameBits;

namespace
{

/// Checks one jump; returns the runs taken.
std::uint32_t check(glm::vec3 p, glm::vec3 d, std::uint32_t n)
{
  std::uint32_t loops = 0;
  const glm::vec3 got = advanceExact(p, d, n, &loops);
  const glm::vec3 want = additions(p, d, n);
  EXPECT_TRUE(sameBits(got, want)) << std::hexfloat << "p " << p.x << " " << p.y << " " << p.z
                                   << " d " << d.x << " " << d.y << " " << d.z << " n " << n
                                   << ": got " << got.x << " " << got.y << " " << got.z
                                   << ", additions give " << want.x << " " << want.y << " "
                                   << want.z;
  EXPECT_LE(loops, n);
  return loops;
}

} // namespace

// Jumps as the shader makes them: from a position in texture space [0, 1]
// along a random direction (some along an axis or a face diagonal: zero
// components), steps of 0.5 voxel for volumes of 16-2048 voxels a side, any
// length that ends inside the texture.
TEST(ExactSteps, TextureSpaceJumpsEqualTheAdditions)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::uniform_real_distribution<float> dir(-1.0f, 1.0f);
  std::uniform_int_distribution<int> dimPick(4, 11);
  unsigned long long steps = 0, loops = 0;
  int jumps = 0;
  for (int c = 0; c < 40000 && !::testing::Test::HasFailure(); ++c)
  {
    glm::vec3 v(dir(rng), dir(rng), dir(rng));
    if (c % 7 == 0) v.x = 0.0f;
    if (c % 11 == 0) v.y = 0.0f;
    if (glm::length(v) < 1e-3f)
    {
      continue;
    }
    const glm::vec3 dims(float(1 << dimPick(rng)), float(1 << dimPick(rng)), float(1 << dimPick(rng)));
    const glm::vec3 d = glm::normalize(v) * 0.5f / dims;
    const glm::vec3 p(u01(rng), u01(rng), u01(rng));
    // Steps to the texture's far side along d.
    float room = 1e30f;
    for (int a = 0; a < 3; ++a)
    {
      if (d[a] != 0.0f)
      {
        room = std::min(room, (d[a] > 0.0f ? 1.0f - p[a] : p[a]) / std::fabs(d[a]));
      }
    }
    if (room < 1.0f)
    {
      continue;
    }
    const std::uint32_t n =
      std::uniform_int_distribution<std::uint32_t>(1, std::uint32_t(room))(rng);
    loops += check(p, d, n);
    steps += n;
    ++jumps;
  }
  std::printf("[exact steps] %d jumps, %llu additions (%.0f per jump) replaced by %llu runs "
              "(%.1f per jump)\n",
    jumps, steps, double(steps) / jumps, loops, double(loops) / jumps);
  // The point of it: a few runs per jump, not one per step.
  EXPECT_LT(loops * 20, steps);
}

// Jumps that leave the texture and cross zero (the shader's rays start on a
// proxy box and may sample a little outside [0, 1]): far more binades.
TEST(ExactSteps, JumpsAcrossZeroEqualTheAdditions)
{
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.05f, 1.05f);
  std::uniform_real_distribution<float> dir(-1.0f, 1.0f);
  std::uniform_int_distribution<std::uint32_t> len(1, 4000);
  for (int c = 0; c < 20000 && !::testing::Test::HasFailure(); ++c)
  {
    const glm::vec3 d = glm::vec3(dir(rng), dir(rng), dir(rng)) * 1e-3f;
    check(glm::vec3(u(rng), u(rng), u(rng)), d, len(rng));
  }
}

// Positions on and next to binade edges (2^k and its neighbours), both signs,
// steps of a few ulps up to many.
TEST(ExactSteps, BinadeEdges)
{
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> expo(-20, 3);
  std::uniform_int_distribution<int> nudge(-3, 3);
  std::uniform_real_distribution<float> ulps(-70.0f, 70.0f);
  std::uniform_int_distribution<std::uint32_t> len(1, 3000);
  for (int c = 0; c < 30000 && !::testing::Test::HasFailure(); ++c)
  {
    glm::vec3 p, d;
    for (int a = 0; a < 3; ++a)
    {
      const float edge = std::ldexp(1.0f, expo(rng)) * (rng() % 2 ? 1.0f : -1.0f);
      p[a] = bitsFloat(floatBits(edge) + std::uint32_t(nudge(rng)));
      // A step of a non-integer number of p's ulps (so rounding matters).
      const float ulp = std::ldexp(1.0f, std::ilogb(p[a]) - 23);
      d[a] = ulps(rng) * ulp;
    }
    check(p, d, len(rng));
  }
}

// d exactly (r + 1/2) ulps: every addition is a tie, rounded to even; the
// run is refused and each addition taken as an ordinary one (or, where the
// tie rounds back to p, p stays).
TEST(ExactSteps, TiesTakeOrdinaryAdditions)
{
  for (int r = -6; r <= 6; ++r)
  {
    for (std::uint32_t start : { 0x3F000000u, 0x3F000001u, 0x3F7FFFF0u, 0x3E800003u })
    {
      const float p = bitsFloat(start);
      const float ulp = std::ldexp(1.0f, std::ilogb(p) - 23);
      const float d = (float(r) + 0.5f) * ulp;
      // Refused, unless the addition leaves p as it is (r = 0, even mantissa).
      EXPECT_TRUE(binadeRun(p, d).steps == 0u || floatBits(p + d) == floatBits(p)) << "r " << r;
      check(glm::vec3(p, -p, p * 0.75f), glm::vec3(d, d, -d), 200);
    }
  }
}

// Zero, -0, denormal and tiny positions; zero, tiny and huge steps; jumps
// that cross zero; NaN and infinity pass through as the additions give them.
TEST(ExactSteps, ExtremeValues)
{
  const float denorm = std::numeric_limits<float>::denorm_min();
  const float tiny = std::numeric_limits<float>::min();
  const float big = std::numeric_limits<float>::max();
  const float inf = std::numeric_limits<float>::infinity();
  const float values[] = { 0.0f, -0.0f, denorm, -denorm * 7.0f, tiny, -tiny, 1e-30f, 1e-8f,
    0.001953125f, 0.3f, 0.5f, -0.5f, 1.0f, 1.5f, 3.0e7f, -3.0e7f, big, -big, inf };
  const float stepsD[] = { 0.0f, -0.0f, denorm, 1e-12f, -1e-9f, 2.9802322e-8f, 1e-4f, -0.0009765625f,
    0.37f, -1.0f, 1e6f, big };
  for (float p : values)
  {
    for (float d : stepsD)
    {
      for (std::uint32_t n : { 0u, 1u, 2u, 17u, 1000u, 70000u })
      {
        const glm::vec3 got = advanceExact(glm::vec3(p, -p, 0.25f), glm::vec3(d, d, -d), n);
        const glm::vec3 want = additions(glm::vec3(p, -p, 0.25f), glm::vec3(d, d, -d), n);
        for (int a = 0; a < 3; ++a)
        {
          const bool bothNan = std::isnan(got[a]) && std::isnan(want[a]);
          EXPECT_TRUE(bothNan || floatBits(got[a]) == floatBits(want[a]))
            << std::hexfloat << "p " << p << " d " << d << " n " << n << " axis " << a << ": got "
            << got[a] << ", additions give " << want[a];
        }
      }
    }
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(advanceExact(glm::vec3(nan), glm::vec3(0.001f), 100).x));
}

// A step below half an ulp never moves p: one run covers any n, except at a
// binade's bottom edge going down, where the finer grid below catches it.
TEST(ExactSteps, StallsAreOneRun)
{
  std::uint32_t loops = 0;
  const glm::vec3 p(0.75f, -0.75f, 0.9f);
  const glm::vec3 d(1e-9f, 1e-9f, -1e-9f);
  EXPECT_TRUE(sameBits(advanceExact(p, d, 4000000000u, &loops), p));
  EXPECT_EQ(loops, 1u);
  EXPECT_EQ(binadeRun(0.5f, -2e-8f).steps, 0u);    // 0.5 - 2e-8 rounds to 0.5 - 2^-25
  EXPECT_NE(binadeRun(0.5f, 2e-8f).steps, 0u);
  check(glm::vec3(0.5f), glm::vec3(-2e-8f), 50);
}
