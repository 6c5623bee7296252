// SPDX-License-Identifier: BSD-3-Clause
// The key test: vtkBVHVolumeMapper with ESS on, with ESS off, and the stock
// vtkOpenGLGPUVolumeRayCastMapper render the same image, on the real volumes
// of shared/DATA.md, under random transfer functions with zero gaps, in
// every blend mode, with shading and jittering on and off, camera outside
// and inside the volume, perspective and parallel projection.
//
// Per scene it prints the max and mean |difference| (0..255, RGBA) of
// on-vs-off, on-vs-stock and off-vs-stock, and requires max <= 2.
// ESS is forced on (MaxActiveFraction 1) so every scene exercises the
// skipping shader; the scene line says how many regions were active.
//
// Uses the render window VTK offers: with Debian's X-only VTK that needs an X
// display (xvfb-run -a; scripts/test.sh does), with an EGL/OSMesa VTK none.
#include "RenderHelpers.h"
#include "TestVolumes.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkInformation.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkOpenGLRenderPass.h>
#include <vtkPointData.h>
#include <vtkWeakPointer.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>

using namespace bvhv::test;

namespace
{
constexpr int kWindow = 160;
/// Max |diff| allowed, out of 255: 2, or BVHV_LOSSLESS_BOUND (0 where a
/// run must be bit-identical, e.g. the binade-run jumps).
int bound()
{
  const char* env = std::getenv("BVHV_LOSSLESS_BOUND");
  return env ? std::atoi(env) : 2;
}
const int kBound = bound();

struct Scene
{
  int blend;
  bool shade;
  bool jitter;
  bool inside;
  bool parallel;
  double stepFactor; // sample distance in units of the smallest spacing
  bool nearest = false; // nearest-neighbour sampling (vtkVolumeProperty's default)
};

std::string describe(const Scene& s)
{
  static const char* blends[] = { "composite", "mip", "minip", "average", "additive", "iso" };
  std::ostringstream o;
  o << blends[s.blend] << (s.shade ? " shade" : "") << (s.jitter ? " jitter" : "")
    << (s.inside ? " inside" : " outside") << (s.parallel ? " parallel" : " perspective")
    << " step " << s.stepFactor << (s.nearest ? " nearest" : "");
  return o.str();
}

// Each feature value appears in several blend modes.
const std::vector<Scene>& scenes()
{
  // BVHV_LOSSLESS_SCENES="blend,shade,jitter,inside,parallel,step[,nearest];..."
  // replaces the list (for chasing one case).
  static std::vector<Scene> custom;
  if (const char* env = std::getenv("BVHV_LOSSLESS_SCENES"))
  {
    if (custom.empty())
    {
      std::istringstream all(env);
      std::string one;
      while (std::getline(all, one, ';'))
      {
        Scene s{};
        int sh = 0, ji = 0, in = 0, pa = 0, ne = 0;
        if (std::sscanf(one.c_str(), "%d,%d,%d,%d,%d,%lf,%d", &s.blend, &sh, &ji, &in, &pa,
              &s.stepFactor, &ne) >= 6)
        {
          s.nearest = ne;
          s.shade = sh;
          s.jitter = ji;
          s.inside = in;
          s.parallel = pa;
          custom.push_back(s);
        }
      }
    }
    return custom;
  }
  static const std::vector<Scene> all = {
    { vtkVolumeMapper::COMPOSITE_BLEND, false, false, false, false, 1.0 },
    { vtkVolumeMapper::COMPOSITE_BLEND, true, false, false, true, 0.7 },
    { vtkVolumeMapper::COMPOSITE_BLEND, false, true, true, false, 1.3 },
    { vtkVolumeMapper::COMPOSITE_BLEND, true, true, false, false, 2.2 },
    { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, false, false, false, true, 1.0 },
    { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, false, true, true, false, 0.8 },
    { vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, false, false, false, false, 1.5 },
    { vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, false, false, false, true, 1.0 },
    { vtkVolumeMapper::ADDITIVE_BLEND, false, false, true, false, 1.1 },
    { vtkVolumeMapper::ISOSURFACE_BLEND, true, false, false, false, 1.0 },
    { vtkVolumeMapper::ISOSURFACE_BLEND, false, false, true, false, 2.5 },
    { vtkVolumeMapper::ISOSURFACE_BLEND, false, true, false, true, 0.9 },
    // Nearest-neighbour sampling, the default of vtkVolumeProperty.
    { vtkVolumeMapper::COMPOSITE_BLEND, true, false, false, false, 1.0, true },
    { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, false, false, true, true, 0.7, true },
  };
  return all;
}

// Renders `image` with `mapper` in `scene`; the property is shared so all
// three mappers see the very same transfer function.
std::vector<unsigned char> render(vtkGPUVolumeRayCastMapper* mapper, vtkImageData* image,
  vtkVolumeProperty* property, const Scene& scene, vtkCamera* camera)
{
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkRenderer* renderer = sharedRenderer(window);
  renderer->RemoveAllViewProps();
  mapper->SetInputData(image);
  mapper->SetBlendMode(scene.blend);
  mapper->SetAutoAdjustSampleDistances(0);
  double spacing[3];
  image->GetSpacing(spacing);
  mapper->SetSampleDistance(
    static_cast<float>(scene.stepFactor * std::min(spacing[0], std::min(spacing[1], spacing[2]))));
  mapper->SetUseJittering(scene.jitter ? 1 : 0);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  renderer->AddVolume(volume);
  renderer->SetActiveCamera(camera);
  renderer->ResetCameraClippingRange();
  window->Render();
  std::vector<unsigned char> pixels = grabRGBA(window);
  renderer->RemoveAllViewProps();
  return pixels;
}

void setupCamera(vtkCamera* camera, vtkImageData* image, const Scene& scene, std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double b[6];
  image->GetBounds(b);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double r =
    0.5 * std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
            (b[5] - b[4]) * (b[5] - b[4]));
  double dir[3] = { u(rng), u(rng), u(rng) };
  const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]) + 1e-9;
  for (double& d : dir)
  {
    d /= n;
  }
  if (scene.inside)
  {
    // Inside the volume, a fifth of the radius off centre, looking across it.
    camera->SetPosition(c[0] + 0.2 * r * dir[0], c[1] + 0.2 * r * dir[1], c[2] + 0.2 * r * dir[2]);
    camera->SetFocalPoint(c[0] - r * dir[0], c[1] - r * dir[1], c[2] - r * dir[2]);
    camera->SetViewAngle(70.0);
  }
  else
  {
    camera->SetPosition(c[0] + 3.0 * r * dir[0], c[1] + 3.0 * r * dir[1], c[2] + 3.0 * r * dir[2]);
    camera->SetFocalPoint(c[0], c[1], c[2]);
    camera->SetViewAngle(40.0);
  }
  camera->SetViewUp(std::abs(dir[2]) < 0.9 ? 0.0 : 1.0, 0.0, std::abs(dir[2]) < 0.9 ? 1.0 : 0.0);
  camera->SetParallelProjection(scene.parallel ? 1 : 0);
  camera->SetParallelScale(1.1 * r);
  camera->SetClippingRange(0.01 * r, 10.0 * r);
}

class Lossless : public ::testing::TestWithParam<std::string>
{
};

/// Scene `scene`'s transfer function on `image` (random, from `rng`; the
/// MinIP, MIP and isosurface scenes get opacities that show something),
/// interpolation, shading and isovalues (a second one when `second`).
void sceneTransfer(vtkVolumeProperty* property, vtkImageData* image, const Scene& scene,
  const double range[2], std::mt19937& rng, bool second)
{
  randomTransfer(property, image->GetPointData()->GetScalars(), rng);
  if (scene.blend == vtkVolumeMapper::MINIMUM_INTENSITY_BLEND)
  {
    // MinIP shows the ray's minimum: make low values visible, high ones not.
    vtkPiecewiseFunction* o = property->GetScalarOpacity();
    o->RemoveAllPoints();
    o->AddPoint(range[0], 0.8);
    o->AddPoint(range[0] + 0.4 * (range[1] - range[0]), 0.5);
    o->AddPoint(range[0] + 0.45 * (range[1] - range[0]), 0.0);
    o->AddPoint(range[1], 0.0);
  }
  if (scene.blend == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND)
  {
    // MIP shows the ray's maximum: zero below a random voxel's value, a
    // ramp above it.
    vtkDataArray* s = image->GetPointData()->GetScalars();
    std::uniform_int_distribution<vtkIdType> any(0, s->GetNumberOfTuples() - 1);
    double v = range[0];
    for (int tries = 0; tries < 1000 && v <= range[0] + 0.05 * (range[1] - range[0]); ++tries)
    {
      v = s->GetComponent(any(rng), 0);
    }
    vtkPiecewiseFunction* o = property->GetScalarOpacity();
    o->RemoveAllPoints();
    o->AddPoint(range[0], 0.0);
    o->AddPoint(v, 0.0);
    o->AddPoint(v + 0.5 * (range[1] - v), 0.7);
    o->AddPoint(range[1], 1.0);
  }
  if (scene.blend == vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    // The surface takes the opacity at the isovalue: keep it visible.
    vtkPiecewiseFunction* o = property->GetScalarOpacity();
    o->RemoveAllPoints();
    o->AddPoint(range[0], 0.9);
    o->AddPoint(range[1], 0.9);
  }
  if (scene.nearest)
  {
    property->SetInterpolationTypeToNearest();
  }
  else
  {
    property->SetInterpolationTypeToLinear();
  }
  property->SetShade(scene.shade ? 1 : 0);
  // Isovalues: values of random voxels above the minimum (surfaces exist).
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  std::uniform_int_distribution<vtkIdType> pick(0, scalars->GetNumberOfTuples() - 1);
  auto someValue = [&]() {
    double v = range[0];
    for (int tries = 0; tries < 1000 && v <= range[0] + 0.02 * (range[1] - range[0]); ++tries)
    {
      v = scalars->GetComponent(pick(rng), 0);
    }
    return v;
  };
  property->GetIsoSurfaceValues()->SetValue(0, someValue());
  if (second)
  {
    property->GetIsoSurfaceValues()->SetValue(1, someValue());
  }
}

/// What a failing scene's ESS-on and ESS-off images and opacity look like.
void printMismatch(vtkVolumeProperty* property, const std::vector<unsigned char>& imOn,
  const std::vector<unsigned char>& imOff)
{
  vtkPiecewiseFunction* f = property->GetScalarOpacity();
  std::printf("  opacity nodes:");
  for (int n = 0; n < f->GetSize(); ++n)
  {
    double node[4];
    f->GetNodeValue(n, node);
    std::printf(" (%.9g, %.9g)", node[0], node[1]);
  }
  std::printf("\n");
  int shown = 0;
  for (std::size_t p = 0; p < imOn.size() && shown < 4; p += 4)
  {
    int m = 0;
    for (int c = 0; c < 4; ++c)
    {
      m = std::max(m, std::abs(int(imOn[p + c]) - int(imOff[p + c])));
    }
    if (m > kBound)
    {
      std::printf("  pixel (%zu, %zu): on %d %d %d %d, off %d %d %d %d\n", (p / 4) % kWindow,
        (p / 4) / kWindow, imOn[p], imOn[p + 1], imOn[p + 2], imOn[p + 3], imOff[p],
        imOff[p + 1], imOff[p + 2], imOff[p + 3]);
      ++shown;
    }
  }
}

/// A mapper with skipping forced on (MaxActiveFraction 1), tight or plain
/// boxes. The hardware path (collect more intervals inside the loop) on
/// this machine too: BVHV_TEST_REQUERY=1, with few intervals per walk
/// (BVHV_TEST_INTERVALS=2) so that rays re-collect often.
vtkSmartPointer<vtkBVHVolumeMapper> essOn(bool tight)
{
  auto m = vtkSmartPointer<vtkBVHVolumeMapper>::New();
  m->SetMaxActiveFraction(1.0);
  m->SetTightBoxes(tight);
  if (tight)
  {
    if (const char* requery = std::getenv("BVHV_TEST_REQUERY"))
    {
      m->SetInLoopRequery(std::atoi(requery));
    }
    if (const char* k = std::getenv("BVHV_TEST_INTERVALS"))
    {
      m->SetIntervalsPerQuery(std::atoi(k));
    }
  }
  return m;
}

/// An X-only VTK (Debian's) aborts without a display; an EGL or OSMesa VTK
/// (VTK_DEFAULT_OPENGL_WINDOW) needs none.
bool haveDisplay(std::string& why)
{
  vtkNew<vtkRenderWindow> probe;
  if (std::string(probe->GetClassName()).find("XOpenGL") != std::string::npos &&
    !std::getenv("DISPLAY"))
  {
    why = std::string(probe->GetClassName()) + " needs an X display: run under xvfb-run -a";
    return false;
  }
  return true;
}

TEST_P(Lossless, EssOnEqualsEssOffAndStock)
{
  std::string why;
  if (!haveDisplay(why))
  {
    FAIL() << why;
  }
  const std::string name = GetParam();
  vtkSmartPointer<vtkImageData> image = readImage(name);
  double range[2];
  image->GetPointData()->GetScalars()->GetRange(range);
  std::mt19937 rng(std::hash<std::string>{}(name) & 0xFFFFFFu);
  int worst = 0;
  for (std::size_t i = 0; i < scenes().size(); ++i)
  {
    const Scene& scene = scenes()[i];
    vtkNew<vtkVolumeProperty> property;
    sceneTransfer(property, image, scene, range, rng, i % 2 == 1);
    vtkNew<vtkCamera> camera;
    setupCamera(camera, image, scene, rng);

    vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
    vtkNew<vtkBVHVolumeMapper> off;
    off->SetEmptySpaceSkipping(false);
    // Plain boxes (whole-region activity: TightBoxes off) on the same scene;
    // `on` has the default, tight boxes.
    const vtkSmartPointer<vtkBVHVolumeMapper> on = essOn(true);
    const vtkSmartPointer<vtkBVHVolumeMapper> plain = essOn(false);
    for (vtkGPUVolumeRayCastMapper* m : { static_cast<vtkGPUVolumeRayCastMapper*>(stock.Get()),
           static_cast<vtkGPUVolumeRayCastMapper*>(off.Get()),
           static_cast<vtkGPUVolumeRayCastMapper*>(on.Get()),
           static_cast<vtkGPUVolumeRayCastMapper*>(plain.Get()) })
    {
      const double lo = range[0] + 0.3 * (range[1] - range[0]);
      m->SetAverageIPScalarRange(lo, range[1]);
    }
    const auto imStock = render(stock, image, property, scene, camera);
    const auto imOff = render(off, image, property, scene, camera);
    const auto imOn = render(on, image, property, scene, camera);
    const auto imPlain = render(plain, image, property, scene, camera);
    const ImageDiff plainStock = compareImages(imPlain, imStock);
    const ImageDiff onOff = compareImages(imOn, imOff);
    const ImageDiff onStock = compareImages(imOn, imStock);
    const ImageDiff offStock = compareImages(imOff, imStock);
    std::printf("[lossless] %-10s %-45s active %5.1f%% clusters %5lld | on-off max %d mean %.4f"
                " | on-stock max %d mean %.4f | off-stock max %d | plain-stock max %d (%lld boxes)"
                " | covered px %ld\n",
      name.c_str(), describe(scene).c_str(),
      100.0 * double(on->GetNumberOfActiveRegions()) / double(std::max<vtkIdType>(1, on->GetNumberOfRegions())),
      static_cast<long long>(on->GetNumberOfClusters()), onOff.maxAbs, onOff.meanAbs,
      onStock.maxAbs, onStock.meanAbs, offStock.maxAbs, plainStock.maxAbs,
      static_cast<long long>(plain->GetNumberOfClusters()), onStock.covered);
    std::fflush(stdout);
    if (onOff.maxAbs > kBound)
    {
      printMismatch(property, imOn, imOff);
    }
    EXPECT_GT(onStock.covered, 0) << describe(scene) << ": the scene shows nothing";
    EXPECT_TRUE(on->GetSkippingActive()) << describe(scene) << ": " << on->GetSkippingStatus();
    EXPECT_LE(onOff.maxAbs, kBound) << describe(scene);
    EXPECT_LE(onStock.maxAbs, kBound) << describe(scene);
    EXPECT_LE(offStock.maxAbs, kBound) << describe(scene);
    EXPECT_TRUE(on->GetTightBoxesActive()) << describe(scene) << ": " << on->GetSkippingStatus();
    EXPECT_FALSE(plain->GetTightBoxesActive()) << describe(scene);
    EXPECT_LE(plainStock.maxAbs, kBound) << describe(scene) << " (plain boxes)";
    worst = std::max({ worst, onOff.maxAbs, onStock.maxAbs, plainStock.maxAbs });
  }
  std::printf("[lossless] %s: worst max |diff| over %zu scenes = %d (bound %d)\n", name.c_str(),
    scenes().size(), worst, kBound);
}

// The shader pass the mapper puts into the volume's property keys dies with
// the mapper and the volume. vtkInformation::Append(ObjectBaseVectorKey)
// registers the object twice and releases it once (VTK 9.1 and 9.2), so
// the pass leaked; found by LeakSanitizer (scripts/sanitize.sh).
TEST(MapperLifetime, ShaderPassIsReleased)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(12, 12, 12);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* v = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int i = 0; i < 12 * 12 * 12; ++i)
  {
    v[i] = (i % 12) < 4 ? 200 : 0; // one visible slab, the rest empty
  }
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkRenderer* renderer = sharedRenderer(window);
  renderer->RemoveAllViewProps();
  vtkWeakPointer<vtkObjectBase> pass;
  {
    vtkNew<vtkBVHVolumeMapper> mapper;
    mapper->SetInputData(image);
    mapper->SetMaxActiveFraction(1.0);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0.0, 0.0);
    opacity->AddPoint(100.0, 0.0);
    opacity->AddPoint(200.0, 0.5);
    vtkNew<vtkVolumeProperty> property;
    property->SetScalarOpacity(opacity);
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    renderer->AddVolume(volume);
    renderer->ResetCamera();
    window->Render();
    vtkInformation* keys = volume->GetPropertyKeys();
    ASSERT_TRUE(keys && keys->Has(vtkOpenGLRenderPass::RenderPasses()));
    ASSERT_EQ(keys->Length(vtkOpenGLRenderPass::RenderPasses()), 1);
    pass = keys->Get(vtkOpenGLRenderPass::RenderPasses(), 0);
    ASSERT_NE(pass.GetPointer(), nullptr);
    window->Render(); // a second frame must not add the pass again
    EXPECT_EQ(keys->Length(vtkOpenGLRenderPass::RenderPasses()), 1);
    renderer->RemoveAllViewProps();
    mapper->ReleaseGraphicsResources(window);
  }
  EXPECT_EQ(pass.GetPointer(), nullptr)
    << "the shader pass outlives its mapper and volume, reference count "
    << (pass ? pass->GetReferenceCount() : 0);
}

INSTANTIATE_TEST_SUITE_P(RealVolumes, Lossless,
  ::testing::Values("ch2better", "cthead", "stent", "frog", "lung1", "mni152", "aal", "inia19"),
  [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

} // namespace
