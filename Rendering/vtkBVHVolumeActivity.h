// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file vtkBVHVolumeActivity.h
 * @brief What the GPU mapper will sample, translated into the core's terms (internal).
 *
 * makeVolumeView: the input scalars (of a vtkImageData or vtkRectilinearGrid)
 * as a bvhv::VolumeView (voxel index space of the volume texture: point dims
 * for point data, cell dims for cell data).
 *
 * makeActivityParams / fillOpacityTables: the blend mode and the opacity lookups VTK's GPU
 * mapper builds (vtkVolumeInputHelper): one table per component when
 * components are independent, else table 0 read at the last component; the
 * table spans the data range of that component (ScalarOpacityRangeType
 * SCALAR, the default) or the function's range (NATIVE) and has at least 1024
 * entries, so the activity table is bvhv::conservativeTable over the same
 * range. Also returns a key that changes exactly when one of these inputs
 * does (the opacity functions, isovalues, blend mode and ranges; not the
 * colour functions).
 */
#ifndef vtkBVHVolumeActivity_h
#define vtkBVHVolumeActivity_h

#include "Activity.h"
#include "VolumeView.h"

#include <string>

class vtkDataArray;
class vtkDataSet;
class vtkGPUVolumeRayCastMapper;
class vtkVolumeProperty;

namespace bvhv
{
namespace rendering
{

/// Empty string on success, else why the scalars cannot be skipped over.
std::string makeVolumeView(
  vtkDataSet* input, vtkDataArray* scalars, int cellFlag, VolumeView& view);

/// Shading or gradient opacity reads gradients (central differences).
bool needsGradients(vtkVolumeProperty* property, int components);

/// Empty string on success, else why the property cannot be skipped over.
/// Cheap (no table is sampled): the transfers carry their component and the
/// range their table spans; fillOpacityTables samples the tables.
std::string makeActivityParams(vtkGPUVolumeRayCastMapper* mapper, vtkVolumeProperty* property,
  vtkDataArray* scalars, ActivityParams& params, std::string& key);

/// Samples the conservative table of every transfer of `params` (as
/// returned by makeActivityParams for the same property).
void fillOpacityTables(vtkVolumeProperty* property, ActivityParams& params);

} // namespace rendering
} // namespace bvhv

#endif
