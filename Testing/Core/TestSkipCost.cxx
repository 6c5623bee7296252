// SPDX-License-Identifier: BSD-3-Clause
// The CPU counts of the shader's skipping loop (Module/SkipCost.h) against
// brute force: samples are the integer steps inside the merged box
// intervals up to the ray's end; rayEnd against the closed form on a
// constant volume; the region-size chooser's pick is the argmin of its own
// costs and follows the node weight.
#include "Bvh.h"
#include "LinearBvh.h"
#include "SkipCost.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace bvhv;

namespace
{

LinearBvh randomBoxes(std::mt19937& rng, int n, std::vector<VoxelBox>& boxes)
{
  std::uniform_int_distribution<int> pos(0, 60), len(0, 9);
  boxes.clear();
  for (int i = 0; i < n; ++i)
  {
    VoxelBox b;
    b.lo = glm::ivec3(pos(rng), pos(rng), pos(rng));
    b.hi = b.lo + glm::ivec3(len(rng), len(rng), len(rng));
    boxes.push_back(b);
  }
  return linearize(buildBvh(boxes));
}

Ray randomRay(std::mt19937& rng)
{
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), p(-5.0f, 75.0f);
  Ray r;
  r.origin = glm::vec3(p(rng), p(rng), p(rng));
  r.direction = 0.5f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + 1e-3f);
  return r;
}

} // namespace

TEST(SkipCost, OneQuerySamplesEqualBruteForce)
{
  std::mt19937 rng(7);
  std::vector<VoxelBox> boxes;
  for (int scene = 0; scene < 20; ++scene)
  {
    const LinearBvh bvh = randomBoxes(rng, 1 + scene * 3, boxes);
    for (int i = 0; i < 200; ++i)
    {
      const Ray ray = randomRay(rng);
      const float last = 300.0f;
      const float end = (i % 3 == 0) ? 80.0f : last;
      SkipLoopConfig c;
      c.k = 1 << 20; // every leaf in the first query
      const SkipCounts got = walkLikeTheShader(bvh, ray, last, end, c);
      ASSERT_EQ(got.samples, test::bruteSkipSamples(boxes, ray, last, end, c.mergeGap))
        << "scene " << scene << " ray " << i;
      ASSERT_EQ(got.queries, 1.0);
      ASSERT_GE(got.nodes, 1.0);
    }
  }
}

TEST(SkipCost, ShortListsNeverDropABoxStep)
{
  // With K leaves per query and re-queries, merging cannot reach across two
  // lists: the samples lie between the unmerged and the merged brute force.
  // Without in-loop requery the rest of the ray is sampled: never fewer.
  std::mt19937 rng(11);
  std::vector<VoxelBox> boxes;
  for (int scene = 0; scene < 20; ++scene)
  {
    const LinearBvh bvh = randomBoxes(rng, 5 + scene * 4, boxes);
    for (int i = 0; i < 200; ++i)
    {
      const Ray ray = randomRay(rng);
      const float last = 300.0f, end = last;
      for (int k : { 1, 2, 4 })
      {
        SkipLoopConfig c;
        c.k = k;
        const SkipCounts re = walkLikeTheShader(bvh, ray, last, end, c);
        const double lo = test::bruteSkipSamples(boxes, ray, last, end, 0.0f);
        const double hi = test::bruteSkipSamples(boxes, ray, last, end, c.mergeGap);
        ASSERT_GE(re.samples, lo) << "k " << k;
        ASSERT_LE(re.samples, hi) << "k " << k;
        c.inLoopRequery = false;
        const SkipCounts once = walkLikeTheShader(bvh, ray, last, end, c);
        ASSERT_GE(once.samples, lo) << "k " << k;
        ASSERT_EQ(once.queries, 1.0);
        ASSERT_LE(once.nodes, re.nodes);
      }
    }
  }
}

TEST(SkipCost, RayEndOnAConstantVolume)
{
  // Opacity a per sample: after n + 1 samples 1 - (1 - a)^(n + 1), so the
  // ray ends at the first n where that passes 1 - 1/255.
  std::vector<float> v(16 * 16 * 16, 100.0f);
  const VolumeView view = test::floatView(v, glm::ivec3(16));
  for (float a : { 0.01f, 0.05f, 0.3f, 0.9f })
  {
    OpacityTable t;
    t.values.assign(64, a);
    t.rangeMin = 0.0;
    t.rangeMax = 255.0;
    const Ray ray{ glm::vec3(0.0f, 7.0f, 7.0f), glm::vec3(0.05f, 0.0f, 0.0f) };
    float alpha = 0.0f;
    float expect = 300.0f;
    for (int n = 0; n <= 300; ++n)
    {
      alpha += (1.0f - alpha) * a;
      if (alpha > kTerminationOpacity)
      {
        expect = float(n);
        break;
      }
    }
    EXPECT_EQ(rayEnd(view, t, ray, 300.0f), expect) << a;
  }
  OpacityTable none;
  none.values.assign(64, 0.0f);
  const Ray ray{ glm::vec3(0.0f, 7.0f, 7.0f), glm::vec3(0.05f, 0.0f, 0.0f) };
  EXPECT_EQ(rayEnd(view, none, ray, 300.0f), 300.0f);
}

TEST(SkipCost, ChooserPicksItsCheapestAndFollowsTheWeight)
{
  std::mt19937 rng(3);
  const glm::ivec3 dims(48, 40, 36);
  std::vector<float> v = test::blobVolume(dims, rng, 4);
  const VolumeView view = test::floatView(v, dims);
  ActivityParams params;
  params.transfers.push_back({ 0, conservativeTable({ { 0.0, 0.0 }, { 150.0, 0.0 }, { 255.0, 0.5 } },
                                     true, 0.0, 255.0, 1024) });
  std::vector<CostRay> rays;
  for (int i = 0; i < 400; ++i)
  {
    CostRay r;
    r.ray = randomRay(rng);
    r.last = 200.0f;
    rays.push_back(r);
  }
  // Without a table (no early termination) every ray runs to its last step;
  // with one it may stop before.
  OpacityTable opaque;
  opaque.values.assign(64, 0.5f);
  opaque.rangeMin = 0.0;
  opaque.rangeMax = 255.0;
  computeRayEnds(view, &opaque, rays);
  int stopped = 0;
  for (const CostRay& r : rays)
  {
    EXPECT_LE(r.end, r.last);
    stopped += r.end < r.last ? 1 : 0;
  }
  EXPECT_GT(stopped, 0);
  computeRayEnds(view, nullptr, rays);
  for (const CostRay& r : rays)
  {
    EXPECT_EQ(r.end, r.last);
  }
  RegionSizeChooser chooser;
  double samplesAt[64] = {}, nodesAt[64] = {};
  for (double w : { 0.0, 1.24, 1e6 })
  {
    RegionChoiceConfig config;
    config.nodeWeight = w;
    const RegionChoice c = chooser.choose(view, params, rays, config);
    ASSERT_EQ(c.candidates.size(), 4u);
    double best = 1e300;
    int bestSize = 0;
    for (const auto& cand : c.candidates)
    {
      EXPECT_DOUBLE_EQ(cand.cost, cand.counts.samples + w * cand.counts.nodes);
      EXPECT_EQ(cand.tight, tightBoxesApply(dims, cand.size));
      if (cand.cost < best)
      {
        best = cand.cost;
        bestSize = cand.size;
      }
      samplesAt[cand.size] = cand.counts.samples;
      nodesAt[cand.size] = cand.counts.nodes;
    }
    EXPECT_EQ(c.size, bestSize) << w;
  }
  // Smaller regions: tighter boxes, fewer samples; larger: fewer nodes.
  EXPECT_LT(samplesAt[4], samplesAt[32]);
  EXPECT_GT(nodesAt[4], nodesAt[32]);
  // The candidates' grids are the grids the renderer would build (it takes
  // the chosen one instead of building it again).
  for (int size : { 4, 8, 16, 32 })
  {
    const int gridSize = tightBoxesApply(dims, size) ? size / 2 : size;
    const RegionGrid* held = chooser.grid(gridSize, 1);
    ASSERT_NE(held, nullptr) << size;
    RegionGridConfig gc;
    gc.regionSize = glm::ivec3(gridSize);
    const RegionGrid built = RegionGrid::build(view, gc);
    EXPECT_EQ(held->regionCounts(), built.regionCounts());
    EXPECT_EQ(held->ranges(), built.ranges()) << size;
  }
  EXPECT_EQ(chooser.grid(3, 1), nullptr);
  EXPECT_EQ(chooser.grid(4, 2), nullptr); // another apron
  EXPECT_GT(chooser.memoryBytes(), 0u);
  chooser.reset();
  EXPECT_EQ(chooser.memoryBytes(), 0u);
  EXPECT_EQ(chooser.grid(4, 1), nullptr);
}

TEST(SkipCost, ChooserCountsAreEachCandidatesOwn)
{
  // A volume whose half-edge grid at 4^3 passes kTightRegionLimit: 4^3
  // runs plain on the 4^3 grid and 8^3 tight on the same grid, one shared
  // skipper. Each candidate's counts must be those of its own boxes (a
  // skipper of its own), and the ends the chooser sets (marching inside the
  // first candidate's boxes) those of the full march.
  const glm::ivec3 dims(330, 330, 160);
  ASSERT_FALSE(tightBoxesApply(dims, 4));
  ASSERT_TRUE(tightBoxesApply(dims, 8));
  std::mt19937 rng(11);
  std::vector<float> v = test::blobVolume(dims, rng, 5);
  const VolumeView view = test::floatView(v, dims);
  const std::vector<std::pair<double, double>> f = { { 0.0, 0.0 }, { 150.0, 0.0 }, { 255.0, 0.3 } };
  ActivityParams params;
  params.transfers.push_back({ 0, conservativeTable(f, true, 0.0, 255.0, 1024) });
  const OpacityTable shown = samplePiecewiseLinear(f, 0.0, 255.0, 1024);
  std::vector<CostRay> rays;
  for (int i = 0; i < 300; ++i)
  {
    CostRay r;
    Interval box;
    if (!test::rayThroughVolume(rng, dims, r.ray, box))
    {
      continue;
    }
    r.ray.origin += box.enter * r.ray.direction;
    r.last = std::floor(box.exit - box.enter);
    rays.push_back(r);
  }
  std::vector<CostRay> marched = rays;
  computeRayEnds(view, &shown, marched);
  RegionChoiceConfig config;
  config.candidates = { 4, 8, 16 };
  RegionSizeChooser chooser;
  const RegionChoice choice = chooser.choose(view, params, rays, config, &shown);
  int stopped = 0;
  for (std::size_t i = 0; i < rays.size(); ++i)
  {
    EXPECT_EQ(rays[i].end, marched[i].end) << i;
    stopped += marched[i].end < marched[i].last;
  }
  EXPECT_GT(stopped, 10) << "too few rays stop early to test the ends";
  ASSERT_EQ(choice.candidates.size(), 3u);
  for (const auto& c : choice.candidates)
  {
    const int gridSize = c.tight ? c.size / 2 : c.size;
    RegionGridConfig gc;
    gc.regionSize = glm::ivec3(gridSize);
    EmptySpaceSkipper own;
    own.setRegionGrid(RegionGrid::build(view, gc));
    ClusteringConfig clustering = config.clustering;
    clustering.blockFactor = c.tight ? 2 : 1;
    own.update(params, clustering);
    const SkipCounts want = countRays(own.bvh(), marched, config.loop);
    EXPECT_EQ(c.counts.samples, want.samples) << c.size;
    EXPECT_EQ(c.counts.nodes, want.nodes) << c.size;
  }
}

TEST(SkipCost, ExtremeRaysEndAtTheCap)
{
  // A degenerate sample distance (rays of 1e30 steps), NaN and negative
  // lengths: the counts stop at kMaxCostSteps instead of looping for ever.
  std::mt19937 rng(5);
  std::vector<VoxelBox> boxes;
  const LinearBvh bvh = randomBoxes(rng, 30, boxes);
  const Ray ray{ glm::vec3(30.0f, 30.0f, -1.0f), glm::vec3(0.0f, 0.0f, 1e-6f) };
  SkipLoopConfig c;
  for (float last : { 1e30f, std::numeric_limits<float>::infinity(), std::nanf(""), -5.0f })
  {
    const SkipCounts got = walkLikeTheShader(bvh, ray, last, last, c);
    EXPECT_LE(got.samples, kMaxCostSteps + 1.0) << last;
    EXPECT_GE(got.samples, 0.0) << last;
  }
  std::vector<float> v(8 * 8 * 8, 1.0f);
  const VolumeView view = test::floatView(v, glm::ivec3(8));
  OpacityTable none;
  none.values.assign(16, 0.0f);
  EXPECT_EQ(rayEnd(view, none, ray, 1e30f), kMaxCostSteps);
  EXPECT_EQ(rayEnd(view, none, ray, std::nanf("")), 0.0f);
  const Ray wild{ glm::vec3(1e30f), glm::vec3(1e30f) };
  EXPECT_LE(rayEnd(view, none, wild, 100.0f), 100.0f);
  // Table ranges double arithmetic cannot scale (found by the fuzzer under
  // UBSan: a NaN or 5e19 table position converted to long): a NaN position
  // reads nothing, one far past the end reads the edge entry.
  const Ray inside{ glm::vec3(0.0f, 3.0f, 3.0f), glm::vec3(0.5f, 0.0f, 0.0f) };
  OpacityTable nanRange;
  nanRange.values.assign(16, 0.5f);
  nanRange.rangeMin = -std::numeric_limits<double>::infinity(); // (s - min) / (max - min) = inf / inf
  nanRange.rangeMax = 0.0;
  EXPECT_EQ(rayEnd(view, nanRange, inside, 12.0f), 12.0f);
  OpacityTable tiny;
  tiny.values.assign(16, 0.0f);
  tiny.values.back() = 0.9f;
  tiny.rangeMin = 0.0;
  tiny.rangeMax = 1e-300; // the data (1.0) sits 1e300 ranges past the end
  EXPECT_EQ(rayEnd(view, tiny, inside, 12.0f), 2.0f); // 0.9, 0.99, 0.999 > 1 - 1/255
}
