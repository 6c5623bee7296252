// SPDX-License-Identifier: BSD-3-Clause
// Module/ScreenCoverage.h against an independent reference: rays cast from
// the eye through pixel centres (the inverse of the same projection) and
// slab-tested against every box. Every pixel whose ray meets a box in front
// of the eye lies in a marked cell (the shader may leave out only the walks
// of unmarked cells); the grid is not trivially full; a box reaching behind
// the eye marks everything; no box marks nothing; parallel projection too.
#include "ScreenCoverage.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace bvhv;

namespace
{

// Slab test of the ray o + t d (t > 0) against the closed box [lo, hi].
bool hits(glm::dvec3 o, glm::dvec3 d, glm::dvec3 lo, glm::dvec3 hi)
{
  double t0 = 0.0, t1 = 1e300;
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] == 0.0)
    {
      if (o[a] < lo[a] || o[a] > hi[a])
        return false;
      continue;
    }
    double u = (lo[a] - o[a]) / d[a], v = (hi[a] - o[a]) / d[a];
    if (u > v)
      std::swap(u, v);
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
  }
  return t0 <= t1;
}

struct Scene
{
  glm::dmat4 toClip;
  glm::dmat4 fromClip;
  ScreenCoverageConfig config;
};

Scene perspective(int w, int h, glm::dvec3 eye)
{
  Scene s;
  s.config.width = w;
  s.config.height = h;
  const glm::dmat4 view = glm::lookAt(eye, glm::dvec3(20, 20, 20), glm::dvec3(0, 1, 0));
  const glm::dmat4 proj = glm::perspective(glm::radians(30.0), double(w) / h, 0.1, 1000.0);
  s.toClip = proj * view;
  s.fromClip = glm::inverse(s.toClip);
  return s;
}

std::vector<std::pair<glm::dvec3, glm::dvec3>> randomBoxes(std::mt19937& rng, int n, double size)
{
  std::uniform_real_distribution<double> at(0.0, 40.0), extent(0.0, size);
  std::vector<std::pair<glm::dvec3, glm::dvec3>> boxes;
  for (int i = 0; i < n; ++i)
  {
    glm::dvec3 lo(at(rng), at(rng), at(rng));
    boxes.emplace_back(lo, lo + glm::dvec3(extent(rng), extent(rng), extent(rng)));
  }
  return boxes;
}

// Every pixel centre whose ray meets a box lies in a marked cell; returns the
// number of pixels checked that met one.
int checkConservative(const Scene& s, const std::vector<std::pair<glm::dvec3, glm::dvec3>>& boxes,
  const ScreenCoverage& c)
{
  int met = 0;
  for (int y = 0; y < s.config.height; ++y)
  {
    for (int x = 0; x < s.config.width; ++x)
    {
      const double nx = 2.0 * (x + 0.5) / s.config.width - 1.0;
      const double ny = 2.0 * (y + 0.5) / s.config.height - 1.0;
      const glm::dvec4 a = s.fromClip * glm::dvec4(nx, ny, -1.0, 1.0);
      const glm::dvec4 b = s.fromClip * glm::dvec4(nx, ny, 1.0, 1.0);
      const glm::dvec3 o = glm::dvec3(a) / a.w, e = glm::dvec3(b) / b.w;
      bool any = false;
      for (const auto& box : boxes)
      {
        any = any || hits(o, e - o, box.first, box.second);
      }
      if (any)
      {
        ++met;
        const int cell = (y / s.config.cellHeight) * c.cellsX + x / s.config.cellWidth;
        EXPECT_EQ(c.cells[cell], 255) << "pixel " << x << ", " << y << " meets a box";
      }
    }
  }
  return met;
}

ScreenCoverage run(const Scene& s, const std::vector<std::pair<glm::dvec3, glm::dvec3>>& boxes)
{
  std::vector<glm::dvec3> lo, hi;
  for (const auto& b : boxes)
  {
    lo.push_back(b.first);
    hi.push_back(b.second);
  }
  return screenCoverage(lo, hi, s.toClip, s.config);
}

} // namespace

TEST(ScreenCoverage, EveryPixelThatMeetsABoxIsMarked)
{
  std::mt19937 rng(7);
  for (int trial = 0; trial < 6; ++trial)
  {
    const Scene s = perspective(96 + 8 * trial, 64 + 4 * trial, glm::dvec3(-60.0 + 20 * trial, 50, 90));
    // Thin boxes (a flat or a point box) as well as fat ones.
    const auto boxes = randomBoxes(rng, 3 + 4 * trial, trial % 2 ? 0.5 : 6.0);
    const ScreenCoverage c = run(s, boxes);
    ASSERT_EQ(c.cellsX, (s.config.width + 3) / 4);
    ASSERT_EQ(c.cellsY, (s.config.height + 3) / 4);
    const int met = checkConservative(s, boxes, c);
    EXPECT_GT(met, 0);
    EXPECT_GT(c.covered, 0.0);
    EXPECT_LT(c.covered, 1.0) << "trial " << trial << ": every cell marked";
  }
}

TEST(ScreenCoverage, ParallelProjectionAndOddCells)
{
  std::mt19937 rng(11);
  Scene s;
  s.config.width = 77;
  s.config.height = 53;
  s.config.cellWidth = 8;
  s.config.cellHeight = 4;
  const glm::dmat4 view = glm::lookAt(glm::dvec3(70, 30, 80), glm::dvec3(20, 20, 20), glm::dvec3(0, 1, 0));
  s.toClip = glm::ortho(-40.0, 40.0, -28.0, 28.0, 0.1, 500.0) * view;
  s.fromClip = glm::inverse(s.toClip);
  const auto boxes = randomBoxes(rng, 5, 4.0);
  const ScreenCoverage c = run(s, boxes);
  EXPECT_EQ(c.cellsX, 10);
  EXPECT_EQ(c.cellsY, 14);
  EXPECT_GT(checkConservative(s, boxes, c), 0);
  EXPECT_LT(c.covered, 1.0);
}

TEST(ScreenCoverage, BoxBehindOrAroundTheEyeMarksEverything)
{
  // The eye inside a box: its corners lie on both sides of the eye plane.
  const Scene s = perspective(64, 48, glm::dvec3(21, 22, 23));
  const ScreenCoverage c = run(s, { { glm::dvec3(20), glm::dvec3(25) } });
  EXPECT_EQ(c.covered, 1.0);
  EXPECT_TRUE(std::all_of(c.cells.begin(), c.cells.end(), [](std::uint8_t v) { return v == 255; }));
}

TEST(ScreenCoverage, NoBoxAndOffScreenBoxesMarkNothing)
{
  const Scene s = perspective(64, 48, glm::dvec3(-60, 50, 90));
  const ScreenCoverage none = run(s, {});
  EXPECT_EQ(none.cells.size(), std::size_t(16 * 12));
  EXPECT_EQ(none.covered, 0.0);
  // Far to the side of the view (in front of the eye, outside the frustum).
  const ScreenCoverage side = run(s, { { glm::dvec3(400, -300, 20), glm::dvec3(401, -299, 21) } });
  EXPECT_EQ(side.covered, 0.0);
  // A degenerate viewport gives an empty grid.
  Scene z = s;
  z.config.width = 0;
  EXPECT_TRUE(run(z, { { glm::dvec3(0), glm::dvec3(1) } }).cells.empty());
}
