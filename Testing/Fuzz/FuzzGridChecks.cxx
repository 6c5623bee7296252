// SPDX-License-Identifier: BSD-3-Clause
// Fuzz invariants of the per-volume and per-TF passes: region ranges and
// activity, against brute force over each region's apron box.
#include "FuzzInvariants.h"

#include "TestHelpers.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bvhv::fuzz
{

namespace
{

constexpr double kInf = std::numeric_limits<double>::infinity();

int regionsAlong(int dim, int size)
{
  return dim <= 1 ? 1 : (dim - 1 + size - 1) / size;
}

/// f is the largest float <= v.
bool isFloatFloor(float f, double v)
{
  if (!(double(f) <= v))
  {
    return false;
  }
  return f == std::numeric_limits<float>::infinity() ||
    double(std::nextafter(f, std::numeric_limits<float>::infinity())) > v;
}

/// f is the smallest float >= v.
bool isFloatCeil(float f, double v)
{
  if (!(double(f) >= v))
  {
    return false;
  }
  return f == -std::numeric_limits<float>::infinity() ||
    double(std::nextafter(f, -std::numeric_limits<float>::infinity())) < v;
}

/// What a renderer may read from a table for a scalar: linear filtering
/// reads floor(p) and floor(p)+1 (clamped), with entry centres at
/// u*N - 0.5 or at u*(N-1); a degenerate range may read any entry. Written from the table definition (OpacityTable.h), not from
/// OpacityQuery.
struct ReadModel
{
  const OpacityTable* table = nullptr;
  std::vector<long> positive; // prefix counts of entries > 0 or NaN
  bool degenerate = false;
  long n = 0;

  explicit ReadModel(const OpacityTable& t)
    : table(&t)
    , n(static_cast<long>(t.values.size()))
  {
    // The renderer maps scalars through (s - min) / (max - min) in floats:
    // with a width that is zero, negative, not finite, or so small that
    // entries per unit overflow, nothing can be said about the entry read.
    const double width = t.rangeMax - t.rangeMin;
    degenerate = !(width > 0.0) || !std::isfinite(width) || !std::isfinite(double(n) / width);
    positive.assign(static_cast<std::size_t>(n) + 1, 0);
    for (long i = 0; i < n; ++i)
    {
      const float v = t.values[static_cast<std::size_t>(i)];
      positive[i + 1] = positive[i] + ((v > 0.0f || v != v) ? 1 : 0);
    }
  }

  /// Entries [first, last] scalar v may read.
  std::pair<long, long> entries(double v) const
  {
    if (degenerate)
    {
      return { 0, n - 1 };
    }
    const double u = (v - table->rangeMin) / (table->rangeMax - table->rangeMin);
    const double top = double(n - 1);
    // A coordinate clamped to an end texel reads that texel alone.
    auto read = [&](double p) -> std::pair<long, long> {
      if (!(p > 0.0))
        return { 0, 0 };
      if (!(p < top))
        return { n - 1, n - 1 };
      const long i = static_cast<long>(std::floor(p));
      return { i, std::min(n - 1, i + 1) };
    };
    const auto c = read(u * double(n) - 0.5), e = read(u * double(n - 1));
    return { std::min(c.first, e.first), std::max(c.second, e.second) };
  }

  bool anyPositive(long first, long last) const
  {
    first = std::clamp(first, 0L, n - 1);
    last = std::clamp(last, 0L, n - 1);
    return first <= last && positive[last + 1] > positive[first];
  }
  bool anyPositive() const { return positive.back() > 0; }
};

} // namespace

void Truth::apronBox(const FuzzScene& s, glm::ivec3 r, glm::ivec3& lo, glm::ivec3& hi)
{
  const glm::ivec3 S = s.gridConfig.regionSize;
  const int a = s.gridConfig.apron;
  for (int ax = 0; ax < 3; ++ax)
  {
    const int last = s.dims[ax] - 1;
    lo[ax] = std::max(0, r[ax] * S[ax] - a);
    hi[ax] = std::min(last, std::min((r[ax] + 1) * S[ax], last) + a);
  }
}

Truth computeTruth(const FuzzScene& s)
{
  Truth t;
  const glm::ivec3 S = s.gridConfig.regionSize;
  t.counts = glm::ivec3(
    regionsAlong(s.dims.x, S.x), regionsAlong(s.dims.y, S.y), regionsAlong(s.dims.z, S.z));
  const std::size_t regions = static_cast<std::size_t>(t.counts.x) * t.counts.y * t.counts.z;
  const int C = s.components;
  t.lo.assign(regions * C, kInf);
  t.hi.assign(regions * C, -kInf);
  t.nan.assign(regions, 0);
  std::size_t r = 0;
  for (int rz = 0; rz < t.counts.z; ++rz)
    for (int ry = 0; ry < t.counts.y; ++ry)
      for (int rx = 0; rx < t.counts.x; ++rx, ++r)
      {
        glm::ivec3 lo, hi;
        Truth::apronBox(s, glm::ivec3(rx, ry, rz), lo, hi);
        for (int k = lo.z; k <= hi.z; ++k)
          for (int j = lo.y; j <= hi.y; ++j)
            for (int i = lo.x; i <= hi.x; ++i)
              for (int c = 0; c < C; ++c)
              {
                const double v = s.value(glm::ivec3(i, j, k), c);
                if (v != v)
                {
                  t.nan[r] = 1;
                  continue;
                }
                t.lo[r * C + c] = std::min(t.lo[r * C + c], v);
                t.hi[r * C + c] = std::max(t.hi[r * C + c], v);
              }
      }
  return t;
}

void checkGrid(const FuzzScene& s, const Truth& truth, const RegionGrid& grid)
{
  FUZZ_CHECK(grid.regionCounts() == truth.counts,
    "region counts " << grid.regionCounts().x << "x" << grid.regionCounts().y << "x"
                     << grid.regionCounts().z);
  FUZZ_CHECK(grid.components() == s.components, "components " << grid.components());
  const bool markNaN = s.gridConfig.nanPolicy == NonFinitePolicy::MarkActive;
  for (std::size_t r = 0; r < grid.regionCount(); ++r)
  {
    FUZZ_CHECK(grid.forcedActive(r) == (markNaN && truth.nan[r]),
      "region " << r << " forcedActive " << grid.forcedActive(r) << ", read NaN " << int(truth.nan[r]));
    for (int c = 0; c < s.components; ++c)
    {
      const ValueRange got = grid.range(r, c);
      const double lo = truth.lo[r * s.components + c], hi = truth.hi[r * s.components + c];
      if (!(lo <= hi))
      {
        FUZZ_CHECK(got.empty(), "region " << r << " component " << c << " read only NaN, range ["
                                          << got.lo << ", " << got.hi << "]");
        continue;
      }
      FUZZ_CHECK(isFloatFloor(got.lo, lo) && isFloatCeil(got.hi, hi),
        "region " << r << " component " << c << " range [" << got.lo << ", " << got.hi
                  << "], voxels [" << lo << ", " << hi << "]");
    }
  }
}

void checkActivity(
  const FuzzScene& s, const Truth& truth, const RegionGrid& grid, const ActivityMask& mask)
{
  const ActivityParams& p = s.params;
  FUZZ_CHECK(mask.counts() == truth.counts && mask.size() == grid.regionCount(), "mask size");
  std::vector<ReadModel> read, act;
  for (std::size_t t = 0; t < p.transfers.size(); ++t)
  {
    read.emplace_back(s.readTables[t]);
    act.emplace_back(p.transfers[t].opacity);
  }
  std::vector<double> iso = p.isoValues;
  std::sort(iso.begin(), iso.end());
  auto isoIn = [&](double lo, double hi) {
    const auto it = std::lower_bound(iso.begin(), iso.end(), lo);
    return it != iso.end() && *it <= hi;
  };
  const bool markNaN = s.gridConfig.nanPolicy == NonFinitePolicy::MarkActive;
  const int C = s.components;
  std::size_t words = 0;
  for (std::uint64_t w : mask.words())
  {
    words += static_cast<std::size_t>(__builtin_popcountll(w));
  }
  FUZZ_CHECK(words == mask.activeCount(), "bits past the end are set");

  for (std::size_t r = 0; r < grid.regionCount(); ++r)
  {
    // Conservative: every trilinear sample in the closed region box lies in
    // [lo, hi] of its apron voxels, so a region must be active when some
    // value there may read a positive opacity (per the blend mode's rule).
    bool required = (markNaN && truth.nan[r]) || p.blend == BlendMode::Slice;
    std::string why = required ? "NaN or slice" : "";
    if (p.blend == BlendMode::Isosurface)
    {
      const double lo = truth.lo[r * C + p.isoComponent], hi = truth.hi[r * C + p.isoComponent];
      if (lo <= hi && isoIn(lo, hi))
      {
        required = true, why = "an isovalue lies in the voxel range";
      }
    }
    for (std::size_t t = 0; t < p.transfers.size() && p.blend != BlendMode::Isosurface; ++t)
    {
      const int c = p.transfers[t].component;
      const double lo = truth.lo[r * C + c], hi = truth.hi[r * C + c];
      if (!(lo <= hi))
      {
        continue;
      }
      const ReadModel& m = read[t];
      bool need = false;
      switch (p.blend)
      {
        case BlendMode::Composite:
        case BlendMode::Additive:
          need = m.anyPositive(m.entries(lo).first, m.entries(hi).second);
          break;
        case BlendMode::MaximumIntensity:
          need = m.anyPositive(0, m.entries(hi).second);
          break;
        case BlendMode::MinimumIntensity:
          need = m.anyPositive(m.entries(lo).first, m.n - 1);
          break;
        case BlendMode::AverageIntensity:
          need = lo <= p.averageHi && hi >= p.averageLo;
          break;
        default:
          break;
      }
      if (need)
      {
        required = true;
        why = "transfer " + std::to_string(t) + " may read a positive entry in the voxel range [" +
          std::to_string(lo) + ", " + std::to_string(hi) + "]";
      }
    }
    FUZZ_CHECK(!required || mask.test(r), "region " << r << " is inactive but " << why);

    // Tight up to the table widening: an active region that read no NaN
    // can read a positive entry within 2 entries of its stored range.
    if (!mask.test(r) || grid.forcedActive(r) || p.blend == BlendMode::Slice)
    {
      continue;
    }
    bool plausible = false;
    if (p.blend == BlendMode::Isosurface)
    {
      const ValueRange v = grid.range(r, p.isoComponent);
      plausible = !v.empty() && isoIn(v.lo, v.hi);
    }
    for (std::size_t t = 0; t < p.transfers.size() && p.blend != BlendMode::Isosurface; ++t)
    {
      const ValueRange v = grid.range(r, p.transfers[t].component);
      const ReadModel& m = act[t];
      if (v.empty())
      {
        continue;
      }
      switch (p.blend)
      {
        case BlendMode::Composite:
        case BlendMode::Additive:
          plausible |= m.anyPositive(m.entries(v.lo).first - 2, m.entries(v.hi).second + 2);
          break;
        case BlendMode::MaximumIntensity:
          plausible |= m.anyPositive(0, m.entries(v.hi).second + 2);
          break;
        case BlendMode::MinimumIntensity:
          plausible |= m.anyPositive(m.entries(v.lo).first - 2, m.n - 1);
          break;
        case BlendMode::AverageIntensity:
          plausible |= v.lo <= p.averageHi && v.hi >= p.averageLo;
          break;
        default:
          break;
      }
    }
    FUZZ_CHECK(plausible, "region " << r << " is active but its rule cannot hold");
  }

  // Per voxel, as Testing/Core/TestActivity.cxx checks it: a voxel whose
  // value looks up a positive opacity (either centre convention) makes
  // every region whose apron box holds it active.
  if (p.blend != BlendMode::Composite && p.blend != BlendMode::Additive)
  {
    return;
  }
  const glm::ivec3 S = s.gridConfig.regionSize;
  const int a = s.gridConfig.apron;
  for (std::size_t t = 0; t < p.transfers.size(); ++t)
  {
    if (read[t].degenerate)
    {
      continue;
    }
    const OpacityTable& table = s.readTables[t];
    for (int k = 0; k < s.dims.z; ++k)
      for (int j = 0; j < s.dims.y; ++j)
        for (int i = 0; i < s.dims.x; ++i)
        {
          const double v = s.value(glm::ivec3(i, j, k), p.transfers[t].component);
          // (Values whose table coordinate overflows are left to the interval
          // check above: the helpers' 1-entry lookups would compute Inf * 0.)
          const double u = (v - table.rangeMin) / (table.rangeMax - table.rangeMin);
          if (!std::isfinite(u) ||
            !(test::lookupTexelCentred(table, v) > 0 || test::lookupEndpointAligned(table, v) > 0))
          {
            continue;
          }
          const glm::ivec3 vox(i, j, k);
          glm::ivec3 r0, r1;
          for (int ax = 0; ax < 3; ++ax)
          {
            r0[ax] = std::max(0, (vox[ax] - a) / S[ax] - 1);
            r1[ax] = std::min(truth.counts[ax] - 1, (vox[ax] + a) / S[ax]);
          }
          for (int z = r0.z; z <= r1.z; ++z)
            for (int y = r0.y; y <= r1.y; ++y)
              for (int x = r0.x; x <= r1.x; ++x)
              {
                glm::ivec3 lo, hi;
                Truth::apronBox(s, glm::ivec3(x, y, z), lo, hi);
                if (glm::all(glm::greaterThanEqual(vox, lo)) && glm::all(glm::lessThanEqual(vox, hi)))
                {
                  FUZZ_CHECK(mask.test(glm::ivec3(x, y, z)),
                    "voxel " << i << "," << j << "," << k << " value " << v
                             << " looks up a positive opacity, region " << x << "," << y << ","
                             << z << " is inactive");
                }
              }
        }
  }
}

} // namespace bvhv::fuzz
