// SPDX-License-Identifier: BSD-3-Clause
/// @file ExactSteps.h
/// @brief n float additions p += d in O(binades) operations, bit for bit.
///
/// The stock ray caster advances its sample position one float addition at a
/// time (`g_dataPos += g_dirStep`). To jump over empty space and still take
/// every later sample at the stock position, the shader must land on the
/// position those n additions give: the multiply p + n * d rounds
/// differently. The shader's plain exact jump repeats the additions (O(n)).
///
/// This is the same result in O(binades crossed). While p stays in one binade
/// [2^E, 2^(E+1)) its float grid has one spacing u = ulp(p), p = M u with M
/// an integer in [2^23, 2^24), and one addition gives u * RNE(M + d/u). When
/// d/u is not an exact half-integer, RNE(M + d/u) = M + RNE(d/u): every
/// addition adds the same integer r = RNE(d/u) to the mantissa, for as long
/// as the exact sums stay inside the binade. So a whole run of k additions
/// is one integer add on p's bits. At a binade edge (or for zero, denormal,
/// tiny p, or a tie) one ordinary float addition is taken, exactly as the
/// stock loop takes it. The three components of a position move in
/// lock-step (the run is the shortest of the three).
///
/// The GLSL twin is bvhAdvanceExact in Rendering/glsl/vtkBVHVolumeQueryFS.glsl
/// (the same rules, branch-free over the three components);
/// Testing/Core/TestExactSteps.cxx checks this against the additions, and
/// Testing/GLSL/TestGlslExactSteps.cxx checks the shader against its own
/// additions and this against the CPU's.
#pragma once

#include <glm/vec3.hpp>

#include <cstdint>
#include <cstring>

namespace bvhv
{

/// A float's bit pattern, and back.
inline std::uint32_t floatBits(float f)
{
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
inline float bitsFloat(std::uint32_t b)
{
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

/// One component's run: the next `steps` additions of d to p each add
/// `mantissaStep` to p's bit pattern (0: p does not change). steps == 0
/// means the next addition must be taken as an ordinary float addition.
struct BinadeRun
{
  std::uint32_t steps;
  std::int32_t mantissaStep;
};

/// The run of additions of `d` from `p` that stay inside p's binade (see the
/// file comment; conservative: a run may stop one addition early).
BinadeRun binadeRun(float p, float d);

/// p after n additions of d, bit-identical to `for (n) p += d` in IEEE
/// binary32 round-to-nearest-even with no fused or reordered operations.
/// `loops`, when given, receives the number of runs plus single additions
/// taken (the cost; the plain loop's is n).
glm::vec3 advanceExact(glm::vec3 p, glm::vec3 d, std::uint32_t n, std::uint32_t* loops = nullptr);

} // namespace bvhv
