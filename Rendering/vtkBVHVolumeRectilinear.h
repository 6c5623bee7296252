// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file vtkBVHVolumeRectilinear.h
 * @brief Skipping on a vtkRectilinearGrid (internal).
 *
 * VTK's ray caster (vtkVolumeShaderComposer, the same in 9.1 and 9.2) marches
 * a rectilinear grid's rays in a uniform texture box and maps each sample
 * through the grid's coordinates: the sample's position, taken to dataset
 * coordinates by in_volumeMatrix[0] * in_textureDatasetMatrix[0], is searched
 * in each axis's coordinate list, and the cell it falls in (with its
 * parametric coordinate) gives the texture coordinate it reads. Along each
 * axis that map is monotone, so a box of voxel indices [lo, hi] is read only
 * by samples whose dataset coordinate lies between the coordinates of those
 * indices: an axis-aligned box there too, in which the ray is a straight
 * line. The shader (BVH_RECTILINEAR) therefore walks the BVH in those
 * coordinates, with node bounds mapped on the CPU (float bits in the
 * two-texel layout 0).
 *
 * The mapped box is one voxel wider than [lo, hi] on every interior face
 * (the stock lookup reads half a voxel off the point the coordinate names,
 * (ijk + pcoords) / dims, and the rest is margin for the float comparison);
 * faces on the grid's boundary move out to +-kRectilinearOutside, as in
 * vtkBVHVolumeQueryFS's bvhWiden.
 */
#ifndef vtkBVHVolumeRectilinear_h
#define vtkBVHVolumeRectilinear_h

#include "LinearBvh.h"

#include <string>
#include <vector>

class vtkRectilinearGrid;
class vtkVolume;

namespace bvhv
{
namespace rendering
{

/// Boundary faces of mapped boxes (dataset coordinates can be large).
constexpr float kRectilinearOutside = 1.0e30f;

/// A rectilinear grid's coordinates per axis (point i of axis a at axis[a][i]).
struct AxisCoordinates
{
  std::vector<double> axis[3];
  bool operator==(const AxisCoordinates& o) const
  {
    return axis[0] == o.axis[0] && axis[1] == o.axis[1] && axis[2] == o.axis[2];
  }
  bool operator!=(const AxisCoordinates& o) const { return !(*this == o); }
};

/// Empty on success (`out` holds the coordinates), else why `grid`, drawn by
/// `vol`, is not skipped over.
std::string rectilinearAxes(
  vtkRectilinearGrid* grid, vtkVolume* vol, int cellFlag, AxisCoordinates& out);

/// `nodes` (voxel-index bounds) with each bound replaced by the float bits of
/// its mapped, widened coordinate (see the file comment).
void mapNodeBounds(const AxisCoordinates& axes, std::vector<GpuBvhNode>& nodes);

} // namespace rendering
} // namespace bvhv

#endif
