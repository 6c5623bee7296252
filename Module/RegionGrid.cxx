// SPDX-License-Identifier: BSD-3-Clause
#include "RegionGrid.h"

#include "ScalarConvert.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bvhv
{

int regionsAlongAxis(int dims, int size)
{
  // Regions tile [0, dims-1]: the last one may be shorter; a 1-voxel axis has one.
  return std::max(1, (dims - 1 + size - 1) / size);
}

RegionGrid::RegionGrid(glm::ivec3 volumeDims, int components, const RegionGridConfig& config)
  : VolumeDims(volumeDims)
  , Components(components)
  , Config(config)
{
  for (int a = 0; a < 3; ++a)
  {
    if (volumeDims[a] < 1)
    {
      throw std::invalid_argument("RegionGrid: volume dimensions must be >= 1");
    }
    if (config.regionSize[a] < 1)
    {
      throw std::invalid_argument("RegionGrid: region size must be >= 1");
    }
    this->Counts[a] = regionsAlongAxis(volumeDims[a], config.regionSize[a]);
  }
  if (components < 1 || components > kMaxComponents)
  {
    throw std::invalid_argument("RegionGrid: components must be 1..4");
  }
  if (config.apron < 0)
  {
    throw std::invalid_argument("RegionGrid: apron must be >= 0");
  }
  const std::size_t n = this->regionCount();
  this->Ranges.resize(n * components * 2);
  for (std::size_t i = 0; i < this->Ranges.size(); i += 2)
  {
    this->Ranges[i] = std::numeric_limits<float>::infinity();
    this->Ranges[i + 1] = -std::numeric_limits<float>::infinity();
  }
  this->Forced.assign(n, 0);
}

RegionGrid RegionGrid::build(
  const VolumeView& volume, const RegionGridConfig& config, const ParallelFor& parallel)
{
  RegionGrid grid(volume.dims, volume.components, config);
  VolumeView whole = volume;
  whole.offset = glm::ivec3(0);
  grid.accumulate(whole, parallel);
  grid.compact(parallel);
  return grid;
}

namespace
{

template <typename T>
struct Accumulator
{
  // Integer accumulators in T itself keep the inner loop vectorizable.
  T lo = std::numeric_limits<T>::has_infinity ? std::numeric_limits<T>::infinity()
                                              : std::numeric_limits<T>::max();
  T hi = std::numeric_limits<T>::has_infinity ? -std::numeric_limits<T>::infinity()
                                              : std::numeric_limits<T>::lowest();
  bool sawNaN = false;
  bool sawAny = false;
};

/// Min/max over voxels [lo, hi] (inclusive, coordinates local to the view).
template <typename T>
void scanBox(const T* data, glm::ivec3 dims, int comps, glm::ivec3 lo, glm::ivec3 hi,
  Accumulator<T>* acc)
{
  const std::size_t rowLen = static_cast<std::size_t>(hi.x - lo.x + 1);
  for (int k = lo.z; k <= hi.z; ++k)
  {
    for (int j = lo.y; j <= hi.y; ++j)
    {
      const T* row = data + ((static_cast<std::size_t>(k) * dims.y + j) * dims.x + lo.x) * comps;
      for (int c = 0; c < comps; ++c)
      {
        T mn = acc[c].lo;
        T mx = acc[c].hi;
        bool nan = false;
        for (std::size_t i = 0; i < rowLen; ++i)
        {
          const T v = row[i * comps + c];
          if constexpr (std::numeric_limits<T>::has_quiet_NaN)
          {
            nan |= (v != v);
          }
          // With v NaN both comparisons fail and the accumulator stays.
          mn = v < mn ? v : mn;
          mx = mx < v ? v : mx;
        }
        acc[c].lo = mn;
        acc[c].hi = mx;
        acc[c].sawNaN |= nan;
        acc[c].sawAny = true;
      }
    }
  }
}

template <typename T>
void accumulateTyped(const VolumeView& part, const RegionGridConfig& config, glm::ivec3 counts,
  glm::ivec3 volumeDims, std::vector<float>& ranges, std::vector<std::uint8_t>& forced,
  const ParallelFor& parallel)
{
  const T* data = static_cast<const T*>(part.data);
  const glm::ivec3 S = config.regionSize;
  const int a = config.apron;
  const glm::ivec3 first = part.offset;
  const glm::ivec3 last = part.offset + part.dims - glm::ivec3(1);
  // Regions whose apron box [r*S - a, (r+1)*S + a] may meet [first, last].
  glm::ivec3 r0, r1;
  for (int ax = 0; ax < 3; ++ax)
  {
    r0[ax] = std::max(0, (first[ax] - a) / S[ax] - 1);
    r1[ax] = std::min(counts[ax] - 1, (last[ax] + a) / S[ax]);
  }
  const glm::ivec3 span = r1 - r0 + glm::ivec3(1);
  if (span.x <= 0 || span.y <= 0 || span.z <= 0)
  {
    return;
  }
  const int comps = part.components;
  const std::size_t total = static_cast<std::size_t>(span.x) * span.y * span.z;
  parallel(total, 64, [&](std::size_t begin, std::size_t end) {
    for (std::size_t n = begin; n < end; ++n)
    {
      const glm::ivec3 r(r0.x + static_cast<int>(n % span.x),
        r0.y + static_cast<int>((n / span.x) % span.y),
        r0.z + static_cast<int>(n / (static_cast<std::size_t>(span.x) * span.y)));
      glm::ivec3 lo, hi;
      bool emptyBox = false;
      for (int ax = 0; ax < 3; ++ax)
      {
        const int regionLast = std::min((r[ax] + 1) * S[ax], volumeDims[ax] - 1);
        lo[ax] = std::max({ r[ax] * S[ax] - a, 0, first[ax] }) - first[ax];
        hi[ax] = std::min({ regionLast + a, volumeDims[ax] - 1, last[ax] }) - first[ax];
        emptyBox |= lo[ax] > hi[ax];
      }
      if (emptyBox)
      {
        continue;
      }
      Accumulator<T> acc[kMaxComponents];
      scanBox(data, part.dims, comps, lo, hi, acc);
      const std::size_t region = (static_cast<std::size_t>(r.z) * counts.y + r.y) * counts.x + r.x;
      bool nan = false;
      for (int c = 0; c < comps; ++c)
      {
        float* out = &ranges[(region * comps + c) * 2];
        nan |= acc[c].sawNaN;
        if (acc[c].lo <= acc[c].hi)
        {
          out[0] = std::min(out[0], floatDown(acc[c].lo));
          out[1] = std::max(out[1], floatUp(acc[c].hi));
        }
      }
      if (nan && config.nanPolicy == NonFinitePolicy::MarkActive)
      {
        forced[region] = 1;
      }
    }
  });
}

} // namespace

void RegionGrid::accumulate(const VolumeView& part, const ParallelFor& parallel)
{
  if (part.components != this->Components)
  {
    throw std::invalid_argument("RegionGrid::accumulate: component count differs from the grid");
  }
  if (part.data == nullptr && part.voxelCount() > 0)
  {
    throw std::invalid_argument("RegionGrid::accumulate: no voxel data");
  }
  for (int ax = 0; ax < 3; ++ax)
  {
    if (part.dims[ax] < 1 || part.offset[ax] < 0 ||
      part.offset[ax] + part.dims[ax] > this->VolumeDims[ax])
    {
      throw std::invalid_argument("RegionGrid::accumulate: part lies outside the volume");
    }
  }
  switch (part.type)
  {
#define BVHV_CASE(ENUM, TYPE)                                                                      \
  case ScalarType::ENUM:                                                                           \
    accumulateTyped<TYPE>(part, this->Config, this->Counts, this->VolumeDims, this->Ranges,        \
      this->Forced, parallel);                                                                     \
    break;
    BVHV_CASE(Int8, std::int8_t)
    BVHV_CASE(UInt8, std::uint8_t)
    BVHV_CASE(Int16, std::int16_t)
    BVHV_CASE(UInt16, std::uint16_t)
    BVHV_CASE(Int32, std::int32_t)
    BVHV_CASE(UInt32, std::uint32_t)
    BVHV_CASE(Float32, float)
    BVHV_CASE(Float64, double)
#undef BVHV_CASE
  }
  this->Compact = CompactRanges(); // stale now: compact() again after the last part
  this->ForcedCount =
    static_cast<std::size_t>(std::count(this->Forced.begin(), this->Forced.end(), 1));
}

void RegionGrid::compact(const ParallelFor& parallel)
{
  this->Compact = CompactRanges();
  const std::size_t n = this->regionCount();
  if (this->Components != 1 || n == 0)
  {
    return;
  }
  // One pass: are all ranges non-empty integers, and what is their span?
  struct Part
  {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    bool exact = true;
  };
  const std::size_t chunk = 1 << 16;
  std::vector<Part> parts((n + chunk - 1) / chunk);
  const float* r = this->Ranges.data();
  parallel(parts.size(), 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c)
    {
      Part p;
      for (std::size_t i = c * chunk; i < std::min(n, (c + 1) * chunk) && p.exact; ++i)
      {
        const float lo = r[2 * i], hi = r[2 * i + 1];
        p.exact = lo <= hi && std::isfinite(lo) && std::isfinite(hi) && lo == std::nearbyint(lo) &&
          hi == std::nearbyint(hi);
        p.lo = std::min(p.lo, double(lo));
        p.hi = std::max(p.hi, double(hi));
      }
      parts[c] = p;
    }
  });
  Part all;
  for (const Part& p : parts)
  {
    all.exact = all.exact && p.exact;
    all.lo = std::min(all.lo, p.lo);
    all.hi = std::max(all.hi, p.hi);
  }
  if (!all.exact || all.hi - all.lo > 65535.0)
  {
    return;
  }
  CompactRanges c;
  c.base = all.lo;
  c.span = static_cast<int>(all.hi - all.lo) + 1;
  auto fill = [&](auto& values) {
    values.resize(2 * n);
    using V = typename std::decay_t<decltype(values)>::value_type;
    parallel(2 * n, 1 << 16, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
      {
        values[i] = static_cast<V>(double(r[i]) - c.base);
      }
    });
  };
  if (c.span <= 256)
  {
    fill(c.values8);
  }
  else
  {
    fill(c.values16);
  }
  this->Compact = std::move(c);
}

void RegionGrid::regionBounds(glm::ivec3 r, glm::ivec3& lo, glm::ivec3& hi) const
{
  for (int ax = 0; ax < 3; ++ax)
  {
    lo[ax] = r[ax] * this->Config.regionSize[ax];
    hi[ax] = std::min((r[ax] + 1) * this->Config.regionSize[ax], this->VolumeDims[ax] - 1);
  }
}

std::size_t RegionGrid::memoryBytes() const
{
  return this->Ranges.size() * sizeof(float) + this->Forced.size() +
    this->Compact.values8.size() + this->Compact.values16.size() * sizeof(std::uint16_t);
}

} // namespace bvhv
