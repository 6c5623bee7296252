// SPDX-License-Identifier: BSD-3-Clause
// bvhFirstLeaves + bvhMergeLeaves, the shader's first-K leaves query
// (GlslBvhQueryFixture.h says what the tests share):
// - FirstLeavesEqualsCpu: bvhFirstLeaves then bvhMergeLeaves(gap), with the
//   file's BVH_K (16) and with "#define BVH_K 4" before it, gaps 0 and > 0,
//   at t = tmin and at every re-collect point (the last merged exit of a
//   full list), equal firstLeaves + mergeIntervals: same leaf count, full
//   flag, leaves in the same order (ties in array order), merged intervals,
//   node count. A separate program writes BVH_K + 1 texels per ray. Also
//   with the one-texel node layouts (BVH_NODE_LAYOUT 1, and 2 with its
//   successor prefetch) and layout 3 (bounds as floats widened on the
//   host): the same leaves and node counts.
// - FirstLeavesWidenedEqualBruteForce: the same with the renderer's
//   widening (margins 0.01 and 1/64), against the first K widened leaves of
//   a brute-force loop stable-sorted by enter; layouts 0, 2 and 3 (layout 3's
//   widening is the host's, widenedFloatNodes).
#include "GlslBvhQueryFixture.h"

#include "RayTraversal.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace bvhv;
using namespace bvhv::glsl;

namespace
{

struct LeafStats
{
  long rays = 0;
  long queries = 0;
  long full = 0;
  long leaves = 0;
  long intervals = 0;
  long mismatches = 0;
  long nodeCountDiffs = 0;
  long ties = 0; // a leaf's exit differs but equals another leaf's entered at the same t
  double maxDiff = 0.0;
  unsigned long long gpuNodes = 0;
  double gpuSeconds = 0.0;

  void add(const LeafStats& o)
  {
    rays += o.rays;
    queries += o.queries;
    full += o.full;
    leaves += o.leaves;
    intervals += o.intervals;
    mismatches += o.mismatches;
    nodeCountDiffs += o.nodeCountDiffs;
    ties += o.ties;
    maxDiff = std::max(maxDiff, o.maxDiff);
    gpuNodes += o.gpuNodes;
    gpuSeconds += o.gpuSeconds;
  }
  void print(const std::string& what) const
  {
    std::printf("[%s] rays %ld, queries %ld (%ld full), leaves %ld, merged intervals %ld, "
                "mismatches %ld, max |diff| %.3g, node-count diffs %ld, tie-broken exits %ld, "
                "%.1f nodes/query, GPU %.2f s\n",
      what.c_str(), rays, queries, full, leaves, intervals, mismatches, maxDiff, nodeCountDiffs,
      ties, double(gpuNodes) / double(std::max(1L, queries)), gpuSeconds);
  }
};

/// Compares one GLSL answer with the expected leaves (sorted, ties in array
/// order), their merge, the full flag and (when `nodes` >= 0) the node count;
/// returns an empty string or what differs. `ls` explains tie-broken exits.
std::string compareLeaves(const GlslRunner::LeavesAnswer& g, int k,
  const std::vector<Interval>& leaves, bool full, const std::vector<Interval>& merged,
  long long nodes, const std::vector<Leaf>& ls, const RayCase& rc, float t, LeafStats& s)
{
  std::ostringstream why;
  if (g.k != k)
    why << " BVH_K " << g.k << " != " << k << ";";
  if (g.found != static_cast<int>(leaves.size()))
    why << " leaf count " << g.found << " != " << leaves.size() << ";";
  if ((g.found == k) != full)
    why << " full flag " << (g.found == k) << " != " << full << ";";
  if (g.merged != static_cast<int>(merged.size()))
    why << " merged count " << g.merged << " != " << merged.size() << ";";
  if (nodes >= 0 && double(g.nodes) != double(nodes))
    ++s.nodeCountDiffs;
  if (!why.str().empty())
    return why.str();
  for (std::size_t j = 0; j < leaves.size(); ++j)
  {
    const double de = std::fabs(double(g.leaves[j].enter) - leaves[j].enter);
    const double dx = std::fabs(double(g.leaves[j].exit) - leaves[j].exit);
    if (de > tolerance(leaves[j].enter))
    {
      why << " leaf " << j << " enter;";
      continue;
    }
    s.maxDiff = std::max(s.maxDiff, de);
    if (dx > tolerance(leaves[j].exit))
    {
      if (leafExplains(ls, rc, t, g.leaves[j].enter, g.leaves[j].exit))
        ++s.ties;
      else
        why << " leaf " << j << " exit;";
    }
    else
      s.maxDiff = std::max(s.maxDiff, dx);
  }
  for (std::size_t j = 0; j < merged.size(); ++j)
  {
    const double de = std::fabs(double(g.intervals[j].enter) - merged[j].enter);
    const double dx = std::fabs(double(g.intervals[j].exit) - merged[j].exit);
    if (de > tolerance(merged[j].enter) || dx > tolerance(merged[j].exit))
      why << " merged interval " << j << ";";
    else
      s.maxDiff = std::max(s.maxDiff, std::max(de, dx));
  }
  return why.str();
}

} // namespace

TEST_F(GlslBvhQuery, FirstLeavesEqualsCpu)
{
  struct Variant
  {
    int k;
    float gap;
    int layout; // BVH_NODE_LAYOUT
  };
  LeafStats total;
  long multiCollect = 0;
  for (const Variant v : { Variant{ 16, 0.0f, 0 }, Variant{ 16, 1.5f, 0 }, Variant{ 4, 0.0f, 0 },
         Variant{ 4, 0.75f, 0 }, Variant{ 16, 0.0f, 1 }, Variant{ 16, 1.5f, 2 },
         Variant{ 4, 0.75f, 2 }, Variant{ 16, 0.0f, 3 }, Variant{ 16, 1.5f, 3 } })
  {
    LeafStats all;
    for (const BvhCase& c : Cases)
    {
      Runner->setBvh(c.bvh, c.texWidth);
      const std::vector<Leaf> ls = leaves(c.bvh, kNoGridMax, 0.0f);
      std::mt19937 rng(55 + v.k);
      std::vector<RayCase> rays;
      std::vector<GlslRunner::Query> queries;
      std::vector<std::size_t> rayOf;
      for (int r = 0; r < kRaysPerCase; ++r)
      {
        const RayCase rc = makeRay(r, rng, c);
        rays.push_back(rc);
        // t = tmin, then the renderer's re-collect points: the last merged
        // exit of every full list
        std::vector<float> ts{ rc.tmin };
        float t = rc.tmin;
        std::vector<Interval> got;
        while (ts.size() < 50 && firstLeaves(c.bvh, rc.ray, t, rc.tmax, v.k, got))
        {
          mergeIntervals(got, v.gap);
          t = got.back().exit;
          if (!(t < rc.tmax))
            break;
          ts.push_back(t);
        }
        multiCollect += ts.size() > 1;
        for (float tq : ts)
        {
          queries.push_back({ rc.ray.origin, tq, rc.ray.direction, rc.tmax });
          rayOf.push_back(rays.size() - 1);
        }
      }
      const auto t0 = std::chrono::steady_clock::now();
      const auto gpu = Runner->runLeaves(queries, v.k, kNoGridMax, 0.0f, v.gap, v.layout);
      LeafStats s;
      s.gpuSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (std::size_t q = 0; q < queries.size(); ++q)
      {
        const RayCase& rc = rays[rayOf[q]];
        const float t = queries[q].t;
        std::vector<Interval> cpuLeaves;
        TraversalCounters counters;
        const bool full = firstLeaves(c.bvh, rc.ray, t, rc.tmax, v.k, cpuLeaves, &counters);
        std::vector<Interval> merged = cpuLeaves;
        mergeIntervals(merged, v.gap);
        ++s.queries;
        s.full += full;
        s.leaves += static_cast<long>(cpuLeaves.size());
        s.intervals += static_cast<long>(merged.size());
        s.gpuNodes += static_cast<unsigned long long>(gpu[q].nodes);
        const std::string why = compareLeaves(gpu[q], v.k, cpuLeaves, full, merged,
          static_cast<long long>(counters.nodesVisited), ls, rc, t, s);
        if (!why.empty() && ++s.mismatches <= 10)
          ADD_FAILURE() << c.name << " K=" << v.k << " gap=" << v.gap << " layout " << v.layout
                        << ": " << describe(rc, t)
                        << "\n  " << why << "\n  CPU  " << cpuLeaves.size() << " leaves"
                        << (full ? " (full)" : "") << ":" << show(cpuLeaves)
                        << "\n       merged:" << show(merged) << "\n       nodes "
                        << counters.nodesVisited << "\n  GLSL " << gpu[q].found
                        << " leaves:" << show(gpu[q].leaves)
                        << "\n       merged:" << show(gpu[q].intervals)
                        << "\n       nodes " << gpu[q].nodes;
      }
      s.rays = static_cast<long>(rays.size());
      all.add(s);
    }
    char what[64];
    std::snprintf(what, sizeof(what), "first leaves K=%d gap=%g layout %d", v.k, double(v.gap),
      v.layout);
    all.print(what);
    EXPECT_EQ(all.mismatches, 0) << what;
    // the walk is the CPU's step for step, as in NextIntervalEqualsCpu
    EXPECT_EQ(all.nodeCountDiffs, 0) << what;
    EXPECT_EQ(all.ties, 0) << what;
    // full lists (re-collects) do occur
    EXPECT_GT(all.full, all.queries / (v.k == 16 ? 100 : 20)) << what;
    EXPECT_GT(all.leaves, all.queries) << what;
    if (v.gap > 0.0f)
    {
      EXPECT_LT(all.intervals, all.leaves) << what;
    }
    total.add(all);
  }
  std::printf("  %ld rays re-collected at least once\n", multiCollect);
  EXPECT_GT(multiCollect, 0);
  EXPECT_GE(total.rays, 4 * 5000);
}

TEST_F(GlslBvhQuery, FirstLeavesWidenedEqualBruteForce)
{
  // The renderer's widening (in_bvhGridMax = dims - 1, in_bvhMargin > 0):
  // the first K widened leaves of a brute-force loop over the leaves in
  // array order, stable-sorted by enter.
  LeafStats total;
  struct Variant
  {
    int k;
    int layout; // BVH_NODE_LAYOUT
  };
  for (const Variant v : { Variant{ 16, 0 }, Variant{ 4, 0 }, Variant{ 16, 2 }, Variant{ 16, 3 } })
  {
    const int k = v.k;
    for (const float margin : { 0.01f, 1.0f / 64.0f })
    {
      LeafStats all;
      for (const BvhCase& c : Cases)
      {
        const glm::vec3 gridMax = glm::vec3(c.dims - 1);
        Runner->setBvh(c.bvh, c.texWidth);
        const std::vector<Leaf> ls = leaves(c.bvh, gridMax, margin);
        auto brute = [&](const RayCase& rc, float t) {
          std::vector<Interval> out;
          for (const Leaf& l : ls)
          {
            Interval iv{ 0.0f, 0.0f };
            if (intersectBox(rc.ray, l.lo, l.hi, t, rc.tmax, iv))
              out.push_back(iv);
          }
          std::stable_sort(out.begin(), out.end(),
            [](const Interval& a, const Interval& b) { return a.enter < b.enter; });
          return out;
        };
        std::mt19937 rng(77 + k);
        std::vector<RayCase> rays;
        std::vector<GlslRunner::Query> queries;
        std::vector<std::size_t> rayOf;
        for (int r = 0; r < kRaysPerCase / 2; ++r)
        {
          RayCase rc = makeRay(r, rng, c);
          if (r % 5 == 0)
          {
            const int a = r % 3; // just outside a grid face
            rc.ray.origin[a] =
              (r / 5) % 2 ? -1.0f - 0.5f * margin : gridMax[a] + 1.0f + 0.5f * margin;
          }
          rays.push_back(rc);
          std::vector<float> ts{ rc.tmin };
          float t = rc.tmin;
          for (;;)
          {
            std::vector<Interval> b = brute(rc, t);
            if (static_cast<int>(b.size()) < k || ts.size() >= 30)
              break;
            b.resize(static_cast<std::size_t>(k));
            mergeIntervals(b, 0.0f);
            t = b.back().exit;
            if (!(t < rc.tmax))
              break;
            ts.push_back(t);
          }
          for (float tq : ts)
          {
            queries.push_back({ rc.ray.origin, tq, rc.ray.direction, rc.tmax });
            rayOf.push_back(rays.size() - 1);
          }
        }
        const auto t0 = std::chrono::steady_clock::now();
        const auto gpu = Runner->runLeaves(queries, k, gridMax, margin, 0.0f, v.layout);
        LeafStats s;
        s.gpuSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        for (std::size_t q = 0; q < queries.size(); ++q)
        {
          const RayCase& rc = rays[rayOf[q]];
          const float t = queries[q].t;
          std::vector<Interval> ref = brute(rc, t);
          const bool full = static_cast<int>(ref.size()) >= k;
          if (full)
            ref.resize(static_cast<std::size_t>(k));
          std::vector<Interval> merged = ref;
          mergeIntervals(merged, 0.0f);
          ++s.queries;
          s.full += full;
          s.leaves += static_cast<long>(ref.size());
          s.intervals += static_cast<long>(merged.size());
          s.gpuNodes += static_cast<unsigned long long>(gpu[q].nodes);
          const std::string why = compareLeaves(gpu[q], k, ref, full, merged, -1, ls, rc, t, s);
          if (!why.empty() && ++s.mismatches <= 10)
            ADD_FAILURE() << c.name << " (widened, margin " << margin << ") K=" << k << " layout "
                          << v.layout << ": "
                          << describe(rc, t) << "\n  " << why << "\n  brute force "
                          << ref.size() << ":" << show(ref) << "\n  GLSL "
                          << gpu[q].found << ":" << show(gpu[q].leaves);
        }
        s.rays = static_cast<long>(rays.size());
        all.add(s);
      }
      char what[80];
      std::snprintf(what, sizeof(what), "first leaves widened K=%d margin=%g layout %d", k,
        double(margin), v.layout);
      all.print(what);
      EXPECT_EQ(all.mismatches, 0) << what;
      EXPECT_GT(all.full, all.queries / (k == 16 ? 100 : 20)) << what;
      // ties in array order, as the brute force's stable sort
      EXPECT_EQ(all.ties, 0) << what;
      total.add(all);
    }
  }
  EXPECT_GT(total.leaves, total.queries);
}
