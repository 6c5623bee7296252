// SPDX-License-Identifier: BSD-3-Clause
#include "ScreenCoverage.h"

#include <algorithm>
#include <cmath>

namespace bvhv
{

ScreenCoverage screenCoverage(const std::vector<glm::dvec3>& boxLo,
  const std::vector<glm::dvec3>& boxHi, const glm::dmat4& toClip, const ScreenCoverageConfig& config)
{
  ScreenCoverage out;
  if (config.width < 1 || config.height < 1 || config.cellWidth < 1 || config.cellHeight < 1)
  {
    return out;
  }
  out.cellsX = (config.width + config.cellWidth - 1) / config.cellWidth;
  out.cellsY = (config.height + config.cellHeight - 1) / config.cellHeight;
  const int nx = out.cellsX, ny = out.cellsY;
  out.cells.assign(std::size_t(nx) * ny, 0);
  // Rectangles of cells added into a difference grid, then summed.
  std::vector<int> diff(std::size_t(nx + 1) * (ny + 1), 0);
  bool all = false;
  const std::size_t n = std::min(boxLo.size(), boxHi.size());
  for (std::size_t b = 0; b < n && !all; ++b)
  {
    const glm::dvec3 lo = boxLo[b], hi = boxHi[b];
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    for (int c = 0; c < 8; ++c)
    {
      const glm::dvec4 p((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z, 1.0);
      const glm::dvec4 q = toClip * p;
      // At or behind the eye plane (or not a number): the rectangle is unbounded.
      if (!(q.w > 1e-12 * (std::fabs(q.x) + std::fabs(q.y) + 1.0)))
      {
        all = true;
        break;
      }
      // NDC [-1, 1] to pixels [0, size].
      const double px = (q.x / q.w + 1.0) * 0.5 * config.width;
      const double py = (q.y / q.w + 1.0) * 0.5 * config.height;
      if (!std::isfinite(px) || !std::isfinite(py))
      {
        all = true;
        break;
      }
      x0 = std::min(x0, px);
      x1 = std::max(x1, px);
      y0 = std::min(y0, py);
      y1 = std::max(y1, py);
    }
    if (all)
    {
      break;
    }
    x0 -= config.marginPixels;
    y0 -= config.marginPixels;
    x1 += config.marginPixels;
    y1 += config.marginPixels;
    if (x1 < 0.0 || y1 < 0.0 || x0 > config.width || y0 > config.height)
    {
      continue; // off the viewport
    }
    const int cx0 = std::clamp(int(std::floor(x0 / config.cellWidth)), 0, nx - 1);
    const int cx1 = std::clamp(int(std::floor(x1 / config.cellWidth)), 0, nx - 1);
    const int cy0 = std::clamp(int(std::floor(y0 / config.cellHeight)), 0, ny - 1);
    const int cy1 = std::clamp(int(std::floor(y1 / config.cellHeight)), 0, ny - 1);
    diff[std::size_t(cy0) * (nx + 1) + cx0] += 1;
    diff[std::size_t(cy0) * (nx + 1) + cx1 + 1] -= 1;
    diff[std::size_t(cy1 + 1) * (nx + 1) + cx0] -= 1;
    diff[std::size_t(cy1 + 1) * (nx + 1) + cx1 + 1] += 1;
  }
  std::size_t marked = 0;
  if (all)
  {
    std::fill(out.cells.begin(), out.cells.end(), std::uint8_t(255));
    marked = out.cells.size();
  }
  else
  {
    // 2D prefix sums: each cell's count of rectangles over it.
    std::vector<int> row(std::size_t(nx), 0);
    int* r = row.data();
    for (int y = 0; y < ny; ++y)
    {
      const int* d = diff.data() + std::size_t(y) * (nx + 1);
      std::uint8_t* c = out.cells.data() + std::size_t(y) * nx;
      int run = 0;
      for (int x = 0; x < nx; ++x)
      {
        run += d[x];
        r[x] += run;
        const std::uint8_t on = r[x] > 0 ? 255 : 0;
        c[x] = on;
        marked += on & 1;
      }
    }
  }
  out.covered = out.cells.empty() ? 0.0 : double(marked) / double(out.cells.size());
  return out;
}

} // namespace bvhv
