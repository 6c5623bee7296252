// SPDX-License-Identifier: BSD-3-Clause
// VTK regression-image tests of vtkBVHVolumeMapper, one scene per feature, in
// the style of VTK's own GPU volume tests: the scene is rendered with the
// BVH mapper (empty-space skipping on) and compared with vtkTesting against
// a committed baseline (Testing/Data/Baseline/<case>.png).
//
// The baselines are renders of the same scenes by the stock
// vtkOpenGLGPUVolumeRayCastMapper (except the diagnostic case, which only our
// mapper draws):
//   TestRegressionImages <case> --make-baseline <out.png>
// Test:
//   TestRegressionImages <case> -V <baseline.png> -T <temp dir>
#include "TestVolumes.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkContourValues.h>
#include <vtkImageAppendComponents.h>
#include <vtkImageData.h>
#include <vtkImageShiftScale.h>
#include <vtkImageThreshold.h>
#include <vtkNew.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRegressionTestImage.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <string>

namespace
{

struct Scene
{
  vtkSmartPointer<vtkImageData> image;
  vtkNew<vtkVolumeProperty> property;
  vtkNew<vtkRenderer> renderer;
  std::function<void(vtkGPUVolumeRayCastMapper*)> configure = [](vtkGPUVolumeRayCastMapper*) {};
  std::function<void(vtkCamera*)> camera = [](vtkCamera*) {};
  bool diagnostic = false;
};

void ramp(vtkVolumeProperty* p, double lo, double hi, double zeroUntil, double full, double alpha)
{
  vtkNew<vtkPiecewiseFunction> o;
  o->AddPoint(lo, 0.0);
  o->AddPoint(lo + zeroUntil * (hi - lo), 0.0);
  o->AddPoint(lo + full * (hi - lo), alpha);
  o->AddPoint(hi, alpha);
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(lo, 0.1, 0.1, 0.3);
  c->AddRGBPoint(lo + 0.5 * (hi - lo), 0.9, 0.5, 0.3);
  c->AddRGBPoint(hi, 1.0, 1.0, 0.9);
  p->SetScalarOpacity(o);
  p->SetColor(c);
  p->SetInterpolationTypeToLinear();
}

void range(vtkImageData* image, double r[2])
{
  image->GetPointData()->GetScalars()->GetRange(r);
}

void load(Scene& s, double r[2], const char* volume)
{
  s.image = bvhv::test::readImage(volume);
  range(s.image, r);
}

std::function<void(vtkCamera*)> orbit(double az, double el)
{
  return [az, el](vtkCamera* c) {
    c->Azimuth(az);
    c->Elevation(el);
    c->OrthogonalizeViewUp();
  };
}

void sceneCompositeShaded(Scene& s)
{
  double r[2];
  load(s, r, "cthead");
  ramp(s.property, r[0], r[1], 0.40, 0.55, 0.8);
  s.property->ShadeOn();
  s.camera = orbit(30, 20);
}

void sceneMaximumIntensity(Scene& s)
{
  double r[2];
  load(s, r, "stent");
  ramp(s.property, r[0], r[1], 0.25, 0.8, 1.0);
  s.configure = [](vtkGPUVolumeRayCastMapper* m) { m->SetBlendModeToMaximumIntensity(); };
  s.camera = orbit(60, 10);
}

void sceneMinimumIntensity(Scene& s)
{
  double r[2];
  load(s, r, "ch2better");
  ramp(s.property, r[0], r[1], 0.0, 0.3, 1.0);
  vtkPiecewiseFunction* o = s.property->GetScalarOpacity();
  o->RemoveAllPoints();
  o->AddPoint(r[0], 1.0);
  o->AddPoint(r[0] + 0.45 * (r[1] - r[0]), 1.0);
  o->AddPoint(r[0] + 0.5 * (r[1] - r[0]), 0.0);
  o->AddPoint(r[1], 0.0);
  s.configure = [](vtkGPUVolumeRayCastMapper* m) { m->SetBlendModeToMinimumIntensity(); };
  s.camera = orbit(90, 0);
}

void sceneAverageIntensity(Scene& s)
{
  double r[2];
  load(s, r, "frog");
  ramp(s.property, r[0], r[1], 0.05, 0.5, 1.0);
  const double lo = r[0] + 0.1 * (r[1] - r[0]);
  const double hi = r[1];
  s.configure = [lo, hi](vtkGPUVolumeRayCastMapper* m) {
    m->SetBlendModeToAverageIntensity();
    m->SetAverageIPScalarRange(lo, hi);
  };
  s.camera = orbit(0, 60);
}

void sceneAdditive(Scene& s)
{
  double r[2];
  load(s, r, "stent");
  ramp(s.property, r[0], r[1], 0.3, 0.6, 0.02);
  s.configure = [](vtkGPUVolumeRayCastMapper* m) { m->SetBlendModeToAdditive(); };
  s.camera = orbit(20, 20);
}

void sceneIsosurface(Scene& s)
{
  double r[2];
  load(s, r, "cthead");
  ramp(s.property, r[0], r[1], 0.0, 0.1, 1.0);
  s.property->ShadeOn();
  s.property->GetIsoSurfaceValues()->SetValue(0, r[0] + 0.26 * (r[1] - r[0]));
  s.property->GetIsoSurfaceValues()->SetValue(1, r[0] + 0.45 * (r[1] - r[0]));
  s.configure = [](vtkGPUVolumeRayCastMapper* m) { m->SetBlendModeToIsoSurface(); };
  s.camera = orbit(-40, 25);
}

void sceneCropping(Scene& s)
{
  double r[2];
  load(s, r, "ch2better");
  ramp(s.property, r[0], r[1], 0.3, 0.6, 0.6);
  double b[6];
  s.image->GetBounds(b);
  const double planes[6] = { b[0], 0.5 * (b[0] + b[1]), b[2], 0.6 * b[2] + 0.4 * b[3], b[4],
    b[5] };
  s.configure = [planes](vtkGPUVolumeRayCastMapper* m) {
    m->CroppingOn();
    m->SetCroppingRegionPlanes(planes);
    m->SetCroppingRegionFlagsToSubVolume();
  };
  s.camera = orbit(35, 30);
}

void sceneClippingPlane(Scene& s)
{
  double r[2];
  load(s, r, "frog");
  ramp(s.property, r[0], r[1], 0.1, 0.4, 0.5);
  double c[3];
  s.image->GetCenter(c);
  s.configure = [c](vtkGPUVolumeRayCastMapper* m) {
    vtkNew<vtkPlane> plane;
    plane->SetOrigin(c[0], c[1], c[2]);
    plane->SetNormal(0.6, 0.0, 0.8);
    m->AddClippingPlane(plane);
  };
  s.camera = orbit(45, 20);
}

void sceneJittering(Scene& s)
{
  double r[2];
  load(s, r, "lung1");
  ramp(s.property, r[0], r[1], 0.45, 0.6, 0.4);
  s.configure = [](vtkGPUVolumeRayCastMapper* m) { m->UseJitteringOn(); };
  s.camera = orbit(0, 90);
}

void sceneCameraInside(Scene& s)
{
  double r[2];
  load(s, r, "ch2better");
  ramp(s.property, r[0], r[1], 0.3, 0.6, 0.3);
  double c[3];
  s.image->GetCenter(c);
  s.camera = [c](vtkCamera* cam) {
    cam->SetPosition(c[0] + 5.0, c[1] + 10.0, c[2] + 3.0);
    cam->SetFocalPoint(c[0] - 50.0, c[1] - 80.0, c[2] - 10.0);
    cam->SetViewAngle(75.0);
    cam->SetViewUp(0, 0, 1);
  };
}

void sceneParallelProjection(Scene& s)
{
  double r[2];
  load(s, r, "mni152");
  ramp(s.property, r[0], r[1], 0.35, 0.7, 0.5);
  s.property->ShadeOn();
  s.camera = [](vtkCamera* c) {
    c->ParallelProjectionOn();
    c->Azimuth(120);
    c->Elevation(15);
    c->OrthogonalizeViewUp();
  };
}

void sceneIndependentComponents(Scene& s)
{
  double r[2];
  // Two components: the brain, and its inverse over the same range.
  vtkSmartPointer<vtkImageData> brain = bvhv::test::readImage("ch2better");
  range(brain, r);
  vtkNew<vtkImageShiftScale> inverse;
  inverse->SetInputData(brain);
  inverse->SetShift(-r[1]);
  inverse->SetScale(-1.0);
  inverse->SetOutputScalarType(brain->GetScalarType());
  vtkNew<vtkImageAppendComponents> both;
  both->AddInputData(brain);
  both->AddInputConnection(inverse->GetOutputPort());
  both->Update();
  s.image = both->GetOutput();
  s.property->IndependentComponentsOn();
  vtkNew<vtkVolumeProperty> scratch;
  ramp(s.property, r[0], r[1], 0.5, 0.8, 0.5);
  ramp(scratch, r[0], r[1], 0.6, 0.7, 0.1);
  s.property->SetScalarOpacity(1, scratch->GetScalarOpacity());
  vtkNew<vtkColorTransferFunction> blue;
  blue->AddRGBPoint(r[0], 0.0, 0.2, 0.8);
  blue->AddRGBPoint(r[1], 0.3, 0.8, 1.0);
  s.property->SetColor(1, blue);
  s.camera = orbit(-60, 10);
}

void sceneOpaqueGeometry(Scene& s)
{
  double r[2];
  load(s, r, "cthead");
  ramp(s.property, r[0], r[1], 0.40, 0.55, 0.6);
  double c[3];
  s.image->GetCenter(c);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(c[0] + 40.0, c[1], c[2]);
  sphere->SetRadius(45.0);
  sphere->SetThetaResolution(32);
  sphere->SetPhiResolution(32);
  vtkNew<vtkPolyDataMapper> pm;
  pm->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(pm);
  actor->GetProperty()->SetColor(0.2, 0.8, 0.3);
  s.renderer->AddActor(actor);
  s.camera = orbit(70, 30);
}

void sceneBinaryMask(Scene& s)
{
  double r[2];
  load(s, r, "frog");
  ramp(s.property, r[0], r[1], 0.1, 0.4, 0.6);
  // Mask: voxels above a quarter of the range.
  vtkNew<vtkImageThreshold> mask;
  mask->SetInputData(s.image);
  mask->ThresholdByUpper(r[0] + 0.25 * (r[1] - r[0]));
  mask->SetInValue(255);
  mask->SetOutValue(0);
  mask->SetOutputScalarTypeToUnsignedChar();
  mask->Update();
  vtkSmartPointer<vtkImageData> maskImage = mask->GetOutput();
  s.configure = [maskImage](vtkGPUVolumeRayCastMapper* m) {
    m->SetMaskTypeToBinary();
    m->SetMaskInput(maskImage);
  };
  s.camera = orbit(10, 40);
}

void sceneDiagnostic(Scene& s, bool nodes)
{
  double r[2];
  load(s, r, "stent");
  ramp(s.property, r[0], r[1], 0.3, 0.6, 0.2);
  s.diagnostic = true;
  s.configure = [nodes](vtkGPUVolumeRayCastMapper* m) {
    auto* bvh = vtkBVHVolumeMapper::SafeDownCast(m);
    if (bvh)
    {
      bvh->SetDiagnosticMode(nodes ? vtkBVHVolumeMapper::DIAGNOSTIC_BVH_NODES
                                   : vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES);
      bvh->SetDiagnosticScale(nodes ? 120.0 : 200.0);
    }
  };
  s.camera = orbit(30, 20);
}

// Each case fills the scene; returns false for an unknown name.
bool buildScene(const std::string& name, Scene& s)
{
  using Build = std::function<void(Scene&)>;
  static const std::map<std::string, Build> cases = {
    { "CompositeShaded", sceneCompositeShaded },
    { "MaximumIntensity", sceneMaximumIntensity },
    { "MinimumIntensity", sceneMinimumIntensity },
    { "AverageIntensity", sceneAverageIntensity },
    { "Additive", sceneAdditive },
    { "Isosurface", sceneIsosurface },
    { "Cropping", sceneCropping },
    { "ClippingPlane", sceneClippingPlane },
    { "Jittering", sceneJittering },
    { "CameraInside", sceneCameraInside },
    { "ParallelProjection", sceneParallelProjection },
    { "IndependentComponents", sceneIndependentComponents },
    { "OpaqueGeometry", sceneOpaqueGeometry },
    { "BinaryMask", sceneBinaryMask },
    { "DiagnosticNodes", [](Scene& s) { sceneDiagnostic(s, true); } },
    { "DiagnosticSamples", [](Scene& s) { sceneDiagnostic(s, false); } },
  };
  const auto it = cases.find(name);
  if (it == cases.end())
  {
    return false;
  }
  it->second(s);
  return true;
}

} // namespace

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: %s <case> (-V baseline.png -T tmp | --make-baseline out.png)\n",
      argv[0]);
    return 2;
  }
  const std::string name = argv[1];
  Scene scene;
  if (!buildScene(name, scene))
  {
    std::fprintf(stderr, "unknown case %s\n", name.c_str());
    return 2;
  }
  std::string baselineOut;
  for (int i = 2; i + 1 < argc; ++i)
  {
    if (std::strcmp(argv[i], "--make-baseline") == 0)
    {
      baselineOut = argv[i + 1];
    }
  }
  const bool stock = !baselineOut.empty() && !scene.diagnostic;

  vtkSmartPointer<vtkGPUVolumeRayCastMapper> mapper;
  vtkSmartPointer<vtkBVHVolumeMapper> bvh;
  if (stock)
  {
    mapper = vtkSmartPointer<vtkOpenGLGPUVolumeRayCastMapper>::New();
  }
  else
  {
    bvh = vtkSmartPointer<vtkBVHVolumeMapper>::New();
    bvh->SetMaxActiveFraction(1.0); // always exercise the skipping shader
    mapper = bvh;
  }
  mapper->SetInputData(scene.image);
  mapper->SetAutoAdjustSampleDistances(0);
  double spacing[3];
  scene.image->GetSpacing(spacing);
  mapper->SetSampleDistance(static_cast<float>(0.6 * std::min(spacing[0], std::min(spacing[1], spacing[2]))));
  scene.configure(mapper);

  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(scene.property);
  vtkNew<vtkRenderWindow> window;
  window->SetMultiSamples(0);
  window->SetSize(240, 240);
  window->AddRenderer(scene.renderer);
  scene.renderer->SetBackground(0.1, 0.1, 0.12);
  scene.renderer->AddVolume(volume);
  scene.renderer->ResetCamera();
  scene.camera(scene.renderer->GetActiveCamera());
  if (name != "CameraInside")
  {
    scene.renderer->ResetCameraClippingRange();
  }
  else
  {
    scene.renderer->GetActiveCamera()->SetClippingRange(0.5, 2000.0);
  }
  window->Render();

  if (bvh)
  {
    std::printf("%s: skipping %s, %lld of %lld regions active, %lld clusters, %lld BVH nodes\n",
      name.c_str(), bvh->GetSkippingStatus(), static_cast<long long>(bvh->GetNumberOfActiveRegions()),
      static_cast<long long>(bvh->GetNumberOfRegions()),
      static_cast<long long>(bvh->GetNumberOfClusters()),
      static_cast<long long>(bvh->GetNumberOfBVHNodes()));
    if (!bvh->GetSkippingActive())
    {
      std::fprintf(stderr, "%s: skipping was expected to be on\n", name.c_str());
      return 1;
    }
  }
  if (!baselineOut.empty())
  {
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window);
    grab->ReadFrontBufferOff();
    vtkNew<vtkPNGWriter> writer;
    writer->SetInputConnection(grab->GetOutputPort());
    writer->SetFileName(baselineOut.c_str());
    writer->Write();
    std::printf("wrote %s (%s mapper)\n", baselineOut.c_str(), stock ? "stock" : "BVH");
    return 0;
  }
  const int result = vtkRegressionTestImage(window);
  return result == vtkTesting::PASSED ? 0 : 1;
}
