// SPDX-License-Identifier: BSD-3-Clause
#include "OpacityTable.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bvhv
{

OpacityTable samplePiecewiseLinear(
  const std::vector<std::pair<double, double>>& points, double lo, double hi, int n)
{
  if (n < 1)
  {
    throw std::invalid_argument("samplePiecewiseLinear: n must be >= 1");
  }
  OpacityTable table;
  table.rangeMin = lo;
  table.rangeMax = hi;
  table.values.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
  {
    // (hi - lo) * i could overflow for finite ranges near DBL_MAX; the
    // fraction first keeps every entry scalar inside [lo, hi].
    const double s = n > 1 ? lo + (hi - lo) * (static_cast<double>(i) / (n - 1)) : lo;
    double v = 0.0;
    if (!points.empty())
    {
      // An entry scalar that is NaN (an infinite range: -Inf + Inf * 0) or
      // NaN nodes would send upper_bound past either end: clamp instead.
      auto it = std::upper_bound(points.begin(), points.end(), s,
        [](double x, const std::pair<double, double>& p) { return x < p.first; });
      if (!(s > points.front().first) || it == points.begin())
      {
        v = points.front().second;
      }
      else if (s >= points.back().first || it == points.end())
      {
        v = points.back().second;
      }
      else
      {
        const auto& b = *it;
        const auto& a = *(it - 1);
        const double w = b.first > a.first ? (s - a.first) / (b.first - a.first) : 1.0;
        v = a.second + w * (b.second - a.second);
      }
    }
    table.values[static_cast<std::size_t>(i)] = static_cast<float>(std::max(0.0, v));
  }
  return table;
}

OpacityQuery::OpacityQuery(const OpacityTable& table)
  : Size(table.values.size())
  , RangeMin(table.rangeMin)
{
  if (this->Size == 0)
  {
    throw std::invalid_argument("OpacityQuery: empty table");
  }
  // A zero-width range leaves the lookup coordinate undefined: any entry may
  // be read. So does a width that overflows (finite ends 1e300 apart) or one
  // so small that entries per unit overflow (a denormal width): entrySpan's
  // arithmetic would produce NaN there, and its integer conversion is UB.
  const double width = table.rangeMax - table.rangeMin;
  const double scale = static_cast<double>(this->Size) / width;
  this->Degenerate = !(width > 0.0) || !std::isfinite(width) || !std::isfinite(scale);
  this->Scale = this->Degenerate ? 1.0 : scale;
  this->Count.resize(this->Size + 1);
  this->Count[0] = 0;
  for (std::size_t i = 0; i < this->Size; ++i)
  {
    // NaN entries count as positive: nothing can be promised about them.
    const float v = table.values[i];
    this->Count[i + 1] = this->Count[i] + ((v > 0.0f || v != v) ? 1 : 0);
  }
}

OpacityTable conservativeTable(const std::vector<std::pair<double, double>>& points,
  bool clampOutside, double lo, double hi, int n)
{
  OpacityTable table;
  n = std::max(n, 2);
  table.values.assign(static_cast<std::size_t>(n), 0.0f);
  table.rangeMin = lo;
  table.rangeMax = hi;
  if (points.empty())
  {
    return table;
  }
  // Scalar intervals where the function may be positive.
  std::vector<std::pair<double, double>> pieces;
  const double inf = std::numeric_limits<double>::infinity();
  if (clampOutside && points.front().second > 0.0)
  {
    pieces.emplace_back(-inf, points.front().first);
  }
  if (clampOutside && points.back().second > 0.0)
  {
    pieces.emplace_back(points.back().first, inf);
  }
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    if (points[i].second > 0.0)
    {
      pieces.emplace_back(points[i].first, points[i].first);
    }
    if (i + 1 < points.size() && (points[i].second > 0.0 || points[i + 1].second > 0.0))
    {
      pieces.emplace_back(points[i].first, points[i + 1].first);
    }
  }
  const double spacing = (hi > lo) ? (hi - lo) / (n - 1) : 0.0;
  // Entry scalars are undefined for an empty or infinite range or a spacing
  // that overflows (scalar ranges from vtkDataArray::GetRange keep +-Inf
  // voxels): then every entry may be read near a piece.
  const bool undefined = !(spacing > 0.0) || !std::isfinite(spacing) || !std::isfinite(lo);
  for (const auto& piece : pieces)
  {
    // Entries whose scalar lies within one spacing of the piece (NaN for a
    // NaN node, whose conversion to long would be UB).
    const double first = undefined ? 0.0 : std::floor((piece.first - lo) / spacing) - 1.0;
    const double last = undefined ? 0.0 : std::ceil((piece.second - lo) / spacing) + 1.0;
    if (undefined || std::isnan(first) || std::isnan(last))
    {
      std::fill(table.values.begin(), table.values.end(), 1.0f);
      break;
    }
    const long a = static_cast<long>(std::clamp(first, 0.0, double(n - 1)));
    const long b = static_cast<long>(std::clamp(last, 0.0, double(n - 1)));
    if (last < 0.0 || first > double(n - 1))
    {
      continue; // no entry the renderer samples lies near the piece
    }
    for (long i = a; i <= b; ++i)
    {
      table.values[static_cast<std::size_t>(i)] = 1.0f;
    }
  }
  return table;
}

} // namespace bvhv
