// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file vtkBVHVolumeCostModel.h
 * @brief The region-size cost model's inputs from VTK (internal): the rays of
 * the current view and the opacity the renderer reads.
 *
 * Module/SkipCost.h counts, per candidate region size, the samples and BVH
 * node visits of the shader's skipping loop on a coarse grid of the view's
 * rays; this file makes those rays (through the renderer's display-to-world
 * transform, the volume's matrix and the image's index transform, so any
 * camera, prop matrix, spacing and direction matrix is covered) and the
 * per-sample opacity table that decides where a composite ray terminates.
 */
#ifndef vtkBVHVolumeCostModel_h
#define vtkBVHVolumeCostModel_h

#include "Activity.h"
#include "SkipCost.h"

#include <vector>

class vtkImageData;
class vtkRenderer;
class vtkVolume;
class vtkVolumeProperty;

namespace bvhv
{
namespace rendering
{

/// `n` x `n` rays over the renderer's viewport in voxel index space of
/// `input` (whose voxel grid has `dims` points), one sample of
/// `sampleDistance` (the volume's local units) per unit t, each starting
/// where it enters the voxel box; rays that miss the box are left out.
std::vector<CostRay> costRays(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input,
  glm::ivec3 dims, double sampleDistance, int n);

/// The opacity per sample the renderer reads for component `transfer` of
/// `params` (over the range makeActivityParams gave it): the scalar opacity
/// function sampled like VTK's table, corrected for the sample distance
/// (1 - (1 - a)^(sampleDistance / ScalarOpacityUnitDistance)). Gradient
/// opacity is left out: an estimate of where rays terminate, not a render.
OpacityTable shownOpacity(
  vtkVolumeProperty* property, const ActivityParams& params, int transfer, double sampleDistance);

} // namespace rendering
} // namespace bvhv

#endif
