// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeCoverage.h"

#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtk_glew.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cstdlib>
#include <cstring>

namespace bvhv::rendering
{

bool coverageProbe()
{
  const char* v = std::getenv("BVHV_COVERAGE");
  return v && std::strcmp(v, "1") == 0;
}

namespace
{
glm::dmat4 toGlm(vtkMatrix4x4* m)
{
  glm::dmat4 g;
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      g[c][r] = m->GetElement(r, c);
    }
  }
  return g;
}
} // namespace

bool Coverage::update(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input, const LinearBvh& tree,
  const int dims[3], double stepVoxels, std::string& error)
{
  vtkOpenGLRenderWindow* window = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  vtkOpenGLCamera* cam = vtkOpenGLCamera::SafeDownCast(ren->GetActiveCamera());
  if (!window || !cam || !input)
  {
    error = "no OpenGL window, camera or image";
    return false;
  }
  // The matrix VTK's ray caster projects with (transposed for GL: undo it).
  vtkMatrix4x4* wcvc;
  vtkMatrix3x3* norms;
  vtkMatrix4x4* vcdc;
  vtkMatrix4x4* wcdc;
  cam->GetKeyMatrices(ren, wcvc, norms, vcdc, wcdc);
  vtkNew<vtkMatrix4x4> worldToClip;
  vtkMatrix4x4::Transpose(wcdc, worldToClip);
  // Voxel index 0 is the extent's first voxel (an extent need not start at 0).
  int extent[6];
  input->GetExtent(extent);
  const glm::dmat4 fromExtent =
    glm::translate(glm::dmat4(1.0), glm::dvec3(extent[0], extent[2], extent[4]));
  const glm::dmat4 toClip = toGlm(worldToClip) * toGlm(vol->GetMatrix()) *
    toGlm(input->GetIndexToPhysicalMatrix()) * fromExtent;

  const double edge = 2.0 + 2.0 * std::max(0.0, stepVoxels);
  this->Lo.clear();
  this->Hi.clear();
  for (const GpuBvhNode& n : tree.nodes)
  {
    if (n.link != kLeafLink)
    {
      continue;
    }
    glm::dvec3 lo, hi;
    for (int a = 0; a < 3; ++a)
    {
      // One voxel out on every face (the shader's 1/64-voxel margin, a cell
      // array's half-voxel offset); faces on the volume's boundary, which the
      // shader moves out without bound, as far as a sample can lie.
      lo[a] = n.lo[a] == 0 ? -edge : double(n.lo[a]) - 1.0;
      hi[a] = double(n.hi[a]) >= double(dims[a] - 1) ? double(dims[a] - 1) + edge
                                                     : double(n.hi[a]) + 1.0;
    }
    this->Lo.push_back(lo);
    this->Hi.push_back(hi);
  }
  int width = 0, height = 0, x = 0, y = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x, &y);
  ScreenCoverageConfig config;
  config.cellWidth = config.cellHeight = 8;
  config.width = std::max(1, width);
  config.height = std::max(1, height);
  this->Grid = screenCoverage(this->Lo, this->Hi, toClip, config);

  if (this->Texture && this->Window != window)
  {
    this->release(nullptr);
  }
  if (!this->Texture)
  {
    this->Texture = vtkSmartPointer<vtkTextureObject>::New();
    this->Window = window;
  }
  this->Texture->SetContext(window);
  if (!this->Texture->Create2DFromRaw(unsigned(this->Grid.cellsX), unsigned(this->Grid.cellsY), 1,
        VTK_UNSIGNED_CHAR, this->Grid.cells.data()))
  {
    error = "the screen coverage texture could not be created";
    this->release(nullptr);
    return false;
  }
  this->Texture->SetMinificationFilter(vtkTextureObject::Nearest);
  this->Texture->SetMagnificationFilter(vtkTextureObject::Nearest);
  this->Texture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapT(vtkTextureObject::ClampToEdge);
  return true;
}

vtkTextureObject* Coverage::texture() const
{
  return this->Texture;
}

void Coverage::release(vtkWindow* window)
{
  if (this->Texture && (!window || window == this->Window))
  {
    if (this->Window)
    {
      this->Texture->ReleaseGraphicsResources(this->Window);
    }
    this->Texture = nullptr;
    this->Window = nullptr;
  }
}

} // namespace bvhv::rendering
