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
/// tightness.
#pragma once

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

/// Prefix counts of positive entries: answers "can any scalar in [lo, hi]
/// read a positive opacity?" in O(1).
class OpacityQuery
{
public:
  OpacityQuery() = default;
  explicit OpacityQuery(const OpacityTable& table);

  /// Conservative: true if some scalar in the closed interval [lo, hi] may
  /// read a positive opacity. lo and hi may be +-infinity; false if lo > hi.
  bool anyPositive(double lo, double hi) const;

  /// True when some entry is positive at all.
  bool anyPositive() const { return this->Count.empty() ? false : this->Count.back() > 0; }

  /// Entries [first, last] a scalar interval may read (widened, clamped).
  std::pair<long, long> entrySpan(double lo, double hi) const;

  std::size_t size() const { return this->Size; }

private:
  /// Count[i] = positive entries among [0, i).
  std::vector<std::size_t> Count;
  std::size_t Size = 0;
  double RangeMin = 0.0;
  double RangeMax = 1.0;
  bool Degenerate = false;
};

} // namespace bvhv
