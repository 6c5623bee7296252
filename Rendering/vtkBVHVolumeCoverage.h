// SPDX-License-Identifier: BSD-3-Clause
// vtkBVHVolumeMapper's screen coverage (internal; the probe BVHV_COVERAGE=1,
// off by default): per frame, the cells of
// the renderer's viewport that some BVH leaf's screen rectangle reaches
// (Module/ScreenCoverage.h), as a texture the ray start reads
// (vtkBVHVolumeDecFS.glsl bvhCovered): a ray in a cell no leaf reaches
// leaves its walk out.
#ifndef vtkBVHVolumeCoverage_h
#define vtkBVHVolumeCoverage_h

#include "vtkSmartPointer.h"
#include "vtkWeakPointer.h"

#include "LinearBvh.h"
#include "ScreenCoverage.h"

#include <string>
#include <vector>

class vtkImageData;
class vtkRenderer;
class vtkTextureObject;
class vtkVolume;
class vtkWindow;

namespace bvhv::rendering
{

/// BVHV_COVERAGE=1 turns the coverage on: a probe, off by default since its
/// first timing (an NVIDIA H200, 2026-12-24: 2-8% slower frames, the CPU pass
/// about all of it; gpu-opt-notes-2026-12-22.md, "Twenty-seventh session").
bool coverageProbe();

class Coverage
{
public:
  /// Brings the texture up to date for this frame's camera, viewport, volume
  /// matrix and tree; `dims` is the input's voxel grid and `stepVoxels` the
  /// longest step in voxels along any axis (boundary boxes reach that far
  /// out, twice, plus two voxels: VTK samples a little outside the volume).
  /// False (with `error`) when the texture could not be made.
  bool update(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input, const LinearBvh& tree,
    const int dims[3], double stepVoxels, std::string& error);
  vtkTextureObject* texture() const;
  int cellsX() const { return this->Grid.cellsX; }
  int cellsY() const { return this->Grid.cellsY; }
  /// Frees the texture if it lives in `window` (or whatever window with null).
  void release(vtkWindow* window);

private:
  vtkSmartPointer<vtkTextureObject> Texture;
  vtkWeakPointer<vtkWindow> Window;
  ScreenCoverage Grid;
  std::vector<glm::dvec3> Lo, Hi;
};

} // namespace bvhv::rendering

#endif
