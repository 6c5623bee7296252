// SPDX-License-Identifier: BSD-3-Clause
// bvhv_walk_order [opacity start, fraction of the range; default 0.15]
// CPU prediction for the GPU (issue 7): BVH nodes a ray visits in the
// shader's first-K walk (RayTraversal firstLeaves: stackless, array order)
// against a near-child-first walk with a stack that finds the same K leaves,
// on the real volumes, 4^3 and 8^3 regions, 4 orbit views x 128^2
// perspective rays. Results: Testing/Benchmarks/results/gpu-opt-notes-2026-12-18.md.
#include "EmptySpaceSkipper.h"
#include "RayTraversal.h"
#include "TestVolumes.h"
#include <glm/glm.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
using namespace bvhv;

static void nb(const GpuBvhNode& n, glm::vec3& lo, glm::vec3& hi)
{
  lo = glm::vec3(n.lo[0], n.lo[1], n.lo[2]);
  hi = glm::vec3(n.hi[0], n.hi[1], n.hi[2]);
}

static int ordered(const LinearBvh& bvh, const Ray& ray, float t, float tmax, int k,
  std::vector<Interval>& out, unsigned long long& visited)
{
  out.clear();
  auto kth = [&]() { return (int)out.size() == k ? out.back().enter : std::numeric_limits<float>::infinity(); };
  struct E { std::uint32_t n; float t; };
  E stack[80];
  int top = 0;
  glm::vec3 lo, hi;
  Interval h;
  nb(bvh.nodes[0], lo, hi);
  if (!intersectBox(ray, lo, hi, t, tmax, h)) { visited++; return 0; }
  stack[top++] = { 0u, h.enter };
  while (top > 0)
  {
    E e = stack[--top];
    if (e.t >= kth()) continue;
    visited++;
    const GpuBvhNode& node = bvh.nodes[e.n];
    if (node.link == kLeafLink)
    {
      nb(node, lo, hi);
      intersectBox(ray, lo, hi, t, tmax, h);
      auto at = std::upper_bound(out.begin(), out.end(), h.enter, [](float x, const Interval& iv) { return x < iv.enter; });
      out.insert(at, h);
      if ((int)out.size() > k) out.pop_back();
      continue;
    }
    std::uint32_t c[2] = { e.n + 1, node.link };
    Interval hc[2];
    bool ok[2];
    for (int j = 0; j < 2; ++j)
    {
      nb(bvh.nodes[c[j]], lo, hi);
      ok[j] = intersectBox(ray, lo, hi, t, tmax, hc[j]) && hc[j].enter < kth();
    }
    // children tests counted as part of the visit (2 node reads)
    if (ok[0] && ok[1])
    {
      int nearI = hc[1].enter < hc[0].enter ? 1 : 0;
      stack[top++] = { c[1 - nearI], hc[1 - nearI].enter };
      stack[top++] = { c[nearI], hc[nearI].enter };
    }
    else if (ok[0]) stack[top++] = { c[0], hc[0].enter };
    else if (ok[1]) stack[top++] = { c[1], hc[1].enter };
  }
  return (int)out.size();
}

int main(int argc, char** argv)
{
  const char* names[] = { "cthead", "stent", "frog", "ch2better", "lung1" };
  int K = 16;
  for (const char* name : names)
  {
    test::OwnedVolume vol = test::loadVolume(name);
    const double lo = vol.scalarMin, hi = vol.scalarMax;
    const double t0 = lo + (argc > 1 ? std::atof(argv[1]) : 0.15) * (hi - lo);
    OpacityTable table = samplePiecewiseLinear({ { t0, 0.0 }, { t0 + 0.1 * (hi - lo), 0.8 } }, lo, hi, 1024);
    for (int rs : { 4, 8 })
    {
      RegionGridConfig gc;
      gc.regionSize = glm::ivec3(rs);
      EmptySpaceSkipper skip;
      skip.setRegionGrid(RegionGrid::build(vol.view, gc));
      ActivityParams params;
      params.transfers.push_back({ 0, table });
      skip.update(params, ClusteringConfig());
      const LinearBvh& bvh = skip.bvh();
      glm::vec3 d = glm::vec3(vol.view.dims) - 1.0f;
      glm::vec3 c = 0.5f * d;
      float R = 0.5f * glm::length(d);
      unsigned long long va = 0, vo = 0, rays = 0, leavesA = 0, leavesO = 0, mism = 0;
      const int N = 128;
      for (int view = 0; view < 4; ++view)
      {
        float az = view * 3.14159f / 2 + 0.3f, el = 0.35f;
        glm::vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        // camera on z-up sphere at distance 3.7R (30 deg view angle)
        glm::vec3 eye = c - dir * (R / std::sin(0.2618f));
        glm::vec3 up(0, 0, 1);
        glm::vec3 right = glm::normalize(glm::cross(dir, up));
        glm::vec3 u = glm::cross(right, dir);
        for (int py = 0; py < N; ++py)
          for (int px = 0; px < N; ++px)
          {
            float sx = (2.0f * (px + 0.5f) / N - 1.0f) * std::tan(0.2618f);
            float sy = (2.0f * (py + 0.5f) / N - 1.0f) * std::tan(0.2618f);
            glm::vec3 rd = glm::normalize(dir + sx * right + sy * u) * 0.5f;
            Ray ray{ eye, rd };
            Interval h;
            if (!intersectBox(ray, glm::vec3(-0.5f), d + 0.5f, 0.0f, 1e30f, h)) continue;
            rays++;
            TraversalCounters tc;
            std::vector<Interval> a, o;
            firstLeaves(bvh, ray, h.enter, h.exit, K, a, &tc);
            va += tc.nodesVisited;
            ordered(bvh, ray, h.enter, h.exit, K, o, vo);
            leavesA += a.size();
            leavesO += o.size();
            mism += a.size() != o.size();
          }
      }
      std::printf("%-10s r%d boxes %zu nodes %zu rays %llu: array-order %.1f nodes/ray, ordered %.1f nodes/ray (x%.2f); leaves/ray %.2f vs %.2f, count mismatches %llu\n",
        name, rs, skip.boxes().size(), bvh.nodes.size(), rays, double(va) / rays, double(vo) / rays, double(va) / std::max(1ull, vo),
        double(leavesA) / rays, double(leavesO) / rays, mism);
      std::fflush(stdout);
    }
  }
}
