// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeNodeTextures.h"

#include "vtkCamera.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cstdlib>
#include <vector>

namespace bvhv
{
namespace rendering
{

namespace
{
constexpr int kNodeTextureWidthLog2 = 12; // the shader's BVH_TEX_WIDTH_LOG2
constexpr int kNodeTextureWidth = 1 << kNodeTextureWidthLog2; // texels per row
} // namespace

int nodeLayoutProbe()
{
  const char* v = std::getenv("BVHV_NODE_LAYOUT");
  return v ? std::max(0, std::min(3, std::atoi(v))) : 1;
}

bool viewOrderProbe()
{
  const char* v = std::getenv("BVHV_VIEW_ORDER");
  return v && std::atoi(v) > 0;
}

double treeCollapseRatio()
{
  const char* v = std::getenv("BVHV_COLLAPSE");
  const double r = v ? std::atof(v) : kRendererCollapseAreaRatio;
  return r > 0.0 && r <= 1.0 ? r : kRendererCollapseAreaRatio;
}

glm::vec3 eyeInVoxels(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input)
{
  vtkCamera* cam = ren->GetActiveCamera();
  double eye[3];
  cam->GetPosition(eye);
  if (cam->GetParallelProjection())
  {
    double dop[3];
    cam->GetDirectionOfProjection(dop);
    const double farAway = 1.0e6 * (1.0 + input->GetLength());
    for (int a = 0; a < 3; ++a)
      eye[a] -= farAway * dop[a];
  }
  vtkNew<vtkMatrix4x4> inverse;
  vtkMatrix4x4::Invert(vol->GetMatrix(), inverse);
  const double world[4] = { eye[0], eye[1], eye[2], 1.0 };
  double local[4];
  inverse->MultiplyPoint(world, local);
  double ijk[3];
  const double p[3] = { local[0] / local[3], local[1] / local[3], local[2] / local[3] };
  input->TransformPhysicalPointToContinuousIndex(p, ijk);
  return glm::vec3(float(ijk[0]), float(ijk[1]), float(ijk[2]));
}

NodeTextures::Result NodeTextures::update(vtkOpenGLRenderWindow* context, const void* owner,
  const LinearBvh& built, unsigned long long build, int layoutWanted, const glm::vec3* eye,
  const AxisCoordinates* axes, glm::vec3 gridMax)
{
  const std::pair<vtkWindow*, const void*> key(context, owner);
  Slot& slot = this->Slots[key];
  const LinearBvh* tree = &built;
  LinearBvh ordered;
  std::uint64_t orderKey = 0;
  if (eye && !built.empty())
  {
    ordered = orderForEye(built, *eye);
    tree = &ordered;
    orderKey = 1469598103934665603ull; // FNV-1a over the links: the order
    for (const auto& n : ordered.nodes)
    {
      orderKey = (orderKey ^ n.link) * 1099511628211ull;
    }
  }
  const auto& nodes = tree->nodes;
  Result r;
  const bool wide = !axes && layoutWanted == 3; // widened float bounds
  const bool compact = !axes && (layoutWanted == 1 || layoutWanted == 2) &&
    compactRepresentable(nodes);
  r.layout = wide || compact ? layoutWanted : 0;
  r.texture = slot.Texture;
  if (slot.Texture && slot.Build == build && slot.Layout == r.layout && slot.OrderKey == orderKey &&
    slot.Mapped == (axes != nullptr) && (!axes || slot.Axes == *axes) &&
    (!wide || slot.GridMax == gridMax))
  {
    return r;
  }
  std::vector<GpuBvhNode> upload(nodes.begin(), nodes.end());
  if (axes)
  {
    mapNodeBounds(*axes, upload);
  }
  if (upload.empty())
  {
    // Nothing active: one leaf no ray can enter (lo > hi on every axis;
    // mapped bounds are floats: 1 > -1; layout 3 makes it a point box far
    // outside, widenedFloatNodes).
    GpuBvhNode none{};
    const std::uint32_t above = axes ? 0x3F800000u : 0x7FFFFFFFu;
    const std::uint32_t below = axes ? 0xBF800000u : 0u;
    none.lo[0] = none.lo[1] = none.lo[2] = above;
    none.hi[0] = none.hi[1] = none.hi[2] = below;
    none.link = kLeafLink;
    // Root skip index = node count 0: the array-order walks never read it;
    // the stack walk tests it (lo > hi) and stops.
    none.payload = 0;
    upload.push_back(none);
  }
  if (wide)
  {
    upload = widenedFloatNodes(upload, gridMax, kNodeMargin);
  }
  const int perNode = r.layout == 0 || r.layout == 3 ? 2 : 1; // texels
  const int texels = static_cast<int>(upload.size()) * perNode;
  const int width = kNodeTextureWidth; // fixed: the shader indexes with shifts
  const int height = (texels + width - 1) / width;
  upload.resize(static_cast<std::size_t>(width) * height / perNode); // whole rows
  std::vector<CompactBvhNode> packed;
  if (perNode == 1)
  {
    packed = packCompactNodes(upload); // the placeholder saturates, still empty
  }
  void* texelData = perNode == 2 ? static_cast<void*>(upload.data())
                                 : static_cast<void*>(packed.data());
  if (!slot.Texture)
  {
    slot.Texture = vtkSmartPointer<vtkTextureObject>::New();
    slot.Texture->SetContext(context);
  }
  vtkTextureObject* t = slot.Texture;
  t->SetInternalFormat(GL_RGBA32UI);
  t->SetFormat(GL_RGBA_INTEGER);
  t->SetDataType(GL_UNSIGNED_INT);
  t->SetMinificationFilter(vtkTextureObject::Nearest);
  t->SetMagnificationFilter(vtkTextureObject::Nearest);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  if (!t->Create2DFromRaw(static_cast<unsigned int>(width), static_cast<unsigned int>(height), 4,
        VTK_UNSIGNED_INT, texelData))
  {
    this->Slots.erase(key);
    r.texture = nullptr;
    r.error = "Could not upload the BVH node texture (" + std::to_string(width) + " x " +
      std::to_string(height) + " RGBA32UI).";
    return r;
  }
  slot.Build = build;
  slot.Layout = r.layout;
  slot.OrderKey = orderKey;
  slot.Mapped = axes != nullptr;
  slot.Axes = axes ? *axes : AxisCoordinates();
  slot.GridMax = gridMax;
  r.texture = t;
  r.uploaded = true;
  return r;
}

bool NodeTextures::release(vtkWindow* window, const vtkTextureObject* current)
{
  bool wasCurrent = false;
  for (auto it = this->Slots.begin(); it != this->Slots.end();)
  {
    if (it->first.first != window)
    {
      ++it;
      continue;
    }
    wasCurrent = wasCurrent || it->second.Texture == current;
    it->second.Texture->ReleaseGraphicsResources(window);
    it = this->Slots.erase(it);
  }
  return wasCurrent;
}

void NodeTextures::drop(const void* owner)
{
  for (auto it = this->Slots.begin(); it != this->Slots.end();)
  {
    // The texture's own release makes its context current (VTK's resource
    // callback), so this may run outside that window's render.
    it = it->first.second == owner ? this->Slots.erase(it) : std::next(it);
  }
}

vtkIdType NodeTextures::bytes() const
{
  vtkIdType bytes = 0;
  for (const auto& s : this->Slots)
  {
    bytes += static_cast<vtkIdType>(s.second.Texture->GetWidth()) * s.second.Texture->GetHeight() * 16;
  }
  return bytes;
}

} // namespace rendering
} // namespace bvhv
