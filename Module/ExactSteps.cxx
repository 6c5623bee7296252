// SPDX-License-Identifier: BSD-3-Clause
#include "ExactSteps.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bvhv
{

namespace
{

constexpr std::uint32_t kUnbounded = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t kHidden = 0x800000u;   // 2^23: the smallest mantissa of a binade
constexpr std::uint32_t kTop = 0xFFFFFFu;      // 2^24 - 1: the largest
constexpr float kMaxRatio = 4194304.0f;        // 2^22: beyond it, single additions

/// floor(num / den) or less, never more, the way the shader computes it: a
/// float quotient (a GPU's need not be correctly rounded) shrunk by 1e-6,
/// then checked with an integer product. Smaller only costs one more run.
std::uint32_t quotientAtMost(std::uint32_t num, std::uint32_t den)
{
  const float q = float(num) / float(den) * 0.999999f;
  const std::uint32_t k = q > 0.0f ? std::uint32_t(q) : 0u;
  return std::uint64_t(k) * den <= num ? k : 0u;
}

} // namespace

BinadeRun binadeRun(float p, float d)
{
  const std::uint32_t b = floatBits(p);
  // An addition that leaves p as it is leaves it so for ever: d = 0 (but
  // -0 + +0 = +0), |d| below half an ulp, p infinite, or, on a GL that
  // flushes denormals, a denormal d.
  if (floatBits(p + d) == b)
  {
    return { kUnbounded, 0 };
  }
  const std::uint32_t ex = (b >> 23) & 0xFFu;
  if (ex < 24u || ex == 255u)
  {
    return { 0u, 0 }; // zero, denormal, tiny or NaN: one ordinary addition
  }
  // The change of |p| per addition, in units of p's ulp 2^(ex - 150): a
  // power-of-two scale, exact below the guard.
  const float e = (b >> 31) ? -d : d;
  const float delta = e * bitsFloat((277u - ex) << 23);
  if (!(std::fabs(delta) < kMaxRatio))
  {
    return { 0u, 0 };
  }
  const float r = std::nearbyint(delta); // round to nearest even (the default mode)
  if (std::fabs(delta - r) == 0.5f)
  {
    return { 0u, 0 }; // a tie: the rounding would depend on the mantissa's parity
  }
  const std::int32_t step = std::int32_t(r);
  const std::uint32_t m = (b & 0x7FFFFFu) | kHidden;
  // Conservative edges: every exact sum stays at least half an ulp inside
  // the binade, so it rounds on this binade's grid.
  if (step > 0)
  {
    return { quotientAtMost(kTop - m, std::uint32_t(step)), step };
  }
  if (step < 0)
  {
    return { m > kHidden ? quotientAtMost(m - kHidden - 1u, std::uint32_t(-step)) : 0u, step };
  }
  // |d| below half an ulp and still p moved: going down from the binade's
  // bottom edge, onto the finer grid below.
  return { 0u, 0 };
}

glm::vec3 advanceExact(glm::vec3 p, glm::vec3 d, std::uint32_t n, std::uint32_t* loops)
{
  std::uint32_t count = 0;
  while (n > 0)
  {
    const BinadeRun rx = binadeRun(p.x, d.x);
    const BinadeRun ry = binadeRun(p.y, d.y);
    const BinadeRun rz = binadeRun(p.z, d.z);
    const std::uint32_t k = std::min({ n, rx.steps, ry.steps, rz.steps });
    if (k == 0)
    {
      p.x += d.x;
      p.y += d.y;
      p.z += d.z;
      n -= 1;
    }
    else
    {
      // |k * step| < 2^24: the mantissa field absorbs it without a carry.
      p.x = bitsFloat(floatBits(p.x) + std::uint32_t(std::int64_t(k) * rx.mantissaStep));
      p.y = bitsFloat(floatBits(p.y) + std::uint32_t(std::int64_t(k) * ry.mantissaStep));
      p.z = bitsFloat(floatBits(p.z) + std::uint32_t(std::int64_t(k) * rz.mantissaStep));
      n -= k;
    }
    ++count;
  }
  if (loops)
  {
    *loops = count;
  }
  return p;
}

} // namespace bvhv
