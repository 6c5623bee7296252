// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file vtkBVHVolumeNodeTextures.h
 * @brief The BVH node array on the GPU (internal): one RGBA32UI texture per
 * GL context and owner (the vtkVolume drawn: a mapper shared by volumes keeps
 * each one's tree), kept until the tree, its layout or its order changes.
 *
 * The texture is 4096 texels wide (the shader indexes with shifts,
 * BVH_TEX_WIDTH_LOG2 12) and whole rows high. An empty tree uploads one leaf
 * no ray can enter (lo > hi) with node count 0 (the array-order walks read
 * no node), so the shader never reads an empty texture.
 *
 * Two benchmark probes (issue 7) are read here, per render:
 * - BVHV_NODE_LAYOUT (0, 1 default, 2): the shader's BVH_NODE_LAYOUT. 0 = two
 *   texels per node (bvhv::GpuBvhNode); 1 = one texel (bvhv::packCompactNodes,
 *   16-bit bounds); 2 = one texel, and the walk fetches both successors of a
 *   node before testing it; 3 = two texels holding the widened float
 *   bounds (bvhv::widenedFloatNodes), nothing to decode in the shader. 1 and
 *   2 fall back to 0 when a bound does not fit 16 bits; a rectilinear grid's
 *   tree is 0.
 * - BVHV_VIEW_ORDER=1: the array re-laid near child first for the camera's
 *   eye (bvhv::orderForEye), re-uploaded when the order changes.
 * Every layout and order walks to the same leaves and samples.
 */
#ifndef vtkBVHVolumeNodeTextures_h
#define vtkBVHVolumeNodeTextures_h

#include "LinearBvh.h"
#include "vtkBVHVolumeRectilinear.h"

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <utility>

class vtkImageData;
class vtkOpenGLRenderWindow;
class vtkRenderer;
class vtkTextureObject;
class vtkVolume;
class vtkWindow;

namespace bvhv
{
namespace rendering
{

/// BVHV_NODE_LAYOUT (0..3; 1, the default, when unset).
int nodeLayoutProbe();
/// BVHV_VIEW_ORDER > 0.
bool viewOrderProbe();
/// The area ratio the renderer's BVH is collapsed at for the array-order
/// walk (ClusteringConfig::collapseAreaRatio): kRendererCollapseAreaRatio,
/// or the probe BVHV_COLLAPSE in (0, 1] (1: the binary tree).
double treeCollapseRatio();
/// The camera's eye in the input's voxel index space; for a parallel
/// projection a point far back along the direction of projection.
glm::vec3 eyeInVoxels(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input);

class NodeTextures
{
public:
  struct Result
  {
    vtkTextureObject* texture = nullptr; // null: the upload failed (see error)
    int layout = 0;                      // the layout the texture holds
    bool uploaded = false;               // this call uploaded
    std::string error;
  };

  /// Makes the texture of `context` and `owner` hold `tree` (build number
  /// `build`, unique per tree: EmptySpaceSkipper::build()) in `layout`
  /// (falls back to 0 when the bounds do not fit), near child first for
  /// `eye` when it is given. With `axes` (a vtkRectilinearGrid's), the
  /// bounds are mapped to its coordinates (mapNodeBounds, layout 0).
  /// Layout 3 widens for `gridMax` (the input's last voxel index per axis).
  Result update(vtkOpenGLRenderWindow* context, const void* owner, const LinearBvh& tree,
    unsigned long long build, int layout, const glm::vec3* eye,
    const AxisCoordinates* axes = nullptr, glm::vec3 gridMax = glm::vec3(0.0f));

  /// Releases `window`'s textures (VTK calls ReleaseGraphicsResources per
  /// window); true when `current` was one of them, so the caller can drop
  /// its own pointer to it.
  bool release(vtkWindow* window, const vtkTextureObject* current);

  /// Frees `owner`'s textures in every context (a deleted volume's).
  void drop(const void* owner);

  /// Bytes of every texture (16 per texel).
  vtkIdType bytes() const;

private:
  struct Slot
  {
    vtkSmartPointer<vtkTextureObject> Texture;
    unsigned long long Build = ~0ull;
    int Layout = -1;            // BVH_NODE_LAYOUT of the texels it holds
    std::uint64_t OrderKey = 0; // which child order it holds (0: the built one)
    bool Mapped = false;        // bounds mapped to Axes (a rectilinear grid's)
    AxisCoordinates Axes;
    glm::vec3 GridMax{ 0.0f };  // what layout 3's bounds were widened for
  };
  std::map<std::pair<vtkWindow*, const void*>, Slot> Slots;
};

} // namespace rendering
} // namespace bvhv

#endif
