// SPDX-License-Identifier: BSD-3-Clause
#include "OpacityTable.h"

#include <algorithm>
#include <cmath>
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
    const double s = n > 1 ? lo + (hi - lo) * i / (n - 1) : lo;
    double v = 0.0;
    if (!points.empty())
    {
      if (s <= points.front().first)
      {
        v = points.front().second;
      }
      else if (s >= points.back().first)
      {
        v = points.back().second;
      }
      else
      {
        auto it = std::upper_bound(points.begin(), points.end(), s,
          [](double x, const std::pair<double, double>& p) { return x < p.first; });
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
  , RangeMax(table.rangeMax)
{
  if (this->Size == 0)
  {
    throw std::invalid_argument("OpacityQuery: empty table");
  }
  // A zero-width range leaves the lookup coordinate undefined: any entry may be read.
  this->Degenerate = !(table.rangeMax > table.rangeMin) || !std::isfinite(table.rangeMin) ||
    !std::isfinite(table.rangeMax);
  this->Scale = this->Degenerate ? 1.0 : static_cast<double>(this->Size) / (table.rangeMax - table.rangeMin);
  this->Count.resize(this->Size + 1);
  this->Count[0] = 0;
  for (std::size_t i = 0; i < this->Size; ++i)
  {
    // NaN entries count as positive: nothing can be promised about them.
    const float v = table.values[i];
    this->Count[i + 1] = this->Count[i] + ((v > 0.0f || v != v) ? 1 : 0);
  }
}

} // namespace bvhv
