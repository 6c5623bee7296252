// SPDX-License-Identifier: BSD-3-Clause
// The renderer's BVH for "nothing active" (GlslBvhQueryFixture.h says what
// the tests share):
// - EmptyDummyBvhHasNoLeaves: the renderer's one-node array for "nothing
//   active" (lo = 0x7FFFFFFF > hi = 0 on every axis, skip 0) yields no leaf
//   and no interval for any ray, with and without widening, even where
//   dims = 1 puts the hi face on the grid's boundary; also as layout 3
//   makes it (widenedFloatNodes: a point box at -1e30).
#include "GlslBvhQueryFixture.h"

#include "RayTraversal.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using namespace bvhv;
using namespace bvhv::glsl;

TEST_F(GlslBvhQuery, EmptyDummyBvhHasNoLeaves)
{
  // What the renderer uploads when nothing is active: one leaf with lo > hi
  // on every axis, skip = node count = 0, in a texture of whole rows.
  LinearBvh dummy;
  GpuBvhNode none{};
  none.lo[0] = none.lo[1] = none.lo[2] = 0x7FFFFFFFu;
  none.link = kLeafLink;
  none.hi[0] = none.hi[1] = none.hi[2] = 0u;
  none.payload = 0u; // node count 0: the array-order walks read no node
  dummy.nodes.push_back(none);
  dummy.leafBox.push_back(-1);
  long rays = 0, bad = 0;
  for (const glm::ivec3 dims : { glm::ivec3(1, 40, 30), glm::ivec3(50, 1, 1), glm::ivec3(1),
         glm::ivec3(33, 20, 1), glm::ivec3(64, 64, 64) })
  {
    BvhCase c; // for the ray generator: boxes span the grid
    c.name = "dummy";
    c.dims = dims;
    c.boxes = { VoxelBox{ glm::ivec3(0), dims - 1 } };
    c.bvh = dummy;
    Runner->setBvh(dummy, 2);
    std::mt19937 rng(3);
    std::vector<GlslRunner::Query> queries;
    for (int r = 0; r < kRaysPerCase; ++r)
    {
      const RayCase rc = makeRay(r, rng, c);
      queries.push_back({ rc.ray.origin, rc.tmin, rc.ray.direction, rc.tmax });
      // the renderer's call: from t = 0, origin in (or at the edge of) the grid
      queries.push_back({ rc.ray.origin, 0.0f, rc.ray.direction, 1e4f });
    }
    struct Widening
    {
      glm::vec3 gridMax;
      float margin;
    };
    for (const Widening w : { Widening{ kNoGridMax, 0.0f }, Widening{ glm::vec3(dims - 1), 0.0f },
           Widening{ glm::vec3(dims - 1), 1.0f / 64.0f }, Widening{ glm::vec3(dims - 1), 0.01f } })
    {
      // (K, BVH_NODE_LAYOUT): 2 is one texel (saturated), 3 the host's point box
      for (const glm::ivec2 kl : { glm::ivec2(16, 0), glm::ivec2(4, 0), glm::ivec2(16, 2),
             glm::ivec2(4, 2), glm::ivec2(16, 3) })
      {
        const int k = kl.x, layout = kl.y;
        const auto gpu = Runner->runLeaves(queries, k, w.gridMax, w.margin, 0.0f, layout);
        for (std::size_t q = 0; q < queries.size(); ++q)
        {
          ++rays;
          if (gpu[q].found != 0 || gpu[q].merged != 0 || gpu[q].nodes != 0.0f || gpu[q].k != k)
          {
            if (++bad <= 10)
            {
              RayCase rc{ Ray{ queries[q].origin, queries[q].direction }, queries[q].t,
                queries[q].tmax };
              ADD_FAILURE() << "dummy BVH, dims " << dims.x << "x" << dims.y << "x" << dims.z
                            << ", gridMax " << w.gridMax.x << ", margin " << w.margin
                            << ", K=" << k << " layout " << layout << ": "
                            << describe(rc, rc.tmin) << "\n  GLSL "
                            << gpu[q].found << " leaves:" << show(gpu[q].leaves)
                            << ", nodes " << gpu[q].nodes;
            }
          }
        }
      }
      // and the single-interval query on the same array (layouts 0 and 3)
      for (const int layout : { 0, 3 })
      {
        const auto next = Runner->run(queries, 0, w.gridMax, w.margin, layout);
        for (std::size_t q = 0; q < queries.size(); ++q)
        {
          ++rays;
          if (next[q].found != 0.0f && ++bad <= 10)
            ADD_FAILURE() << "dummy BVH, layout " << layout << ", bvhNextInterval found ["
                          << next[q].enter << ", " << next[q].exit << "]";
        }
      }
    }
  }
  std::printf("[empty dummy] %ld queries, %ld with a leaf\n", rays, bad);
  EXPECT_EQ(bad, 0);
}
