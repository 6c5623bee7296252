// SPDX-License-Identifier: BSD-3-Clause
// What StiffCaseHelpers.h declares: the captured VTK output, the blobs'
// transfer function, the camera, one render, the comparison of a case.
#include "StiffCaseHelpers.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkObjectFactory.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace bvhv::test;

namespace bvhv::stiff
{

vtkStandardNewMacro(CaptureOutput);

CaptureOutput* capture()
{
  static vtkSmartPointer<CaptureOutput> out;
  if (!out)
  {
    out = vtkSmartPointer<CaptureOutput>::New();
    vtkOutputWindow::SetInstance(out);
  }
  return out;
}

void bumpsTF(vtkVolumeProperty* property, double lo, double hi)
{
  vtkNew<vtkPiecewiseFunction> o;
  vtkNew<vtkColorTransferFunction> c;
  const double w = hi - lo;
  o->AddPoint(lo, 0.0);
  o->AddPoint(lo + 0.25 * w, 0.0);
  o->AddPoint(lo + 0.35 * w, 0.4);
  o->AddPoint(lo + 0.45 * w, 0.0);
  o->AddPoint(lo + 0.6 * w, 0.0);
  o->AddPoint(lo + 0.8 * w, 0.8);
  o->AddPoint(hi, 0.3);
  c->AddRGBPoint(lo, 0.1, 0.2, 0.9);
  c->AddRGBPoint(lo + 0.5 * w, 0.9, 0.8, 0.2);
  c->AddRGBPoint(hi, 1.0, 0.2, 0.1);
  property->SetScalarOpacity(o);
  property->SetColor(c);
  property->SetInterpolationTypeToLinear();
}

void lookAt(vtkCamera* camera, vtkImageData* image, const double dir[3], double distance,
  bool parallel, vtkVolume* transformed)
{
  double b[6];
  if (transformed)
  {
    transformed->GetBounds(b);
  }
  else
  {
    image->GetBounds(b);
  }
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  double r = 0.5 * std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                   (b[5] - b[4]) * (b[5] - b[4]));
  r = r > 0 ? r : 1.0;
  const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  camera->SetFocalPoint(c[0], c[1], c[2]);
  camera->SetPosition(c[0] + distance * r * dir[0] / n, c[1] + distance * r * dir[1] / n,
    c[2] + distance * r * dir[2] / n);
  const bool zUp = std::abs(dir[2] / n) < 0.9;
  camera->SetViewUp(0.0, zUp ? 0.0 : 1.0, zUp ? 1.0 : 0.0);
  camera->SetViewAngle(40.0);
  camera->SetParallelProjection(parallel ? 1 : 0);
  camera->SetParallelScale(1.05 * r);
  camera->SetClippingRange(std::max(1e-3 * r, (distance - 1.5) * r), (distance + 1.5) * r);
}

Rendered renderWith(vtkGPUVolumeRayCastMapper* mapper, const Case& s, vtkRenderWindow* window)
{
  vtkRenderer* renderer = sharedRenderer(window);
  renderer->RemoveAllViewProps();
  mapper->SetInputData(s.image);
  mapper->SetBlendMode(s.blend);
  mapper->SetAutoAdjustSampleDistances(0);
  double sp[3];
  s.image->GetSpacing(sp);
  mapper->SetSampleDistance(
    static_cast<float>(s.stepVoxels * std::min(std::abs(sp[0]), std::min(std::abs(sp[1]), std::abs(sp[2])))));
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(s.property);
  if (s.volumeSetup)
  {
    s.volumeSetup(volume);
  }
  renderer->AddVolume(volume);
  renderer->SetActiveCamera(s.camera);
  window->Render();
  Rendered r;
  r.pixels = grabRGBA(window);
  if (auto* bvh = vtkBVHVolumeMapper::SafeDownCast(mapper))
  {
    r.skipping = bvh->GetSkippingActive();
    r.status = bvh->GetSkippingStatus();
    r.active = bvh->GetNumberOfActiveRegions();
    r.regions = bvh->GetNumberOfRegions();
  }
  renderer->RemoveAllViewProps();
  return r;
}

void checkCase(const std::string& name, const Case& s)
{
  CaptureOutput* out = capture();
  out->Clear();
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  vtkNew<vtkBVHVolumeMapper> off;
  off->SetEmptySpaceSkipping(false);
  vtkNew<vtkBVHVolumeMapper> on;
  on->SetMaxActiveFraction(1.0);
  on->SetRegionSize(s.regionSize);
  // Plain boxes (whole-region activity: TightBoxes off) on every case too;
  // `on` has the default, tight boxes.
  vtkNew<vtkBVHVolumeMapper> plain;
  plain->SetMaxActiveFraction(1.0);
  plain->SetRegionSize(s.regionSize);
  plain->SetTightBoxes(false);
  const Rendered a = renderWith(stock, s, window);
  const Rendered b = renderWith(off, s, window);
  const Rendered c = renderWith(on, s, window);
  const Rendered t = renderWith(plain, s, window);
  const ImageDiff plainStock = compareImages(t.pixels, a.pixels);
  const ImageDiff onOff = compareImages(c.pixels, b.pixels);
  const ImageDiff onStock = compareImages(c.pixels, a.pixels);
  const ImageDiff offStock = compareImages(b.pixels, a.pixels);
  std::printf("[stiff] %-34s active %lld/%lld | on-off max %d mean %.4f | on-stock max %d | "
              "off-stock max %d | plain-stock max %d | covered px %ld | %s\n",
    name.c_str(), c.active, c.regions, onOff.maxAbs, onOff.meanAbs, onStock.maxAbs,
    offStock.maxAbs, plainStock.maxAbs,
    a.pixels.empty() ? 0L : compareImages(a.pixels, a.pixels).covered, c.status.c_str());
  std::fflush(stdout);
  EXPECT_EQ(onOff.maxAbs, 0) << name;
  EXPECT_EQ(onStock.maxAbs, 0) << name;
  EXPECT_EQ(offStock.maxAbs, 0) << name;
  EXPECT_EQ(plainStock.maxAbs, 0) << name << " (plain boxes)";
  if (s.expectShows)
  {
    EXPECT_GT(onStock.covered, 0) << name << ": the scene shows nothing";
  }
  if (s.expectSkipping)
  {
    EXPECT_TRUE(c.skipping) << name << ": " << c.status;
  }
  EXPECT_EQ(out->Errors, 0) << name << ": VTK reported\n" << out->Text;
}

Case syntheticSetup(int n)
{
  Case s;
  s.image = blobs<vtkUnsignedCharArray>(n, n, n);
  bumpsTF(s.property, 0.0, 200.0);
  return s;
}

} // namespace bvhv::stiff
