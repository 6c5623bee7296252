// SPDX-License-Identifier: BSD-3-Clause
/// @file OpacityTable.h
/// @brief The opacity lookup the shader performs, and O(1) questions about it.
///
/// VTK's GPU mapper samples the scalar opacity function into a table of N
/// entries over a scalar range and reads it with linear filtering and
/// clamp-to-edge. A scalar s maps to the texel position p = u*N - 0.5,
/// u = (s - rangeMin) / (rangeMax - rangeMin), and reads entries floor(p) and
/// floor(p)+1 (clamped). Entry centres may also be placed at u = i/(N-1) (the
/// table is sampled that way); the two conventions differ by less than one
/// entry, so every query here widens the entry span by one entry on each side.
/// That keeps answers conservative under either convention (and under GPU
/// rounding of the coordinate) at the cost of at most two entries of
/// tightness. A range of zero or negative width, with an infinite end, or
/// too wide or too narrow for double arithmetic (width or entries per unit
/// not finite) leaves the coordinate undefined: any entry may be read.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace bvhv
{

struct OpacityTable
{
  /// Opacity per entry, >= 0.
  std::vector<float> values;
  /// Scalar mapped to the first and the last entry.
  double rangeMin = 0.0;
  double rangeMax = 1.0;
};

/// Samples a piecewise-linear function given by (scalar, opacity) points,
/// sorted by scalar, at n entries over [lo, hi] (entry i at lo + i*(hi-lo)/(n-1)),
/// clamping outside the points: what vtkPiecewiseFunction::GetTable does.
OpacityTable samplePiecewiseLinear(
  const std::vector<std::pair<double, double>>& points, double lo, double hi, int n);

/// A table for activity that is conservative whatever table size >= n the
/// renderer samples over [lo, hi]: entry i is 1 when the function can be
/// positive within one entry spacing of the entry's scalar, else 0.
/// `points` are (scalar, opacity) nodes sorted by scalar of a function that is
/// zero on a segment only when both its nodes are zero (piecewise linear, or
/// VTK's midpoint/sharpness curves); outside the nodes it holds the end values
/// when `clampOutside`, else zero. Use it when the renderer's own table size
/// is not known exactly (VTK's GPU mapper samples at least 1024 entries).
OpacityTable conservativeTable(const std::vector<std::pair<double, double>>& points,
  bool clampOutside, double lo, double hi, int n);

/// Prefix counts of positive entries: answers "can any scalar in [lo, hi]
/// read a positive opacity?" in O(1).
class OpacityQuery
{
public:
  OpacityQuery() = default;
  explicit OpacityQuery(const OpacityTable& table);

  /// Conservative: true if some scalar in the closed interval [lo, hi] may
  /// read a positive opacity. lo and hi may be +-infinity; false if lo > hi.
  /// Inline: activity calls it once per region.
  bool anyPositive(double lo, double hi) const
  {
    if (!(lo <= hi) || this->Size == 0)
    {
      return false;
    }
    const auto span = this->entrySpan(lo, hi);
    return this->Count[static_cast<std::size_t>(span.second) + 1] >
      this->Count[static_cast<std::size_t>(span.first)];
  }

  /// The two halves of anyPositive(lo, hi) (which is
  /// lo <= hi && countThrough(hi) > countFrom(lo)): positive entries before
  /// the first entry a scalar >= lo may read, and up to the last entry a
  /// scalar <= hi may read. Each depends on one end only, so activity can
  /// tabulate them per scalar value.
  std::size_t countFrom(double lo) const
  {
    return this->Size == 0 ? 0 : this->Count[static_cast<std::size_t>(this->entrySpan(lo, lo).first)];
  }
  std::size_t countThrough(double hi) const
  {
    return this->Size == 0 ? 0
                           : this->Count[static_cast<std::size_t>(this->entrySpan(hi, hi).second) + 1];
  }

  /// True when some entry is positive at all.
  bool anyPositive() const { return this->Count.empty() ? false : this->Count.back() > 0; }

  /// Entries [first, last] a scalar interval may read (widened, clamped).
  std::pair<long, long> entrySpan(double lo, double hi) const
  {
    const long last = static_cast<long>(this->Size) - 1;
    if (this->Degenerate)
    {
      return { 0, last };
    }
    // Linear filtering reads floor(p) and floor(p)+1 at p = u*N - 0.5; one
    // more entry each side covers the other centre convention and rounding.
    // Clamping p first keeps +-inf and huge values in range.
    const double top = static_cast<double>(this->Size) + 1.0;
    const double plo = std::clamp((lo - this->RangeMin) * this->Scale - 0.5, -2.0, top);
    const double phi = std::clamp((hi - this->RangeMin) * this->Scale - 0.5, -2.0, top);
    // p + 2 >= 0, so truncation is floor (std::floor is a libm call on
    // baseline x86-64, and this runs once per region).
    const long first = static_cast<long>(plo + 2.0) - 3;
    const long end = static_cast<long>(phi + 2.0);
    return { std::clamp(first, 0L, last), std::clamp(end, 0L, last) };
  }

  std::size_t size() const { return this->Size; }

private:
  /// Count[i] = positive entries among [0, i).
  std::vector<std::size_t> Count;
  std::size_t Size = 0;
  double RangeMin = 0.0;
  double Scale = 1.0; // entries per scalar unit
  bool Degenerate = false;
};

} // namespace bvhv
