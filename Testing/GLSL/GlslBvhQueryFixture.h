// SPDX-License-Identifier: BSD-3-Clause
/// @file GlslBvhQueryFixture.h
/// @brief The GlslBvhQuery fixture of the TestGlsl*.cxx files: one GlslRunner
/// and the BVH cases per test program, the ray generator, the tolerance and
/// the leaves the brute-force cross-checks use.
///
/// The GLSL BVH query (Rendering/glsl/vtkBVHVolumeQueryFS.glsl), run headless
/// in an OSMesa core context (Mesa llvmpipe) with no VTK (GlslRunner.h),
/// returns the CPU reference traversal's intervals (Module/RayTraversal.cxx
/// nextInterval) on thousands of rays over several BVHs: random masks at
/// several region and grid sizes, both clusterings, a blob volume through the
/// whole pipeline, a single-leaf BVH; axis-parallel rays from lattice points
/// (on faces, edges, corners), rays grazing faces and edges, rays starting
/// inside boxes, negative directions, t > 0 starts, short tmax.
///
/// The checks: TestGlslNextInterval.cxx (bvhNextInterval, alone, in the ray
/// caster's loop and widened), TestGlslFirstLeaves.cxx (bvhFirstLeaves +
/// bvhMergeLeaves, plain and widened), TestGlslEmptyBvh.cxx (the renderer's
/// "nothing active" array).
///
/// BVHV_GLSL_QUERY_FS=/path/to/file.glsl in the environment runs another copy
/// of the shader (used to check that broken shaders fail this test).
#pragma once

#include "GlslRunner.h"

#include "Bvh.h"
#include "LinearBvh.h"
#include "RayTraversal.h"
#include "BvhTestCases.h"
#include "TestRays.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace bvhv::glsl
{

/// A test::Case (name, grid dims, boxes, BVH) and the width of its node texture.
struct BvhCase : test::Case
{
  int texWidth = 1024;
  /// The tree is collapseForArrayWalk's (n-ary): only the array-order walk
  /// (bvhFirstLeaves) reads it; bvhNextInterval's checks skip it.
  bool collapsed = false;
};

/// Random masks (greedy, loose greedy and SAT clusterings; node textures 2 to
/// 4096 texels wide, one of odd width), a single box, and blob volumes
/// through the whole pipeline.
std::vector<BvhCase> makeCases();

using test::RayCase;

/// Ray `r` of a case (Testing/Core/TestRays.h: the rays TestFirstLeaves casts
/// at the CPU walk).
RayCase makeRay(int r, std::mt19937& rng, const BvhCase& c);

/// 1e-4 * max(1, |v|).
float tolerance(float v);

/// Failure reports (TestRays.h): a ray and its t; " [enter, exit]" per interval.
using test::describe;
using test::show;

/// Leaves (widened or not) for the brute-force cross-checks.
struct Leaf
{
  glm::vec3 lo, hi;
};

/// The BVH's leaves, widened as the shader widens them (`gridMax` 1e30: no
/// boundary faces).
std::vector<Leaf> leaves(const LinearBvh& bvh, glm::vec3 gridMax, float margin);

/// Some leaf whose clipped interval is non-empty, entered within tolerance
/// of `enter`, has an exit within tolerance of `exit`.
bool leafExplains(
  const std::vector<Leaf>& ls, const RayCase& rc, float t, float enter, float exit);

class GlslBvhQuery : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    Runner = std::make_unique<GlslRunner>();
    if (Runner->error.empty())
      std::printf("GL: %s (max texture %d); shader %s\n", Runner->renderer.c_str(),
        Runner->maxTexture, queryShaderPath().c_str());
    Cases = makeCases();
  }
  static void TearDownTestSuite()
  {
    Runner.reset();
    Cases.clear();
  }
  void SetUp() override
  {
    // No silent skip: a missing context or a shader that does not compile fails.
    ASSERT_TRUE(Runner->error.empty()) << Runner->error;
  }

  static std::unique_ptr<GlslRunner> Runner;
  static std::vector<BvhCase> Cases;
  static constexpr int kRaysPerCase = 2000;
};

/// in_bvhGridMax with no boundary faces (none moves out to BVH_OUTSIDE).
const glm::vec3 kNoGridMax(1e30f);

} // namespace bvhv::glsl
