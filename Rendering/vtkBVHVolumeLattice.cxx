// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeLattice.h"

#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkShaderProgram.h"

#include <algorithm>

namespace bvhv
{
namespace rendering
{

LatticeDecision wholeVolumeLattice(
  vtkImageData* piece, const int whole[6], const std::string& mapperReason, Lattice& out)
{
  LatticeDecision d;
  const int* w = whole;
  if (!piece || w[0] > w[1] || w[2] > w[3] || w[4] > w[5])
  {
    return d; // unset: nothing to apply, nothing to warn about
  }
  int e[6];
  piece->GetExtent(e);
  const bool same = std::equal(e, e + 6, w);
  const bool inside = e[0] >= w[0] && e[1] <= w[1] && e[2] >= w[2] && e[3] <= w[3] &&
    e[4] >= w[4] && e[5] <= w[5];
  if (same)
  {
    // The input is the whole volume: the stock rays are the whole volume's.
    return d;
  }
  if (!inside)
  {
    d.reason = "the input's extent is not inside WholeVolumeExtent";
  }
  else if (!mapperReason.empty())
  {
    d.reason = mapperReason;
  }
  else if (piece->GetDirectionMatrix() && !piece->GetDirectionMatrix()->IsIdentity())
  {
    d.reason = "a direction matrix other than the identity";
  }
  if (!d.reason.empty())
  {
    return d;
  }
  double origin[3], spacing[3];
  piece->GetOrigin(origin);
  piece->GetSpacing(spacing);
  for (int a = 0; a < 3; ++a)
  {
    out.scale[a] = static_cast<float>(1.0 / spacing[a]);
    out.shift[a] = static_cast<float>(-origin[a] / spacing[a]);
    out.wholeMin[a] = static_cast<float>(w[2 * a]);
    out.wholeMax[a] = static_cast<float>(w[2 * a + 1]);
    out.pieceMin[a] = static_cast<float>(e[2 * a]);
    out.pieceMax[a] = static_cast<float>(e[2 * a + 1]);
  }
  d.applies = true;
  return d;
}

void setLatticeUniforms(vtkShaderProgram* program, const Lattice& lattice)
{
  program->SetUniform3f("in_bvhLatScale", lattice.scale);
  program->SetUniform3f("in_bvhLatShift", lattice.shift);
  program->SetUniform3f("in_bvhLatWholeMin", lattice.wholeMin);
  program->SetUniform3f("in_bvhLatWholeMax", lattice.wholeMax);
  program->SetUniform3f("in_bvhLatPieceMin", lattice.pieceMin);
  program->SetUniform3f("in_bvhLatPieceMax", lattice.pieceMax);
}

} // namespace rendering
} // namespace bvhv
