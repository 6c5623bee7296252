// SPDX-License-Identifier: BSD-3-Clause
#include "RayTraversal.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace bvhv
{

bool intersectBox(const Ray& ray, glm::vec3 lo, glm::vec3 hi, float tmin, float tmax, Interval& out)
{
  float enter = tmin;
  float exit = tmax;
  for (int a = 0; a < 3; ++a)
  {
    const float o = ray.origin[a];
    const float d = ray.direction[a];
    if (lo[a] > hi[a])
    {
      return false; // an inverted box is empty (the shader's rule too)
    }
    if (d == 0.0f)
    {
      if (o < lo[a] || o > hi[a])
      {
        return false;
      }
      continue;
    }
    const float inv = 1.0f / d;
    const float t0 = (lo[a] - o) * inv;
    const float t1 = (hi[a] - o) * inv;
    enter = std::max(enter, std::min(t0, t1));
    exit = std::min(exit, std::max(t0, t1));
  }
  out = { enter, exit };
  return enter < exit;
}

namespace
{

inline void nodeBounds(const GpuBvhNode& n, glm::vec3& lo, glm::vec3& hi)
{
  lo = glm::vec3(float(n.lo[0]), float(n.lo[1]), float(n.lo[2]));
  hi = glm::vec3(float(n.hi[0]), float(n.hi[1]), float(n.hi[2]));
}

} // namespace

bool nextInterval(const LinearBvh& bvh, const Ray& ray, float t, float tmax, Interval& out,
  TraversalCounters* counters)
{
  if (bvh.nodes.empty())
  {
    return false;
  }
  if (counters)
  {
    counters->queries++;
  }
  glm::vec3 lo, hi;
  Interval hit{ 0.0f, 0.0f };
  nodeBounds(bvh.nodes[0], lo, hi);
  if (!intersectBox(ray, lo, hi, t, tmax, hit))
  {
    return false;
  }
  float best = std::numeric_limits<float>::infinity();
  bool found = false;
  // Entries: node index and its enter time; children are pushed far first.
  // A binary tree needs kMaxBvhDepth + 1 entries, a collapsed one more.
  struct Entry
  {
    unsigned node;
    float enter;
  };
  std::vector<Entry> stack;
  stack.reserve(kMaxBvhDepth + 1);
  stack.push_back({ 0u, hit.enter });
  std::vector<Entry> kids;
  while (!stack.empty())
  {
    const Entry e = stack.back();
    stack.pop_back();
    const unsigned index = e.node;
    if (e.enter >= best)
    {
      continue; // entered no earlier than the best leaf so far
    }
    const GpuBvhNode& node = bvh.nodes[index];
    if (counters)
    {
      counters->nodesVisited++;
    }
    if (node.link == kLeafLink)
    {
      // The node was tested before it was pushed; recompute its interval.
      nodeBounds(node, lo, hi);
      intersectBox(ray, lo, hi, t, tmax, hit);
      best = hit.enter;
      out = hit;
      found = true;
      continue;
    }
    // The children (two in a binary tree; collapseForArrayWalk's have more),
    // the entered ones pushed farther first so the nearest is popped next,
    // ties in array order (the GLSL bvhNextInterval's rule for two).
    kids.clear();
    for (unsigned c = index + 1; c < node.payload; c = bvh.nodes[c].payload)
    {
      Interval ci;
      nodeBounds(bvh.nodes[c], lo, hi);
      if (intersectBox(ray, lo, hi, t, tmax, ci) && ci.enter < best)
      {
        kids.push_back({ c, ci.enter });
      }
    }
    std::sort(kids.begin(), kids.end(), [](const Entry& a, const Entry& b) {
      return a.enter > b.enter || (a.enter == b.enter && a.node > b.node);
    });
    stack.insert(stack.end(), kids.begin(), kids.end());
  }
  return found;
}

std::vector<Interval> activeIntervals(
  const LinearBvh& bvh, const Ray& ray, float tmin, float tmax, TraversalCounters* counters)
{
  std::vector<Interval> out;
  float t = tmin;
  Interval iv;
  while (t < tmax && nextInterval(bvh, ray, t, tmax, iv, counters))
  {
    if (!out.empty() && iv.enter <= out.back().exit)
    {
      out.back().exit = std::max(out.back().exit, iv.exit);
    }
    else
    {
      out.push_back(iv);
    }
    t = iv.exit; // > previous t, so the loop ends
  }
  return out;
}

std::vector<Interval> bruteForceIntervals(
  const std::vector<VoxelBox>& boxes, const Ray& ray, float tmin, float tmax)
{
  std::vector<Interval> hits;
  for (const VoxelBox& b : boxes)
  {
    Interval iv;
    if (intersectBox(ray, glm::vec3(b.lo), glm::vec3(b.hi), tmin, tmax, iv))
    {
      hits.push_back(iv);
    }
  }
  std::sort(hits.begin(), hits.end(), [](const Interval& a, const Interval& b) {
    return a.enter < b.enter || (a.enter == b.enter && a.exit < b.exit);
  });
  std::vector<Interval> out;
  for (const Interval& iv : hits)
  {
    if (!out.empty() && iv.enter <= out.back().exit)
    {
      out.back().exit = std::max(out.back().exit, iv.exit);
    }
    else
    {
      out.push_back(iv);
    }
  }
  return out;
}

bool firstLeaves(const LinearBvh& bvh, const Ray& ray, float t, float tmax, int k,
  std::vector<Interval>& out, TraversalCounters* counters)
{
  out.clear();
  if (bvh.nodes.empty() || k <= 0)
  {
    return false;
  }
  if (counters)
  {
    counters->queries++;
  }
  const auto kthEnter = [&]() {
    return static_cast<int>(out.size()) == k ? out.back().enter
                                             : std::numeric_limits<float>::infinity();
  };
  glm::vec3 lo, hi;
  Interval hit{ 0.0f, 0.0f };
  std::uint32_t i = 0;
  const std::uint32_t end = bvh.nodes[0].payload;
  while (i != end)
  {
    const GpuBvhNode& node = bvh.nodes[i];
    if (counters)
    {
      counters->nodesVisited++;
    }
    nodeBounds(node, lo, hi);
    const bool entered = intersectBox(ray, lo, hi, t, tmax, hit) && hit.enter < kthEnter();
    if (entered && node.link == kLeafLink)
    {
      // Insert by enter; a full list drops its last entry.
      auto at = std::upper_bound(out.begin(), out.end(), hit.enter,
        [](float e, const Interval& iv) { return e < iv.enter; });
      out.insert(at, hit);
      if (static_cast<int>(out.size()) > k)
      {
        out.pop_back();
      }
    }
    i = (entered && node.link != kLeafLink) ? i + 1 : node.payload;
  }
  return static_cast<int>(out.size()) == k;
}

void mergeIntervals(std::vector<Interval>& intervals, float gap)
{
  if (intervals.empty())
  {
    return;
  }
  std::size_t n = 0;
  for (std::size_t i = 1; i < intervals.size(); ++i)
  {
    if (intervals[i].enter <= intervals[n].exit + gap)
    {
      intervals[n].exit = std::max(intervals[n].exit, intervals[i].exit);
    }
    else
    {
      intervals[++n] = intervals[i];
    }
  }
  intervals.resize(n + 1);
}

} // namespace bvhv
