// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkBVHMultiBlockVolumeMapper
 * @brief vtkMultiBlockVolumeMapper whose blocks render with vtkBVHVolumeMapper.
 *
 * VTK renders a vtkMultiBlockDataSet or vtkPartitionedDataSet of images
 * with vtkMultiBlockVolumeMapper: a vtkSmartVolumeMapper per block, drawn
 * back to front. This subclass is that mapper, unchanged, except that the
 * GPU mappers of its smart mappers are vtkBVHVolumeMapper (empty-space
 * skipping per block): during a Render() that follows a change of the
 * input (where the superclass makes its smart mappers)
 * vtkBVHVolumeObjectFactory's override is installed, and removed again
 * unless it was installed before; other renders leave the factories alone.
 * Nothing else in the process is affected.
 *
 * The skipping settings of every block mapper are those of the Prototype, a
 * vtkBVHVolumeMapper that never renders (its own by default; SetPrototype()
 * shares another's): EmptySpaceSkipping, RegionSize, RegionSizeByCost,
 * CostModelNodeWeight, CostModelEditInterval, CostModelInBackground, ClusteringMethod,
 * MaxEmptyFraction, TightBoxes, MaxActiveFraction, Threading, the
 * diagnostic modes, InLoopRequery, ExactSamplePositions, IntervalsPerQuery
 * and IntervalMergeGap are copied to each block mapper when it is made and
 * before every render. All other
 * mapper settings (sample distances, jittering, blending, cropping, vector
 * mode, render mode) are the superclass's and its smart mappers', as for
 * vtkMultiBlockVolumeMapper, so both render the same image.
 *
 * @code{.py}
 * mapper = bvhvolume.vtkBVHMultiBlockVolumeMapper()
 * mapper.SetInputDataObject(blocks)           # vtkMultiBlockDataSet of images
 * mapper.GetPrototype().SetRegionSize(16)     # every block's
 * ... render ...
 * for i in range(mapper.GetNumberOfRenderedMappers()):
 *     m = mapper.GetRenderedMapper(i)         # the blocks drawn, back to front
 *     print(m.GetNumberOfActiveRegions(), m.GetSkippingStatus())
 * @endcode
 */
#ifndef vtkBVHMultiBlockVolumeMapper_h
#define vtkBVHMultiBlockVolumeMapper_h

#include "vtkBVHVolumeRenderingModule.h" // for export macro
#include "vtkMultiBlockVolumeMapper.h"
#include "vtkSmartPointer.h" // for vtkSmartPointer
#include "vtkWeakPointer.h"  // for vtkWeakPointer

#include <vector> // for std::vector

class vtkBVHVolumeMapper;

class VTKBVHVOLUMERENDERING_EXPORT vtkBVHMultiBlockVolumeMapper : public vtkMultiBlockVolumeMapper
{
public:
  static vtkBVHMultiBlockVolumeMapper* New();
  vtkTypeMacro(vtkBVHMultiBlockVolumeMapper, vtkMultiBlockVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The mapper whose skipping settings every block mapper takes (never
  /// rendered by this mapper). Null is refused with an error.
  void SetPrototype(vtkBVHVolumeMapper* prototype);
  vtkBVHVolumeMapper* GetPrototype();
  ///@}

  /// Copies the Prototype's skipping settings to `to` (what this mapper does
  /// to each block mapper before every render).
  static void CopySkippingSettings(vtkBVHVolumeMapper* from, vtkBVHVolumeMapper* to);

  ///@{
  /// The block mappers that still exist: two per block (vtkSmartVolumeMapper
  /// makes a full- and a low-resolution GPU mapper; the second renders only
  /// in its interactive low-resolution mode), in the order they were made.
  int GetNumberOfBlockMappers();
  vtkBVHVolumeMapper* GetBlockMapper(int index);
  ///@}

  ///@{
  /// The block mappers that rendered during the last Render(), in the order
  /// they rendered (back to front). Their statistics are those of the last
  /// frame.
  int GetNumberOfRenderedMappers();
  vtkBVHVolumeMapper* GetRenderedMapper(int index);
  ///@}

  /// The superclass's Render() between a VolumeMapperRenderStartEvent and a
  /// VolumeMapperRenderEndEvent (as vtkGPUVolumeRayCastMapper fires them),
  /// with the override in place. No input, or an input with more than one
  /// block that is neither an image nor a rectilinear grid (where
  /// vtkMultiBlockVolumeMapper dereferences a null image): an error, nothing
  /// drawn. One such block is ignored with the superclass's error.
  void Render(vtkRenderer* ren, vtkVolume* vol) override;

protected:
  vtkBVHMultiBlockVolumeMapper();
  ~vtkBVHMultiBlockVolumeMapper() override;

private:
  vtkBVHMultiBlockVolumeMapper(const vtkBVHMultiBlockVolumeMapper&) = delete;
  void operator=(const vtkBVHMultiBlockVolumeMapper&) = delete;

  /// vtkBVHVolumeObjectFactory's creation callback during Render().
  static void OnMapperCreated(vtkBVHVolumeMapper* mapper, void* self);
  /// A block mapper's VolumeMapperRenderEndEvent.
  void OnBlockRendered(vtkObject* caller, unsigned long event, void* data);
  void PruneBlockMappers();

  vtkSmartPointer<vtkBVHVolumeMapper> Prototype;
  struct Block
  {
    vtkWeakPointer<vtkBVHVolumeMapper> Mapper;
    unsigned long Observer = 0;
  };
  std::vector<Block> Blocks;
  std::vector<vtkWeakPointer<vtkBVHVolumeMapper>> Rendered;
  bool InRender = false;
  vtkMTimeType CheckedInputTime = 0;
  int UnsupportedBlocks = 0;
};

#endif
