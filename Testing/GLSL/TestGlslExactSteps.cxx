// SPDX-License-Identifier: BSD-3-Clause
// The shader's bvhAdvanceExact (BVH_JUMP_MODE 3) under llvmpipe against n
// float additions on the CPU and against Module/ExactSteps.cxx, bit for bit:
// texture-space jumps like the renderer's, jumps across zero, binade edges,
// ties, zero and denormal positions, zero and tiny steps. This file is
// built with -ffp-contract=off (CMakeLists.txt): the CPU reference is n
// plain additions.
#include "GlslBvhQueryFixture.h"

#include "ExactSteps.h"
#include "FloatAdditions.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using namespace bvhv;
using bvhv::test::additions;
using bvhv::test::sameBits;
using namespace bvhv::glsl;

namespace
{

std::vector<GlslRunner::Jump> makeJumps()
{
  std::vector<GlslRunner::Jump> j;
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f), wide(-0.05f, 1.05f), dir(-1.0f, 1.0f);
  std::uniform_int_distribution<int> dimPick(4, 11), expo(-20, 3), nudge(-3, 3);
  std::uniform_int_distribution<std::uint32_t> len(1, 3000);
  std::uniform_real_distribution<float> ulps(-70.0f, 70.0f);
  // Texture space, 0.5-voxel steps for 16-2048 voxels a side (some along an
  // axis or a face diagonal), and jumps that leave it and cross zero.
  for (int c = 0; c < 30000; ++c)
  {
    glm::vec3 v(dir(rng), dir(rng), dir(rng));
    if (c % 7 == 0) v.x = 0.0f;
    if (c % 11 == 0) v.y = 0.0f;
    if (glm::length(v) < 1e-3f) continue;
    const glm::vec3 dims(float(1 << dimPick(rng)), float(1 << dimPick(rng)), float(1 << dimPick(rng)));
    const glm::vec3 d = glm::normalize(v) * 0.5f / dims;
    j.push_back({ c % 3 ? glm::vec3(u01(rng), u01(rng), u01(rng))
                        : glm::vec3(wide(rng), wide(rng), wide(rng)),
      d, len(rng) });
  }
  // Binade edges, both signs, steps of a non-integer number of ulps.
  for (int c = 0; c < 20000; ++c)
  {
    glm::vec3 p, d;
    for (int a = 0; a < 3; ++a)
    {
      const float edge = std::ldexp(1.0f, expo(rng)) * (rng() % 2 ? 1.0f : -1.0f);
      p[a] = bitsFloat(floatBits(edge) + std::uint32_t(nudge(rng)));
      d[a] = ulps(rng) * std::ldexp(1.0f, std::ilogb(p[a]) - 23);
    }
    j.push_back({ p, d, len(rng) });
  }
  // Ties: d = (r + 1/2) ulps.
  for (int r = -6; r <= 6; ++r)
  {
    const float p = 0.6f;
    const float d = (float(r) + 0.5f) * std::ldexp(1.0f, std::ilogb(p) - 23);
    j.push_back({ glm::vec3(p, -p, p), glm::vec3(d, d, -d), 300 });
  }
  // Zero, -0, denormal and tiny positions; zero, tiny and large steps; up to
// 4000 additions, so the shader's own additions are the criterion.
  const float denorm = std::numeric_limits<float>::denorm_min();
  const float tiny = std::numeric_limits<float>::min();
  for (float p : { 0.0f, -0.0f, denorm, -denorm * 7.0f, tiny, 1e-30f, 1e-8f, 0.001953125f, 0.5f,
         -0.5f, 1.0f, 3.0e7f })
  {
    for (float d : { 0.0f, -0.0f, denorm, 1e-12f, -1e-9f, 2.9802322e-8f, 1e-4f, -0.0009765625f,
           0.37f, -1.0f })
    {
      for (std::uint32_t n : { 0u, 1u, 17u, 1000u, 4000u })
      {
        j.push_back({ glm::vec3(p, -p, 0.25f), glm::vec3(d, d, -d), n });
      }
    }
  }
  return j;
}

} // namespace

// The criterion is n additions. The CPU's are IEEE; llvmpipe, like GPUs,
// flushes denormals, so where the shader's own additions (n <= 4096) differ
// from the CPU's, the shader's are the criterion: they are what VTK's sample
// loop computes on this GL. ExactSteps.cxx must equal the CPU's everywhere.
TEST_F(GlslBvhQuery, AdvanceExactEqualsTheAdditions)
{
  const std::vector<GlslRunner::Jump> jumps = makeJumps();
  const std::vector<GlslRunner::JumpAnswer> got = Runner->runJumps(jumps);
  ASSERT_EQ(got.size(), jumps.size());
  long bad = 0, badCpu = 0, flushed = 0, checkedOnGl = 0;
  unsigned long long steps = 0;
  for (std::size_t i = 0; i < jumps.size(); ++i)
  {
    const GlslRunner::Jump& j = jumps[i];
    const glm::vec3 cpuAdd = additions(j.p, j.d, j.n);
    const glm::vec3 cpu = advanceExact(j.p, j.d, j.n);
    steps += j.n;
    for (int a = 0; a < 3; ++a)
    {
      badCpu += floatBits(cpu[a]) != floatBits(cpuAdd[a]);
      float want = cpuAdd[a];
      if (j.n <= 4096)
      {
        ++checkedOnGl;
        if (floatBits(got[i].additions[a]) != floatBits(cpuAdd[a]))
        {
          ++flushed;
          want = got[i].additions[a];
        }
      }
      if (floatBits(got[i].runs[a]) != floatBits(want) && ++bad <= 10)
      {
        ADD_FAILURE() << std::hexfloat << "jump " << i << " axis " << a << ": p " << j.p[a]
                      << " d " << j.d[a] << " n " << j.n << ": runs " << got[i].runs[a]
                      << ", additions " << want << " (CPU " << cpuAdd[a] << ")";
      }
    }
  }
  std::printf("[glsl exact steps] %zu jumps, %llu additions: %ld components where the runs "
              "differ from the additions; of %ld components also added up in the shader, %ld "
              "differ from the CPU's (denormals); %ld where ExactSteps.cxx differs from the "
              "CPU's additions\n",
    jumps.size(), steps, bad, checkedOnGl, flushed, badCpu);
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(badCpu, 0);
  // Only the denormal cases may differ between GL and CPU arithmetic.
  EXPECT_LT(flushed, 200);
}
