// SPDX-License-Identifier: BSD-3-Clause
// bvhNextInterval, the shader's one-interval query (GlslBvhQueryFixture.h
// says what the tests share):
// - NextIntervalEqualsCpu: bvhNextInterval at t = tmin, at every exit of the
//   CPU's interval chain, and at random t, equals nextInterval (same hit or
//   miss, enter/exit within 1e-4 * max(1, |t|), same node count);
// - IntervalChainEqualsCpu: the shader itself iterates the chain as the ray
//   caster does (t = exit after each interval): same count, first enter,
//   last exit, total nodes visited;
// - WidenedBoundsEqualBruteForce: with in_bvhGridMax = dims - 1 and
//   in_bvhMargin = 0.01, the first-entered widened leaf of a brute-force
//   search over widened float bounds.
#include "GlslBvhQueryFixture.h"

#include "RayTraversal.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace bvhv;
using namespace bvhv::glsl;

namespace
{

struct Stats
{
  long rays = 0;
  long queries = 0;
  long hits = 0;
  long mismatches = 0;
  long nodeCountDiffs = 0;
  long ties = 0; // exit differs but equals the exit of another leaf entered at the same t
  double maxEnter = 0.0;
  double maxExit = 0.0;
  unsigned long long gpuNodes = 0;
  double gpuSeconds = 0.0;

  void print(const char* what) const
  {
    std::printf("[%s] rays tested %ld, queries %ld (%ld hits), mismatches %ld, "
                "max |enter diff| %.3g, max |exit diff| %.3g, node-count diffs %ld, "
                "tie-broken exits %ld, %.1f nodes/query, GPU %.2f s\n",
      what, this->rays, this->queries, this->hits, this->mismatches, this->maxEnter,
      this->maxExit, this->nodeCountDiffs, this->ties,
      double(this->gpuNodes) / double(std::max(1L, this->queries)), this->gpuSeconds);
  }
};

} // namespace

TEST_F(GlslBvhQuery, NextIntervalEqualsCpu)
{
  Stats all;
  for (const BvhCase& c : Cases)
  {
    if (c.collapsed)
      continue; // bvhNextInterval reads binary trees only
    ASSERT_FALSE(c.bvh.empty()) << c.name;
    Runner->setBvh(c.bvh, c.texWidth);
    const std::vector<Leaf> ls = leaves(c.bvh, kNoGridMax, 0.0f);
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<RayCase> rays;
    std::vector<GlslRunner::Query> queries;
    std::vector<std::size_t> rayOf;
    for (int r = 0; r < kRaysPerCase; ++r)
    {
      const RayCase rc = makeRay(r, rng, c);
      rays.push_back(rc);
      // t = tmin, then every exit of the CPU's chain, then a few random t.
      std::vector<float> ts{ rc.tmin };
      float t = rc.tmin;
      Interval iv{ 0.0f, 0.0f };
      while (t < rc.tmax && ts.size() < 400 && nextInterval(c.bvh, rc.ray, t, rc.tmax, iv))
      {
        t = iv.exit;
        ts.push_back(t);
      }
      const float hiT = std::min(rc.tmax, std::max(rc.tmin, t) + 5.0f);
      for (int k = 0; k < 3; ++k)
        ts.push_back(glm::mix(rc.tmin < -100.0f ? -100.0f : rc.tmin, hiT, u(rng)));
      for (float tq : ts)
      {
        queries.push_back({ rc.ray.origin, tq, rc.ray.direction, rc.tmax });
        rayOf.push_back(rays.size() - 1);
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto gpu = Runner->run(queries, 0, kNoGridMax, 0.0f);
    all.gpuSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The one-texel node layout (its right child read from the left child's
    // skip index) and layout 3 (float bounds from the host) answer every
    // query exactly as the two-texel one.
    for (const int layout : { 1, 3 })
    {
      const auto gpu1 = Runner->run(queries, 0, kNoGridMax, 0.0f, layout);
      long layoutDiffs = 0;
      for (std::size_t q = 0; q < queries.size(); ++q)
      {
        const GlslRunner::Answer& a = gpu[q];
        const GlslRunner::Answer& b = gpu1[q];
        if (a.found != b.found || a.enter != b.enter || a.exit != b.exit || a.nodes != b.nodes)
        {
          if (++layoutDiffs <= 5)
            ADD_FAILURE() << c.name << " layout " << layout << " differs at query " << q
                          << ": found " << b.found << " [" << b.enter << ", " << b.exit
                          << "] nodes " << b.nodes << " vs " << a.found << " [" << a.enter
                          << ", " << a.exit << "] nodes " << a.nodes;
        }
      }
      EXPECT_EQ(layoutDiffs, 0) << c.name << " layout " << layout;
    }
    Stats s;
    for (std::size_t q = 0; q < queries.size(); ++q)
    {
      const RayCase& rc = rays[rayOf[q]];
      const float t = queries[q].t;
      Interval ref{ 0.0f, 0.0f };
      TraversalCounters counters;
      const bool found = nextInterval(c.bvh, rc.ray, t, rc.tmax, ref, &counters);
      const GlslRunner::Answer& g = gpu[q];
      ++s.queries;
      s.gpuNodes += static_cast<unsigned long long>(g.nodes);
      if (double(g.nodes) != double(counters.nodesVisited))
        ++s.nodeCountDiffs;
      bool bad = (g.found != 0.0f) != found;
      if (!bad && found)
      {
        ++s.hits;
        const double de = std::fabs(double(g.enter) - ref.enter);
        const double dx = std::fabs(double(g.exit) - ref.exit);
        s.maxEnter = std::max(s.maxEnter, de);
        bad = de > tolerance(ref.enter);
        if (!bad && dx > tolerance(ref.exit))
        {
          // Another leaf entered at the same t (the shader broke the tie
          // differently after a rounding difference) is still a right answer.
          if (leafExplains(ls, rc, t, g.enter, g.exit))
            ++s.ties;
          else
            bad = true;
        }
        else
          s.maxExit = std::max(s.maxExit, dx);
      }
      if (bad)
      {
        if (++s.mismatches <= 10)
          ADD_FAILURE() << c.name << ": " << describe(rc, t) << "\n  CPU found=" << found
                        << " [" << ref.enter << ", " << ref.exit << "] nodes "
                        << counters.nodesVisited << "\n  GLSL found=" << g.found << " ["
                        << g.enter << ", " << g.exit << "] nodes " << g.nodes;
      }
    }
    s.rays = static_cast<long>(rays.size());
    std::printf("  %-40s %5zu nodes: %ld queries, %ld hits, %ld mismatches, %ld node-count diffs\n",
      c.name.c_str(), c.bvh.nodes.size(), s.queries, s.hits, s.mismatches, s.nodeCountDiffs);
    all.rays += s.rays;
    all.queries += s.queries;
    all.hits += s.hits;
    all.mismatches += s.mismatches;
    all.nodeCountDiffs += s.nodeCountDiffs;
    all.ties += s.ties;
    all.gpuNodes += s.gpuNodes;
    all.maxEnter = std::max(all.maxEnter, s.maxEnter);
    all.maxExit = std::max(all.maxExit, s.maxExit);
  }
  all.print("nextInterval");
  EXPECT_EQ(all.mismatches, 0);
  // The traversal is the CPU's step for step (same pruning, same push order),
  // and llvmpipe's float division is exact, so every query visits the same
  // nodes: this catches changes that keep the answer but not the traversal.
  EXPECT_EQ(all.nodeCountDiffs, 0);
  EXPECT_EQ(all.ties, 0);
  EXPECT_GT(all.hits, all.queries / 2); // the rays do hit boxes
  EXPECT_GE(all.rays, 5000);
}

TEST_F(GlslBvhQuery, IntervalChainEqualsCpu)
{
  Stats all;
  long intervals = 0;
  for (const BvhCase& c : Cases)
  {
    if (c.collapsed)
      continue; // bvhNextInterval reads binary trees only
    Runner->setBvh(c.bvh, c.texWidth);
    std::mt19937 rng(7);
    std::vector<RayCase> rays;
    std::vector<GlslRunner::Query> queries;
    for (int r = 0; r < kRaysPerCase; ++r)
    {
      rays.push_back(makeRay(r, rng, c));
      queries.push_back({ rays.back().ray.origin, rays.back().tmin, rays.back().ray.direction,
        rays.back().tmax });
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto gpu = Runner->run(queries, 1, kNoGridMax, 0.0f);
    all.gpuSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t i = 0; i < rays.size(); ++i)
    {
      const RayCase& rc = rays[i];
      // the same loop on the CPU
      float t = rc.tmin, first = 0.0f, last = 0.0f;
      int n = 0;
      Interval iv{ 0.0f, 0.0f };
      TraversalCounters counters;
      while (t < rc.tmax && nextInterval(c.bvh, rc.ray, t, rc.tmax, iv, &counters))
      {
        if (n == 0)
          first = iv.enter;
        last = iv.exit;
        ++n;
        t = iv.exit;
      }
      // activeIntervals merges the same chain; its ends are the chain's ends
      const auto merged = activeIntervals(c.bvh, rc.ray, rc.tmin, rc.tmax);
      ASSERT_EQ(merged.empty(), n == 0);
      if (n)
      {
        ASSERT_EQ(merged.front().enter, first);
        ASSERT_EQ(merged.back().exit, last);
      }
      const GlslRunner::Answer& g = gpu[i];
      ++all.queries;
      ++all.rays;
      intervals += n;
      all.gpuNodes += static_cast<unsigned long long>(g.nodes);
      if (double(g.nodes) != double(counters.nodesVisited))
        ++all.nodeCountDiffs;
      bool bad = g.found != float(n);
      if (!bad && n)
      {
        ++all.hits;
        const double de = std::fabs(double(g.enter) - first);
        const double dx = std::fabs(double(g.exit) - last);
        all.maxEnter = std::max(all.maxEnter, de);
        all.maxExit = std::max(all.maxExit, dx);
        bad = de > tolerance(first) || dx > tolerance(last);
      }
      if (bad && ++all.mismatches <= 10)
        ADD_FAILURE() << c.name << ": " << describe(rc, rc.tmin) << "\n  CPU " << n
                      << " intervals, first enter " << first << ", last exit " << last
                      << "\n  GLSL " << g.found << " intervals, first enter " << g.enter
                      << ", last exit " << g.exit;
    }
  }
  all.print("interval chain");
  std::printf("  %ld intervals in all\n", intervals);
  EXPECT_EQ(all.mismatches, 0);
  EXPECT_EQ(all.nodeCountDiffs, 0);
  EXPECT_GT(intervals, all.rays);
}

TEST_F(GlslBvhQuery, WidenedBoundsEqualBruteForce)
{
  const float margin = 0.01f;
  Stats all;
  for (const BvhCase& c : Cases)
  {
    if (c.collapsed)
      continue; // bvhNextInterval reads binary trees only
    const glm::vec3 gridMax = glm::vec3(c.dims - 1);
    Runner->setBvh(c.bvh, c.texWidth);
    const std::vector<Leaf> ls = leaves(c.bvh, gridMax, margin);
    auto bruteNext = [&](const RayCase& rc, float t, Interval& best) {
      bool found = false;
      for (const Leaf& l : ls)
      {
        Interval iv{ 0.0f, 0.0f };
        if (intersectBox(rc.ray, l.lo, l.hi, t, rc.tmax, iv) && (!found || iv.enter < best.enter))
        {
          best = iv;
          found = true;
        }
      }
      return found;
    };
    std::mt19937 rng(31);
    std::vector<RayCase> rays;
    std::vector<GlslRunner::Query> queries;
    std::vector<std::size_t> rayOf;
    const int nRays = kRaysPerCase / 2;
    for (int r = 0; r < nRays; ++r)
    {
      RayCase rc = makeRay(r, rng, c);
      if (r % 5 == 0)
      {
        // just outside a grid face, where widening differs most
        const int a = r % 3;
        rc.ray.origin[a] = (r / 5) % 2 ? -1.0f - 0.5f * margin : gridMax[a] + 1.0f + 0.5f * margin;
      }
      rays.push_back(rc);
      std::vector<float> ts{ rc.tmin };
      float t = rc.tmin;
      Interval iv{ 0.0f, 0.0f };
      while (t < rc.tmax && ts.size() < 200 && bruteNext(rc, t, iv))
      {
        t = iv.exit;
        ts.push_back(t);
      }
      for (float tq : ts)
      {
        queries.push_back({ rc.ray.origin, tq, rc.ray.direction, rc.tmax });
        rayOf.push_back(rays.size() - 1);
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto gpu = Runner->run(queries, 0, gridMax, margin);
    all.gpuSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t q = 0; q < queries.size(); ++q)
    {
      const RayCase& rc = rays[rayOf[q]];
      const float t = queries[q].t;
      Interval ref{ 0.0f, 0.0f };
      const bool found = bruteNext(rc, t, ref);
      const GlslRunner::Answer& g = gpu[q];
      ++all.queries;
      all.gpuNodes += static_cast<unsigned long long>(g.nodes);
      bool bad = (g.found != 0.0f) != found;
      if (!bad && found)
      {
        ++all.hits;
        const double de = std::fabs(double(g.enter) - ref.enter);
        all.maxEnter = std::max(all.maxEnter, de);
        bad = de > tolerance(ref.enter);
        const double dx = std::fabs(double(g.exit) - ref.exit);
        if (!bad && dx > tolerance(ref.exit))
        {
          // ties on enter: any leaf entered then is the traversal's pick
          if (leafExplains(ls, rc, t, g.enter, g.exit))
            ++all.ties;
          else
            bad = true;
        }
        else
          all.maxExit = std::max(all.maxExit, dx);
      }
      if (bad && ++all.mismatches <= 10)
        ADD_FAILURE() << c.name << " (widened): " << describe(rc, t) << "\n  brute force found="
                      << found << " [" << ref.enter << ", " << ref.exit << "]\n  GLSL found="
                      << g.found << " [" << g.enter << ", " << g.exit << "]";
    }
    all.rays += static_cast<long>(rays.size());
  }
  all.print("widened");
  EXPECT_EQ(all.mismatches, 0);
  EXPECT_GT(all.hits, all.queries / 2);
}
