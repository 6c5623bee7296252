// SPDX-License-Identifier: BSD-3-Clause
#include "Activity.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace bvhv
{

const char* blendModeName(BlendMode mode)
{
  switch (mode)
  {
    case BlendMode::Composite:
      return "composite";
    case BlendMode::MaximumIntensity:
      return "mip";
    case BlendMode::MinimumIntensity:
      return "minip";
    case BlendMode::AverageIntensity:
      return "average";
    case BlendMode::Additive:
      return "additive";
    case BlendMode::Isosurface:
      return "isosurface";
    case BlendMode::Slice:
      return "slice";
  }
  return "?";
}

namespace
{

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One component's rule, prepared once per TF so each region costs O(1)
/// (O(log k) for k isovalues).
struct ComponentRule
{
  int component = 0;
  BlendMode blend = BlendMode::Composite;
  OpacityQuery query;
  const std::vector<double>* isoValues = nullptr;
  double avgLo = -kInf;
  double avgHi = kInf;

  bool active(ValueRange r) const
  {
    if (r.empty())
    {
      return false;
    }
    switch (this->blend)
    {
      case BlendMode::Composite:
      case BlendMode::Additive:
        return this->query.anyPositive(r.lo, r.hi);
      case BlendMode::MaximumIntensity:
        return this->query.anyPositive(-kInf, r.hi);
      case BlendMode::MinimumIntensity:
        return this->query.anyPositive(r.lo, kInf);
      case BlendMode::AverageIntensity:
        return r.lo <= this->avgHi && r.hi >= this->avgLo;
      case BlendMode::Isosurface:
      {
        auto it = std::lower_bound(this->isoValues->begin(), this->isoValues->end(), double(r.lo));
        return it != this->isoValues->end() && *it <= r.hi;
      }
      case BlendMode::Slice:
        return true;
    }
    return true;
  }
};

/// Sets each region's bit to forcedActive || rule(region), whole words per
/// task so parallel chunks never share a word. The forced flags are read
/// only when the grid has any.
template <typename Rule>
void fillWords(ActivityMask& mask, const RegionGrid& grid, const ParallelFor& parallel, Rule&& rule)
{
  const std::size_t n = grid.regionCount();
  const bool forced = grid.forcedActiveCount() > 0;
  std::vector<std::uint64_t>& words = mask.words();
  parallel(words.size(), 1024, [&](std::size_t wb, std::size_t we) {
    for (std::size_t w = wb; w < we; ++w)
    {
      std::uint64_t bits = 0;
      const std::size_t base = w * 64;
      const std::size_t end = std::min(n, base + 64);
      for (std::size_t i = base; i < end; ++i)
      {
        const bool on = (forced && grid.forcedActive(i)) || rule(i);
        bits |= std::uint64_t(on) << (i - base);
      }
      words[w] = bits;
    }
  });
}

/// The compact path tabulates every value of the grid's span per TF: worth
/// it when there are at least this many regions per value.
constexpr std::size_t kCompactRegionsPerValue = 4;

void checkComponent(int c, const RegionGrid& grid)
{
  if (c < 0 || c >= grid.components())
  {
    throw std::invalid_argument("computeActivity: component " + std::to_string(c) +
      " out of range for " + std::to_string(grid.components()) + " components");
  }
}

} // namespace

ActivityMask computeActivity(
  const RegionGrid& grid, const ActivityParams& params, const ParallelFor& parallel)
{
  ActivityMask mask(grid.regionCounts(), params.blend == BlendMode::Slice);
  if (params.blend == BlendMode::Slice)
  {
    return mask;
  }

  std::vector<double> isoSorted;
  std::vector<ComponentRule> rules;
  if (params.blend == BlendMode::Isosurface)
  {
    checkComponent(params.isoComponent, grid);
    isoSorted = params.isoValues;
    std::sort(isoSorted.begin(), isoSorted.end());
    ComponentRule rule;
    rule.component = params.isoComponent;
    rule.blend = params.blend;
    rule.isoValues = &isoSorted;
    rules.push_back(rule);
  }
  else
  {
    if (params.transfers.empty())
    {
      throw std::invalid_argument("computeActivity: no transfer function given");
    }
    for (const ComponentTransfer& t : params.transfers)
    {
      checkComponent(t.component, grid);
      ComponentRule rule;
      rule.component = t.component;
      rule.blend = params.blend;
      if (params.blend != BlendMode::AverageIntensity)
      {
        rule.query = OpacityQuery(t.opacity);
      }
      rule.avgLo = params.averageLo;
      rule.avgHi = params.averageHi;
      rules.push_back(std::move(rule));
    }
  }

  if (rules.size() == 1 && grid.components() == 1 && rules[0].blend != BlendMode::Isosurface &&
    rules[0].blend != BlendMode::AverageIntensity)
  {
    // The common case (one component, one table): the rule reduces to one
    // query interval per region, read straight from the interleaved ranges.
    const ComponentRule& rule = rules[0];
    const bool useLo = rule.blend != BlendMode::MaximumIntensity;
    const bool useHi = rule.blend != BlendMode::MinimumIntensity;
    const CompactRanges& compact = grid.compactRanges();
    if (!compact.empty() &&
      grid.regionCount() >= kCompactRegionsPerValue * static_cast<std::size_t>(compact.span))
    {
      // 8/16-bit ranges: two table lookups per region (the query split into
      // its lo and hi halves, tabulated for every value the grid holds).
      std::vector<std::uint32_t> from(static_cast<std::size_t>(compact.span));
      std::vector<std::uint32_t> through(from.size());
      for (std::size_t q = 0; q < from.size(); ++q)
      {
        const double v = compact.base + static_cast<double>(q);
        from[q] = static_cast<std::uint32_t>(rule.query.countFrom(useLo ? v : -kInf));
        through[q] = static_cast<std::uint32_t>(rule.query.countThrough(useHi ? v : kInf));
      }
      // Region i is active when through[hi_i] > from[lo_i].
      auto run = [&](const auto* values) {
        const std::uint32_t* f = from.data();
        const std::uint32_t* t = through.data();
        fillWords(mask, grid, parallel,
          [&](std::size_t i) { return t[values[2 * i + 1]] > f[values[2 * i]]; });
      };
      if (!compact.values8.empty())
      {
        run(compact.values8.data());
      }
      else
      {
        run(compact.values16.data());
      }
      return mask;
    }
    const float* ranges = grid.ranges().data();
    fillWords(mask, grid, parallel, [&](std::size_t i) {
      const float lo = ranges[2 * i], hi = ranges[2 * i + 1];
      return lo <= hi && rule.query.anyPositive(useLo ? lo : -kInf, useHi ? hi : kInf);
    });
  }
  else
  {
    fillWords(mask, grid, parallel, [&](std::size_t i) {
      for (const ComponentRule& rule : rules)
      {
        if (rule.active(grid.range(i, rule.component)))
        {
          return true;
        }
      }
      return false;
    });
  }
  return mask;
}

} // namespace bvhv
