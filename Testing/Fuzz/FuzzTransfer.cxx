// SPDX-License-Identifier: BSD-3-Clause
// decodeScene's transfer functions and blend (FuzzScene.cxx decodes the rest):
// the table's range from the data's (NaN ignored, infinities kept) or past
// it, random piecewise-linear functions with zero gaps, the table the
// renderer samples (direct, or VTK-like in mapper mode), the blend mode.
#include "FuzzScene.h"

#include "OpacityTable.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bvhv::fuzz
{

namespace
{

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The component's range as vtkDataArray::GetRange computes it: NaN
/// ignored, infinities kept. Finite: without infinities either.
bool dataRange(const FuzzScene& s, int c, bool finite, double& lo, double& hi)
{
  lo = kInf, hi = -kInf;
  for (std::size_t e = static_cast<std::size_t>(c); e < s.values.size();
       e += static_cast<std::size_t>(s.components))
  {
    const double v = s.values[e];
    if (v != v || (finite && !std::isfinite(v)))
    {
      continue;
    }
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  return lo <= hi;
}

void pickTableRange(ByteSource& src, const FuzzScene& s, int c, double& lo, double& hi)
{
  double flo, fhi;
  if (!dataRange(s, c, true, flo, fhi))
  {
    flo = 0.0, fhi = 1.0;
  }
  switch (src.range(0, 9))
  {
    case 0:
    case 1:
    case 2:
    case 3: // the mapper's default: the data range, infinities included
      if (!dataRange(s, c, false, lo, hi))
      {
        lo = 0.0, hi = 1.0;
      }
      return;
    case 4:
      lo = flo, hi = fhi;
      return;
    case 5: // random, overlapping the data
    {
      const double w = std::max(fhi - flo, 1.0);
      lo = flo + w * (src.unit() - 0.3), hi = lo + w * src.unit() * 1.5;
      return;
    }
    case 6: // degenerate
      lo = hi = src.chance(50) ? flo : fhi;
      return;
    case 7: // inverted
      lo = fhi, hi = flo;
      return;
    case 8: // one ulp wide
      lo = flo, hi = std::nextafter(flo, kInf);
      return;
    default:
      lo = src.chance(50) ? -kInf : flo, hi = src.chance(50) ? kInf : fhi;
      return;
  }
}

/// (scalar, opacity) nodes, sorted, with zero gaps, steps and spikes.
std::vector<std::pair<double, double>> pickFunction(ByteSource& src, double lo, double hi)
{
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi >= lo))
  {
    lo = std::isfinite(lo) ? lo : -1.0;
    hi = std::isfinite(hi) ? hi : 1.0;
    if (hi < lo)
    {
      std::swap(lo, hi);
    }
  }
  const double w = hi - lo;
  std::vector<std::pair<double, double>> pts;
  const int n = src.range(0, 9);
  for (int i = 0; i < n; ++i)
  {
    const double x = lo + w * (1.4 * src.unit() - 0.2);
    const double op = src.chance(50) ? 0.0 : src.pick({ 1.0, 0.5, 1e-7, src.unit() });
    switch (src.range(0, 5))
    {
      case 0: // a spike: zero, peak, zero within a tiny width (or none)
      {
        const double e = src.pick({ 0.0, 1e-9 * (w > 0 ? w : 1.0), 1e-3 * w });
        pts.emplace_back(x - e, 0.0);
        pts.emplace_back(x, op > 0 ? op : 1.0);
        pts.emplace_back(x + e, 0.0);
        break;
      }
      case 1: // a step: two nodes at one scalar
        pts.emplace_back(x, 0.0);
        pts.emplace_back(x, op);
        break;
      default:
        pts.emplace_back(x, op);
        break;
    }
  }
  std::stable_sort(pts.begin(), pts.end(),
    [](const std::pair<double, double>& a, const std::pair<double, double>& b) {
      return a.first < b.first;
    });
  return pts;
}

/// What VTK's mapper samples: the function at m entries over [lo, hi],
/// clamped outside the nodes, or zero there without clamping.
OpacityTable rendererTable(
  const std::vector<std::pair<double, double>>& pts, bool clamp, double lo, double hi, int m)
{
  OpacityTable t = samplePiecewiseLinear(pts, lo, hi, m);
  if (!clamp && !pts.empty())
  {
    for (int i = 0; i < m; ++i)
    {
      const double x = m > 1 ? lo + (hi - lo) * (static_cast<double>(i) / (m - 1)) : lo;
      if (x < pts.front().first || x > pts.back().first)
      {
        t.values[static_cast<std::size_t>(i)] = 0.0f;
      }
    }
  }
  return t;
}

} // namespace

void pickTransfer(ByteSource& src, FuzzScene& s, int component, bool mapperMode)
{
  double lo, hi;
  pickTableRange(src, s, component, lo, hi);
  const auto pts = pickFunction(src, lo, hi);
  const bool clamp = src.chance(70);
  s.functions.push_back(pts);
  s.clamps.push_back(clamp);
  ComponentTransfer t;
  t.component = component;
  if (mapperMode)
  {
    const int n = src.pick({ 2, 3, 16, 256, 1024, src.range(2, 1100) });
    const int m = std::max(n, src.pick({ 1024, 1024, 2048, n, src.range(n, 4096) }));
    t.opacity = conservativeTable(pts, clamp, lo, hi, n);
    s.readTables.push_back(rendererTable(pts, clamp, lo, hi, m));
  }
  else
  {
    const int n = src.pick({ 1, 2, 3, 7, 64, 256, 1024, src.range(1, 1100) });
    switch (src.range(0, 2))
    {
      case 0:
        t.opacity = samplePiecewiseLinear(pts, lo, hi, n);
        break;
      case 1:
        t.opacity = conservativeTable(pts, clamp, lo, hi, n);
        break;
      default: // raw entries: runs of zeros and positives, rarely NaN
      {
        t.opacity.rangeMin = lo;
        t.opacity.rangeMax = hi;
        t.opacity.values.resize(static_cast<std::size_t>(n));
        bool on = src.chance(30);
        for (float& v : t.opacity.values)
        {
          on = src.chance(15) ? !on : on;
          v = on ? (src.chance(2) ? std::numeric_limits<float>::quiet_NaN() : 0.25f) : 0.0f;
        }
        break;
      }
    }
    s.readTables.push_back(t.opacity);
  }
  s.params.transfers.push_back(std::move(t));
}

void pickBlend(ByteSource& src, FuzzScene& s)
{
  s.params.blend = src.pick({ BlendMode::Composite, BlendMode::Composite,
    BlendMode::MaximumIntensity, BlendMode::MinimumIntensity, BlendMode::AverageIntensity,
    BlendMode::Additive, BlendMode::Isosurface, BlendMode::Slice });
  s.params.isoComponent = src.range(0, s.components - 1);
  const int isoCount = src.range(0, 4);
  for (int i = 0; i < isoCount; ++i)
  {
    double v;
    if (src.chance(50) && !s.values.empty())
    {
      v = s.values[(src.u32() % (s.values.size() / s.components)) * s.components +
        s.params.isoComponent]; // a voxel value exactly
    }
    else
    {
      v = src.pick({ -kInf, kInf, 0.0, 1.0, 255.0 * src.unit() });
    }
    if (v == v)
    {
      s.params.isoValues.push_back(v);
    }
  }
  double lo, hi;
  if (!dataRange(s, 0, true, lo, hi))
  {
    lo = 0.0, hi = 1.0;
  }
  const double a = lo + (hi - lo) * src.unit(), b = lo + (hi - lo) * src.unit();
  switch (src.range(0, 3))
  {
    case 0:
      break; // (-inf, inf)
    case 1:
      s.params.averageLo = std::min(a, b), s.params.averageHi = std::max(a, b);
      break;
    case 2:
      s.params.averageLo = std::max(a, b), s.params.averageHi = std::min(a, b); // empty
      break;
    default:
      s.params.averageLo = a, s.params.averageHi = a;
      break;
  }
}

} // namespace bvhv::fuzz
