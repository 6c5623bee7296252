// SPDX-License-Identifier: BSD-3-Clause
// Bad input (issue 6, part of the TestStiffCases program: StiffCaseHelpers.h
// says what its files share). Bad inputs (BadInput.*) must give a VTK error
// or warning and no crash; a volume beyond the 3D texture limit, input that
// changes between renders and a property with no transfer functions must
// also render what the stock vtkOpenGLGPUVolumeRayCastMapper renders.
#include "StiffCaseHelpers.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkFloatArray.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkShortArray.h>
#include <vtkSphereSource.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtk_glew.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

using namespace bvhv::test;
using namespace bvhv::stiff;

namespace
{
// ---------------------------------------------------------------- bad input

/// Renders `mapper` (already given its input) once in the shared window and
/// returns what VTK printed.
std::string renderBad(vtkGPUVolumeRayCastMapper* mapper, int& errors, int& warnings,
  vtkVolumeProperty* property = nullptr)
{
  CaptureOutput* out = capture();
  out->Clear();
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkRenderer* renderer = sharedRenderer(window);
  renderer->RemoveAllViewProps();
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  if (property)
  {
    volume->SetProperty(property);
  }
  renderer->AddVolume(volume);
  renderer->ResetCamera();
  window->Render();
  renderer->RemoveAllViewProps();
  errors = out->Errors;
  warnings = out->Warnings;
  return out->Text;
}

/// Bad input: ours reports it (error or warning, as the stock mapper does or
/// better) and does not crash; prints both mappers' messages.
/// `stockCrashes`: VTK's own mapper crashes on this input, so only ours renders.
void checkBad(const std::string& name, const std::function<void(vtkGPUVolumeRayCastMapper*)>& feed,
  bool stockCrashes = false)
{
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  vtkNew<vtkBVHVolumeMapper> ours;
  ours->SetMaxActiveFraction(1.0);
  feed(stock);
  feed(ours);
  int se = 0, sw = 0, oe = 0, ow = 0;
  const std::string stockText = stockCrashes ? std::string() : renderBad(stock, se, sw);
  const std::string oursText = renderBad(ours, oe, ow);
  auto firstLine = [](const std::string& t) {
    std::string s = t.substr(0, t.find('\n', t.find(')') + 1));
    return s.size() > 300 ? s.substr(0, 300) : s;
  };
  const std::string stockSaid = stockCrashes
    ? std::string("crashes (VTK's own mapper; not run)")
    : std::to_string(se) + " errors " + std::to_string(sw) + " warnings";
  std::printf("[bad] %-34s stock: %s | ours: %d errors %d warnings, status '%s'\n"
              "      ours said: %s\n",
    name.c_str(), stockSaid.c_str(), oe, ow, ours->GetSkippingStatus(),
    firstLine(oursText).c_str());
  std::fflush(stdout);
  EXPECT_GT(oe + ow, 0) << name << ": nothing reported";
  EXPECT_GE(oe + ow, std::min(se + sw, 1)) << name;
  EXPECT_FALSE(ours->GetSkippingActive()) << name;
}

TEST(BadInput, NoInput)
{
  checkBad("no input", [](vtkGPUVolumeRayCastMapper*) {});
}

TEST(BadInput, NonImageInput)
{
  checkBad("poly data input", [](vtkGPUVolumeRayCastMapper* m) {
    vtkNew<vtkSphereSource> sphere;
    m->SetInputConnection(sphere->GetOutputPort());
  }, /*stockCrashes=*/true);
}

TEST(BadInput, EmptyExtent)
{
  checkBad("empty extent", [](vtkGPUVolumeRayCastMapper* m) {
    vtkNew<vtkImageData> image;
    image->SetExtent(0, -1, 0, -1, 0, -1);
    vtkNew<vtkUnsignedCharArray> a;
    image->GetPointData()->SetScalars(a);
    m->SetInputData(image);
  });
}

TEST(BadInput, NoScalars)
{
  checkBad("no scalars", [](vtkGPUVolumeRayCastMapper* m) {
    vtkNew<vtkImageData> image;
    image->SetDimensions(8, 8, 8);
    m->SetInputData(image);
  });
}

TEST(BadInput, UnsupportedScalarType)
{
  checkBad("64-bit integer scalars", [](vtkGPUVolumeRayCastMapper* m) {
    auto image = blobs<vtkTypeInt64Array>(24, 24, 24);
    m->SetInputData(image);
  });
}

TEST(BadInput, TooManyComponents)
{
  checkBad("5 components", [](vtkGPUVolumeRayCastMapper* m) {
    auto image = blobs<vtkUnsignedCharArray>(16, 16, 16, 0.0, 200.0, nullptr, 5);
    m->SetInputData(image);
  });
}

TEST(BadInput, BeyondTheTextureLimit)
{
  // VTK's own mapper crashes on a volume beyond GL_MAX_3D_TEXTURE_SIZE
  // (an assertion in vtkTextureObject::Bind, not run here) unless the user
  // sets partitions; ours sets them, warns, and renders what the stock
  // mapper renders with the same partitions.
  GLint max3d = 0;
  sharedWindow(kWindow)->Render(); // a current context
  vtkOpenGLRenderWindow::SafeDownCast(sharedWindow(kWindow))->MakeCurrent();
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d);
  std::printf("[bad] GL_MAX_3D_TEXTURE_SIZE = %d\n", max3d);
  ASSERT_GT(max3d, 0);
  Case s;
  s.image = blobs<vtkUnsignedCharArray>(40, 40, max3d + 5);
  bumpsTF(s.property, 0.0, 200.0);
  const double dir[3] = { 1.0, 0.2, 0.1 };
  lookAt(s.camera, s.image, dir);
  // Zoom on the middle, where the two blocks meet.
  s.camera->SetParallelProjection(1);
  s.camera->SetParallelScale(60);
  CaptureOutput* out = capture();
  out->Clear();
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  stock->SetPartitions(1, 1, 2);
  vtkNew<vtkBVHVolumeMapper> ours;
  const Rendered a = renderWith(stock, s, window);
  const Rendered b = renderWith(ours, s, window);
  const ImageDiff d = compareImages(b.pixels, a.pixels);
  std::printf("[bad] %d voxels along z: ours vs stock with SetPartitions(1,1,2): max %d, covered "
              "px %ld, status '%s'\n      ours said: %s\n",
    max3d + 5, d.maxAbs, d.covered, b.status.c_str(), out->Text.substr(0, out->Text.find('\n', 80)).c_str());
  EXPECT_EQ(d.maxAbs, 0);
  EXPECT_GT(d.covered, 0);
  EXPECT_GE(out->Warnings, 1);
  EXPECT_FALSE(b.skipping);
  // Back within the limit, the same mapper drops its partitions and skips.
  Case small = syntheticSetup(32);
  lookAt(small.camera, small.image, dir);
  renderWith(ours, small, window); // the texture drops its blocks in this frame
  const Rendered c = renderWith(ours, small, window);
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> fresh;
  const Rendered e = renderWith(fresh, small, window);
  EXPECT_EQ(compareImages(c.pixels, e.pixels).maxAbs, 0);
  EXPECT_TRUE(c.skipping) << c.status;
}

// ---------------------------------------------------------------- changing input

TEST(BadInput, ChangingDimsAndTypeBetweenRenders)
{
  // One mapper, one volume; the input changes type and dimensions between
  // renders. Each frame must equal a fresh stock mapper's.
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkNew<vtkBVHVolumeMapper> ours;
  ours->SetMaxActiveFraction(1.0);
  const double dir[3] = { 0.5, 0.6, -0.4 };
  std::vector<Case> cases;
  for (int i = 0; i < 5; ++i)
  {
    Case s;
    switch (i)
    {
      case 0: s.image = blobs<vtkUnsignedCharArray>(48, 48, 48); break;
      case 1: s.image = blobs<vtkFloatArray>(31, 17, 23, -5.0, 300.0); break;
      case 2: s.image = blobs<vtkShortArray>(64, 40, 20, -1000.0, 2000.0); break;
      case 3: s.image = blobs<vtkUnsignedCharArray>(48, 48, 48, 0.0, 200.0, nullptr, 2); break;
      default: s.image = blobs<vtkUnsignedCharArray>(48, 48, 48); break;
    }
    double range[2];
    s.image->GetPointData()->GetScalars()->GetRange(range, 0);
    bumpsTF(s.property, range[0], range[1]);
    lookAt(s.camera, s.image, dir);
    cases.push_back(s);
  }
  for (std::size_t i = 0; i < cases.size(); ++i)
  {
    vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
    const Rendered a = renderWith(stock, cases[i], window);
    const Rendered b = renderWith(ours, cases[i], window);
    const ImageDiff d = compareImages(b.pixels, a.pixels);
    std::printf("[change] input %zu: ours vs fresh stock max %d, covered px %ld, regions %lld, %s\n",
      i, d.maxAbs, d.covered, b.regions, b.status.c_str());
    EXPECT_EQ(d.maxAbs, 0) << "input " << i;
    EXPECT_GT(d.covered, 0) << "input " << i;
    EXPECT_TRUE(b.skipping) << "input " << i << ": " << b.status;
  }
}

TEST(BadInput, MissingTransferFunctions)
{
  // A property with no functions set: VTK makes defaults (a ramp); ours
  // must render what the stock mapper renders with them.
  Case s = syntheticSetup(40);
  s.property = vtkSmartPointer<vtkVolumeProperty>::New();
  const double dir[3] = { 0.2, -0.9, 0.3 };
  lookAt(s.camera, s.image, dir);
  checkCase("no transfer functions set", s);
}

TEST(BadInput, SkippingShaderThatDoesNotCompile)
{
  // A GL that refuses the skipping shader (the BVHV_TEST_BREAK_SHADER probe
  // adds an #error): VTK's compile error, then the stock shader draws the
  // same frame (the mapper renders it again), so the image is stock's.
  Case s = syntheticSetup(40);
  const double dir[3] = { 0.4, 0.5, -0.8 };
  lookAt(s.camera, s.image, dir);
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  const Rendered ref = renderWith(stock, s, window);
  CaptureOutput* out = capture();
  out->Clear();
  setenv("BVHV_TEST_BREAK_SHADER", "1", 1);
  vtkNew<vtkBVHVolumeMapper> ours;
  const Rendered broken = renderWith(ours, s, window);
  const int errors = out->Errors;
  const Rendered again = renderWith(ours, s, window);
  unsetenv("BVHV_TEST_BREAK_SHADER");
  const ImageDiff d = compareImages(ref.pixels, broken.pixels);
  std::printf("[bad] %-34s ours: %d errors, status '%s', max diff %d to stock (%ld pixels)\n",
    "skipping shader does not compile", errors, broken.status.c_str(), d.maxAbs, d.covered);
  EXPECT_GT(errors, 0);
  EXPECT_EQ(out->Errors, errors) << "the second frame printed errors";
  EXPECT_GT(d.covered, 0);
  EXPECT_EQ(d.maxAbs, 0);
  EXPECT_EQ(compareImages(ref.pixels, again.pixels).maxAbs, 0);
  EXPECT_FALSE(broken.skipping);
  EXPECT_NE(broken.status.find("did not compile"), std::string::npos) << broken.status;
}

} // namespace
