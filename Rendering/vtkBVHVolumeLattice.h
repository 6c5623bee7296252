// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file vtkBVHVolumeLattice.h
 * @brief Whether a piece of a distributed volume samples on the whole volume's lattice (internal).
 *
 * A piece rendered alone starts its rays on its own bounding box, so its
 * samples fall between the whole volume's and the composited image differs
 * from one render of the whole. With WholeVolumeExtent set, the ray start is
 * moved onto the whole volume's lattice (vtkBVHVolumeLatticeFS.glsl); this
 * file decides whether that is possible for the input and holds the
 * uniforms' values. Skipping is independent of it.
 */
#ifndef vtkBVHVolumeLattice_h
#define vtkBVHVolumeLattice_h

#include <string>

class vtkImageData;
class vtkShaderProgram;

namespace bvhv
{
namespace rendering
{

/// The uniforms of vtkBVHVolumeLatticeFS.glsl: world to index (scale,
/// shift) and the whole and piece extents in index space.
struct Lattice
{
  float scale[3] = { 1.f, 1.f, 1.f };
  float shift[3] = { 0.f, 0.f, 0.f };
  float wholeMin[3] = { 0.f, 0.f, 0.f };
  float wholeMax[3] = { 0.f, 0.f, 0.f };
  float pieceMin[3] = { 0.f, 0.f, 0.f };
  float pieceMax[3] = { 0.f, 0.f, 0.f };
};

struct LatticeDecision
{
  bool applies = false;
  std::string reason; ///< why it does not, when WholeVolumeExtent is set; else empty
};

/// Whether `piece` (the mapper's input) samples on the lattice of the volume
/// whose extent is `whole` (WholeVolumeExtent; an empty extent means unset).
/// `mapperReason` is the mapper's own reason it cannot (several inputs,
/// clipping planes, a partitioned texture), checked after the extents. On
/// success `out` holds the uniforms. A piece equal to the whole volume
/// does not apply and gives no reason: its rays already are the whole's.
LatticeDecision wholeVolumeLattice(
  vtkImageData* piece, const int whole[6], const std::string& mapperReason, Lattice& out);

/// Sets the uniforms of vtkBVHVolumeLatticeFS.glsl.
void setLatticeUniforms(vtkShaderProgram* program, const Lattice& lattice);

} // namespace rendering
} // namespace bvhv

#endif
