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

std::size_t regionCount(glm::ivec3 dims, int size)
{
  return std::size_t(regionsAlongAxis(dims.x, size)) * regionsAlongAxis(dims.y, size) *
    regionsAlongAxis(dims.z, size);
}

int automaticRegionSize(glm::ivec3 dims)
{
  int size = 8;
  while (size < kAutoRegionMaxSize && regionCount(dims, size) > kAutoRegionLimit)
  {
    size *= 2;
  }
  return size;
}

bool tightBoxesApply(glm::ivec3 dims, int size)
{
  return size >= 4 && size % 2 == 0 && regionCount(dims, size / 2) <= kTightRegionLimit;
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
constexpr T lowestStart()
{
  return std::numeric_limits<T>::has_infinity ? std::numeric_limits<T>::infinity()
                                              : std::numeric_limits<T>::max();
}
template <typename T>
constexpr T highestStart()
{
  return std::numeric_limits<T>::has_infinity ? -std::numeric_limits<T>::infinity()
                                              : std::numeric_limits<T>::lowest();
}

/// Elementwise min/max (and NaN flags) of `row` into the accumulator rows.
/// With v NaN both comparisons fail and the accumulators stay.
template <typename T>
void foldRow(const T* row, std::size_t n, T* mn, T* mx, std::uint8_t* nan)
{
  for (std::size_t i = 0; i < n; ++i)
  {
    const T v = row[i];
    mn[i] = v < mn[i] ? v : mn[i];
    mx[i] = mx[i] < v ? v : mx[i];
  }
  if constexpr (std::numeric_limits<T>::has_quiet_NaN)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      nan[i] |= static_cast<std::uint8_t>(row[i] != row[i]);
    }
  }
}

/// Widens one region's ranges (`out`: lo, hi per component) by the folded
/// row's entries xlo..xhi (per component, interleaved); true when one of
/// them saw a NaN.
template <typename T>
bool widenRegion(const T* mn, const T* mx, const std::uint8_t* nan, int xlo, int xhi, int comps,
  float* out)
{
  bool sawNaN = false;
  for (int c = 0; c < comps; ++c)
  {
    T lo = lowestStart<T>(), hi = highestStart<T>();
    for (int i = xlo; i <= xhi; ++i)
    {
      const std::size_t e = static_cast<std::size_t>(i) * comps + c;
      lo = mn[e] < lo ? mn[e] : lo;
      hi = hi < mx[e] ? mx[e] : hi;
      sawNaN |= nan[e] != 0;
    }
    if (lo <= hi)
    {
      out[2 * c] = std::min(out[2 * c], floatDown(lo));
      out[2 * c + 1] = std::max(out[2 * c + 1], floatUp(hi));
    }
  }
  return sawNaN;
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
  // Region r's apron window along an axis, local to the part; empty when lo > hi.
  auto window = [&](int ax, int r, int& lo, int& hi) {
    const int regionLast = std::min((r + 1) * S[ax], volumeDims[ax] - 1);
    lo = std::max({ r * S[ax] - a, 0, first[ax] }) - first[ax];
    hi = std::min({ regionLast + a, volumeDims[ax] - 1, last[ax] }) - first[ax];
  };
  const int comps = part.components;
  const std::size_t rowLen = static_cast<std::size_t>(part.dims.x) * comps;
  // One task per (region y, region z): the elementwise min/max of the whole
  // rows in its y and z windows (long contiguous loops), then each region's
  // x window of that one row. Same ranges as scanning every region's box.
  const std::size_t tasks = static_cast<std::size_t>(span.y) * span.z;
  parallel(tasks, 1, [&](std::size_t begin, std::size_t end) {
    std::vector<T> mn(rowLen), mx(rowLen);
    std::vector<std::uint8_t> nan(rowLen);
    for (std::size_t t = begin; t < end; ++t)
    {
      const int ry = r0.y + static_cast<int>(t % span.y);
      const int rz = r0.z + static_cast<int>(t / span.y);
      int ylo, yhi, zlo, zhi;
      window(1, ry, ylo, yhi);
      window(2, rz, zlo, zhi);
      if (ylo > yhi || zlo > zhi)
      {
        continue;
      }
      std::fill(mn.begin(), mn.end(), lowestStart<T>());
      std::fill(mx.begin(), mx.end(), highestStart<T>());
      std::fill(nan.begin(), nan.end(), std::uint8_t(0));
      for (int k = zlo; k <= zhi; ++k)
      {
        for (int j = ylo; j <= yhi; ++j)
        {
          foldRow(data + (static_cast<std::size_t>(k) * part.dims.y + j) * rowLen, rowLen,
            mn.data(), mx.data(), nan.data());
        }
      }
      for (int rx = r0.x; rx <= r1.x; ++rx)
      {
        int xlo, xhi;
        window(0, rx, xlo, xhi);
        if (xlo <= xhi)
        {
          const std::size_t region =
            (static_cast<std::size_t>(rz) * counts.y + ry) * counts.x + rx;
          const bool sawNaN = widenRegion(mn.data(), mx.data(), nan.data(), xlo, xhi, comps,
            &ranges[region * comps * 2]);
          if (sawNaN && config.nanPolicy == NonFinitePolicy::MarkActive)
          {
            forced[region] = 1;
          }
        }
      }
    }
  });
}

} // namespace

RegionGrid RegionGrid::coarsened(int factor, const ParallelFor& parallel) const
{
  if (factor < 1)
  {
    throw std::invalid_argument("RegionGrid::coarsened: factor must be >= 1");
  }
  RegionGridConfig config = this->Config;
  config.regionSize *= factor;
  RegionGrid coarse(this->VolumeDims, this->Components, config);
  const glm::ivec3 fine = this->Counts;
  const glm::ivec3 counts = coarse.Counts;
  const int comps = this->Components;
  const std::size_t rows = static_cast<std::size_t>(counts.y) * counts.z;
  parallel(rows, 16, [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t)
    {
      const int ry = static_cast<int>(t % counts.y);
      const int rz = static_cast<int>(t / counts.y);
      for (int rx = 0; rx < counts.x; ++rx)
      {
        const std::size_t out = coarse.index(glm::ivec3(rx, ry, rz));
        float* o = &coarse.Ranges[out * comps * 2];
        std::uint8_t forced = 0;
        for (int z = rz * factor; z < std::min(fine.z, (rz + 1) * factor); ++z)
        {
          for (int y = ry * factor; y < std::min(fine.y, (ry + 1) * factor); ++y)
          {
            for (int x = rx * factor; x < std::min(fine.x, (rx + 1) * factor); ++x)
            {
              const std::size_t in = this->index(glm::ivec3(x, y, z));
              const float* r = &this->Ranges[in * comps * 2];
              for (int c = 0; c < comps; ++c)
              {
                o[2 * c] = std::min(o[2 * c], r[2 * c]);
                o[2 * c + 1] = std::max(o[2 * c + 1], r[2 * c + 1]);
              }
              forced |= this->Forced[in];
            }
          }
        }
        coarse.Forced[out] = forced;
      }
    }
  });
  coarse.ForcedCount =
    static_cast<std::size_t>(std::count(coarse.Forced.begin(), coarse.Forced.end(), 1));
  coarse.compact(parallel); // as build() does: coarse ranges can be exact where fine were not
  return coarse;
}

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
