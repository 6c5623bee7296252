// SPDX-License-Identifier: BSD-3-Clause
// Stiff and extreme cases (issue 6): geometry, spacing, orientation, scalar
// ranges, special float values, degenerate extents and steep transfer
// functions. In each case the mapper with ESS forced on, with ESS off and the
// stock vtkOpenGLGPUVolumeRayCastMapper render the same image (max |diff|
// printed, 0 required), nothing crashes, and VTK reports no error. Bad
// inputs (BadInput.*) must give a VTK error or warning and no crash; the
// lifecycle cases (Lifecycle.*) edit, release, share and toggle.
//
// The framebuffer is RGBA8: a NaN produced by a ray cannot show as NaN, it
// shows as a pixel that differs from the stock mapper's (or as black where
// the stock one is not), which the comparison catches.
#include "RenderHelpers.h"
#include "TestVolumes.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkMatrix3x3.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkShortArray.h>
#include <vtkSphereSource.h>
#include <vtkTransform.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>
#include <vtk_glew.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

using namespace bvhv::test;

namespace
{
constexpr int kWindow = 96;

/// Collects everything VTK prints (errors, warnings) instead of printing it.
class CaptureOutput : public vtkOutputWindow
{
public:
  static CaptureOutput* New();
  vtkTypeMacro(CaptureOutput, vtkOutputWindow);
  void DisplayText(const char* text) override { this->Text += text ? text : ""; }
  void DisplayErrorText(const char* text) override
  {
    this->Errors += 1;
    this->Text += text ? text : "";
  }
  void DisplayWarningText(const char* text) override
  {
    this->Warnings += 1;
    this->Text += text ? text : "";
  }
  void DisplayGenericWarningText(const char* text) override { this->DisplayWarningText(text); }
  void Clear()
  {
    this->Text.clear();
    this->Errors = this->Warnings = 0;
  }
  std::string Text;
  int Errors = 0;
  int Warnings = 0;
};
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

/// A synthetic volume: background `bg`, a few blobs of value `hi` and a ramp
/// band, of any VTK array type (filled through SetComponent as double).
template <class ArrayT>
vtkSmartPointer<vtkImageData> blobs(int nx, int ny, int nz, double bg = 0.0, double hi = 200.0,
  const double spacing[3] = nullptr, int components = 1)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(nx, ny, nz);
  if (spacing)
  {
    image->SetSpacing(spacing[0], spacing[1], spacing[2]);
  }
  vtkNew<ArrayT> a;
  a->SetName("scalars");
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(vtkIdType(nx) * ny * nz);
  const double cx[3] = { 0.3, 0.7, 0.5 }, cy[3] = { 0.4, 0.6, 0.5 }, cz[3] = { 0.5, 0.3, 0.7 };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        const double x = (i + 0.5) / nx, y = (j + 0.5) / ny, z = (k + 0.5) / nz;
        double v = bg;
        for (int b = 0; b < 3; ++b)
        {
          const double d2 = (x - cx[b]) * (x - cx[b]) + (y - cy[b]) * (y - cy[b]) +
            (z - cz[b]) * (z - cz[b]);
          const double r = 0.12 + 0.04 * b;
          if (d2 < r * r)
          {
            v = bg + (hi - bg) * (0.5 + 0.5 * (1.0 - std::sqrt(d2) / r)) * (b + 1) / 3.0;
          }
        }
        const vtkIdType id = i + vtkIdType(nx) * (j + vtkIdType(ny) * k);
        for (int c = 0; c < components; ++c)
        {
          a->SetComponent(id, c, c == 0 ? v : bg + (hi - bg) * x);
        }
      }
  image->GetPointData()->SetScalars(a);
  return image;
}

/// Composite TF with zero gaps over the scalar range: zero at the background,
/// two bumps.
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

/// What one case sets up before the three renders.
struct Case
{
  vtkSmartPointer<vtkImageData> image;
  vtkSmartPointer<vtkVolumeProperty> property = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkSmartPointer<vtkCamera> camera = vtkSmartPointer<vtkCamera>::New();
  int blend = vtkVolumeMapper::COMPOSITE_BLEND;
  double stepVoxels = 1.0;       ///< sample distance in units of the smallest spacing
  int regionSize = 0;            ///< 0: automatic
  std::function<void(vtkVolume*)> volumeSetup; ///< user transforms etc.
  bool expectShows = true;       ///< the stock image covers some pixels
  bool expectSkipping = true;    ///< ESS is active in the "on" render
};

/// Camera looking at the volume's centre from direction `dir` (world), at
/// `distance` radii; parallel or perspective.
void lookAt(vtkCamera* camera, vtkImageData* image, const double dir[3], double distance = 3.0,
  bool parallel = false, vtkVolume* transformed = nullptr)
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

struct Rendered
{
  std::vector<unsigned char> pixels;
  bool skipping = false;
  std::string status;
  long long active = 0, regions = 0;
};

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

/// Renders stock, ESS off, ESS on; prints and checks.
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
  // Tight boxes (half-edge activity, boxes shrunk to it) on every case too.
  vtkNew<vtkBVHVolumeMapper> tight;
  tight->SetMaxActiveFraction(1.0);
  tight->SetRegionSize(s.regionSize);
  tight->SetTightBoxes(true);
  const Rendered a = renderWith(stock, s, window);
  const Rendered b = renderWith(off, s, window);
  const Rendered c = renderWith(on, s, window);
  const Rendered t = renderWith(tight, s, window);
  const ImageDiff tightStock = compareImages(t.pixels, a.pixels);
  const ImageDiff onOff = compareImages(c.pixels, b.pixels);
  const ImageDiff onStock = compareImages(c.pixels, a.pixels);
  const ImageDiff offStock = compareImages(b.pixels, a.pixels);
  std::printf("[stiff] %-34s active %lld/%lld | on-off max %d mean %.4f | on-stock max %d | "
              "off-stock max %d | tight-stock max %d | covered px %ld | %s\n",
    name.c_str(), c.active, c.regions, onOff.maxAbs, onOff.meanAbs, onStock.maxAbs,
    offStock.maxAbs, tightStock.maxAbs,
    a.pixels.empty() ? 0L : compareImages(a.pixels, a.pixels).covered, c.status.c_str());
  std::fflush(stdout);
  EXPECT_EQ(onOff.maxAbs, 0) << name;
  EXPECT_EQ(onStock.maxAbs, 0) << name;
  EXPECT_EQ(offStock.maxAbs, 0) << name;
  EXPECT_EQ(tightStock.maxAbs, 0) << name << " (tight boxes)";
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

// ---------------------------------------------------------------- geometry

Case syntheticSetup(int n = 48)
{
  Case s;
  s.image = blobs<vtkUnsignedCharArray>(n, n, n);
  bumpsTF(s.property, 0.0, 200.0);
  return s;
}

TEST(Stiff, AxisParallelRays)
{
  // Parallel projection along each axis: every ray has two zero direction
  // components. Perspective along an axis: the central rays do.
  const double axes[6][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 },
    { 0, 0, -1 } };
  for (int a = 0; a < 6; ++a)
  {
    for (int parallel = 0; parallel < 2; ++parallel)
    {
      Case s = syntheticSetup();
      lookAt(s.camera, s.image, axes[a], 3.0, parallel != 0);
      checkCase("axis " + std::to_string(a) + (parallel ? " parallel" : " perspective"), s);
    }
  }
}

TEST(Stiff, GrazingFacesEdgesCorners)
{
  // Region size 8 on a 48^3 volume: region boundaries at voxel 8, 16, ...
  // Parallel rays in the plane of a box face (camera offset so the pixel
  // centres land on x = 16 and 24 exactly), along face diagonals (through
  // edges) and space diagonals (through corners).
  const double dirs[4][3] = { { 0, 1, 0 }, { 1, 1, 0 }, { 1, 1, 1 }, { -1, 1, -1 } };
  for (int d = 0; d < 4; ++d)
  {
    Case s = syntheticSetup();
    s.regionSize = 8;
    lookAt(s.camera, s.image, dirs[d], 3.0, true);
    // A parallel scale that puts pixel centres on whole voxel coordinates
    // (kWindow pixels over 2*scale world units): one voxel per pixel.
    s.camera->SetParallelScale(0.5 * kWindow);
    checkCase("grazing dir " + std::to_string(d), s);
  }
}

TEST(Stiff, CameraInsideAndOnBoxFaces)
{
  // Inside the volume, inside an active box (a blob centre), exactly on a
  // region boundary plane (x = 16, a box face) and on a box corner.
  const double positions[4][3] = { { 24, 24, 24 }, { 14.4, 19.2, 24 }, { 16, 20, 24 },
    { 16, 16, 16 } };
  for (int p = 0; p < 4; ++p)
  {
    for (int parallel = 0; parallel < 2; ++parallel)
    {
      Case s = syntheticSetup();
      s.regionSize = 8;
      s.camera->SetPosition(positions[p]);
      s.camera->SetFocalPoint(positions[p][0] + 10, positions[p][1] - 7, positions[p][2] + 3);
      s.camera->SetViewUp(0, 0, 1);
      s.camera->SetViewAngle(80);
      s.camera->SetParallelProjection(parallel);
      s.camera->SetParallelScale(10);
      s.camera->SetClippingRange(0.01, 200);
      checkCase("camera at " + std::to_string(p) + (parallel ? " parallel" : " perspective"), s);
    }
  }
}

// ---------------------------------------------------------------- spacing, orientation

TEST(Stiff, TinyHugeAndAnisotropicSpacing)
{
  // VTK's GPU ray caster itself loses the image below about 1e-4 world units
  // per voxel (measured with the stock mapper alone: 1e-4 covers 75% of the
  // pixels of 1e-3, 1e-5 none): the 1e-6 case compares empty images.
  const double spacings[][3] = { { 1e-3, 1e-3, 1e-3 }, { 1e-6, 1e-6, 1e-6 }, { 1e6, 1e6, 1e6 },
    { 1, 1, 20 }, { 0.05, 1, 30 }, { 0.02, 10, 1 } };
  const double dir[3] = { 0.6, -0.7, 0.4 };
  for (const auto& sp : spacings)
  {
    Case s;
    s.expectShows = sp[0] != 1e-6;
    s.image = blobs<vtkUnsignedCharArray>(40, 36, 24, 0.0, 200.0, sp);
    bumpsTF(s.property, 0.0, 200.0);
    lookAt(s.camera, s.image, dir);
    std::ostringstream name;
    name << "spacing " << sp[0] << " " << sp[1] << " " << sp[2];
    checkCase(name.str(), s);
  }
}

TEST(Stiff, OrientedVolumes)
{
  const double dir[3] = { 0.5, -0.8, 0.3 };
  {
    // An image direction matrix (rotation about z then x).
    Case s = syntheticSetup(40);
    const double c = std::cos(0.5), si = std::sin(0.5), c2 = std::cos(0.3), s2 = std::sin(0.3);
    const double rz[9] = { c, -si, 0, si, c, 0, 0, 0, 1 };
    const double rx[9] = { 1, 0, 0, 0, c2, -s2, 0, s2, c2 };
    double m[9];
    vtkMatrix3x3::Multiply3x3(rx, rz, m);
    s.image->SetDirectionMatrix(m);
    s.image->SetOrigin(5, -3, 2);
    lookAt(s.camera, s.image, dir);
    checkCase("direction matrix", s);
  }
  {
    // User transform on the vtkVolume: rotation, non-uniform scale, translation.
    Case s = syntheticSetup(40);
    s.volumeSetup = [](vtkVolume* v) {
      v->SetOrientation(25, -40, 10);
      v->SetScale(1.0, 2.5, 0.4);
      v->SetPosition(10, 0, -5);
      vtkNew<vtkTransform> t;
      t->RotateWXYZ(15, 1, 1, 0);
      v->SetUserTransform(t);
    };
    vtkNew<vtkVolume> probe;
    vtkNew<vtkOpenGLGPUVolumeRayCastMapper> m;
    m->SetInputData(s.image);
    probe->SetMapper(m);
    s.volumeSetup(probe);
    lookAt(s.camera, s.image, dir, 3.0, false, probe);
    checkCase("user transform", s);
  }
}

// ---------------------------------------------------------------- scalar values

TEST(Stiff, HugeAndTinyScalarRanges)
{
  const double dir[3] = { 0.3, 0.8, -0.5 };
  struct R
  {
    const char* name;
    double bg, hi;
    int type;
  };
  const R ranges[] = { { "float 1e30", 0.0, 1e30, VTK_FLOAT }, { "float 1e-30", 0.0, 1e-30, VTK_FLOAT },
    { "float offset 1e7+1", 1e7, 1e7 + 1.0, VTK_FLOAT },
    { "double 1e300", -1e300, 1e300, VTK_DOUBLE }, { "double 1e-300", 0.0, 1e-300, VTK_DOUBLE },
    { "int32 +-2e9", -2.0e9, 2.0e9, VTK_INT }, { "int16 full", -32768, 32767, VTK_SHORT },
    { "uint16 tiny range", 1000, 1003, VTK_UNSIGNED_SHORT } };
  for (const R& r : ranges)
  {
    Case s;
    switch (r.type)
    {
      case VTK_FLOAT: s.image = blobs<vtkFloatArray>(40, 40, 40, r.bg, r.hi); break;
      case VTK_DOUBLE: s.image = blobs<vtkDoubleArray>(40, 40, 40, r.bg, r.hi); break;
      case VTK_INT: s.image = blobs<vtkIntArray>(40, 40, 40, r.bg, r.hi); break;
      case VTK_SHORT: s.image = blobs<vtkShortArray>(40, 40, 40, r.bg, r.hi); break;
      default: s.image = blobs<vtkUnsignedShortArray>(40, 40, 40, r.bg, r.hi); break;
    }
    double range[2];
    s.image->GetPointData()->GetScalars()->GetRange(range);
    bumpsTF(s.property, range[0], range[1]);
    // VTK uploads double scalars as 32-bit float: beyond float's range they
    // become +-inf or 0 and the stock mapper shows nothing; ours the same.
    s.expectShows = r.type != VTK_DOUBLE;
    lookAt(s.camera, s.image, dir);
    checkCase(r.name, s);
  }
}

TEST(Stiff, NaNInfAndDenormalFloats)
{
  const double dir[3] = { -0.4, 0.7, 0.6 };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float denorm = std::numeric_limits<float>::denorm_min();
  struct Special
  {
    const char* name;
    std::vector<float> values;
  };
  const Special specials[] = { { "NaN voxels", { nan } }, { "+Inf voxels", { inf } },
    { "-Inf voxels", { -inf } }, { "NaN and +-Inf", { nan, inf, -inf } },
    { "denormals", { denorm, -denorm, 1e-40f } } };
  for (const Special& sp : specials)
  {
    Case s;
    s.image = blobs<vtkFloatArray>(40, 40, 40, 0.0, 200.0);
    auto* a = vtkFloatArray::SafeDownCast(s.image->GetPointData()->GetScalars());
    // One voxel in 97, in and out of the blobs.
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); i += 97)
    {
      a->SetValue(i, sp.values[(i / 97) % sp.values.size()]);
    }
    a->Modified();
    double range[2];
    a->GetRange(range);
    // The TF over the finite part of the data: what a user would set.
    bumpsTF(s.property, 0.0, 200.0);
    lookAt(s.camera, s.image, dir);
    std::ostringstream name;
    name << sp.name << " (range " << range[0] << ".." << range[1] << ")";
    checkCase(name.str(), s);
  }
}

// ---------------------------------------------------------------- extents

TEST(Stiff, ConstantVolumes)
{
  const double dir[3] = { 0.3, -0.5, 0.8 };
  {
    // Seen: every region active.
    Case s;
    s.image = blobs<vtkUnsignedCharArray>(32, 32, 32, 7.0, 7.0);
    vtkNew<vtkPiecewiseFunction> o;
    o->AddPoint(0, 0.0);
    o->AddPoint(7, 0.05);
    o->AddPoint(255, 0.0);
    s.property->SetScalarOpacity(o);
    lookAt(s.camera, s.image, dir);
    checkCase("constant, visible", s);
  }
  {
    // Invisible: no region active, the rays end at once.
    Case s;
    s.image = blobs<vtkFloatArray>(32, 32, 32, -3.5, -3.5);
    vtkNew<vtkPiecewiseFunction> o;
    o->AddPoint(-10, 0.0);
    o->AddPoint(-3.6, 0.0);
    o->AddPoint(-3.4, 0.0);
    o->AddPoint(10, 1.0);
    s.property->SetScalarOpacity(o);
    s.expectShows = false;
    lookAt(s.camera, s.image, dir);
    checkCase("constant, invisible", s);
  }
}

TEST(Stiff, ThinTinyAndPrimeExtents)
{
  const double dir[3] = { 0.45, -0.6, 0.66 };
  struct E
  {
    int nx, ny, nz;
    bool shows;
  };
  // 1-voxel-thick slabs along each axis, 1x1x1, 2x2x2, primes, non-powers of
  // two. A 1-voxel-thick image has zero-thickness bounds: VTK's ray caster
  // shows nothing there (nor 1x1x1); ours must agree.
  const E extents[] = { { 64, 64, 1, false }, { 64, 1, 64, false }, { 1, 64, 64, false },
    { 1, 1, 1, false }, { 2, 2, 2, true }, { 31, 17, 23, true }, { 100, 37, 61, true },
    { 127, 3, 5, true } };
  for (const E& e : extents)
  {
    Case s;
    s.image = blobs<vtkUnsignedShortArray>(e.nx, e.ny, e.nz, 0.0, 4000.0);
    s.expectShows = e.shows;
    if (e.nx * e.ny * e.nz <= 8)
    {
      // Too small for blobs: a ramp.
      auto* a = s.image->GetPointData()->GetScalars();
      for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
      {
        a->SetComponent(i, 0, 1000.0 * (i + 1));
      }
      a->Modified();
    }
    double range[2];
    s.image->GetPointData()->GetScalars()->GetRange(range);
    bumpsTF(s.property, std::min(range[0], 0.0), std::max(range[1], 1.0));
    if (e.nx * e.ny * e.nz <= 8)
    {
      vtkPiecewiseFunction* o = s.property->GetScalarOpacity();
      o->RemoveAllPoints();
      o->AddPoint(0, 0.0);
      o->AddPoint(range[1], 0.9);
    }
    lookAt(s.camera, s.image, dir);
    std::ostringstream name;
    name << "extent " << e.nx << "x" << e.ny << "x" << e.nz;
    checkCase(name.str(), s);
  }
}

// ---------------------------------------------------------------- stiff TFs

Case realSetup(const std::string& volume)
{
  Case s;
  s.image = readImage(volume);
  const double dir[3] = { 0.55, -0.65, 0.5 };
  lookAt(s.camera, s.image, dir);
  return s;
}

TEST(Stiff, SteepTransferFunctions)
{
  Case base = realSetup("cthead");
  double range[2];
  base.image->GetPointData()->GetScalars()->GetRange(range);
  const double w = range[1] - range[0];
  const double v = range[0] + 0.4 * w; // inside bone/tissue values
  const double entry = w / 1024.0;     // one entry of VTK's opacity table
  struct T
  {
    const char* name;
    std::vector<std::pair<double, double>> points;
    double step = 1.0;
    bool shows = true;
  };
  const T tfs[] = {
    { "single-value spike", { { range[0], 0 }, { v - 1e-3, 0 }, { v, 1.0 }, { v + 1e-3, 0 }, { range[1], 0 } },
      1.0, false }, // no sample hits +-1e-3 of v: the stock image is empty too
    { "spike narrower than a table entry",
      { { range[0], 0 }, { v + 0.3 * entry, 0 }, { v + 0.5 * entry, 0.9 }, { v + 0.7 * entry, 0 },
        { range[1], 0 } } },
    { "step function", { { range[0], 0 }, { v, 0 }, { std::nextafter(v, range[1]), 1.0 }, { range[1], 1.0 } } },
    { "opacity 1 everywhere", { { range[0], 1.0 }, { range[1], 1.0 } } },
    { "two steps 0/1/0", { { range[0], 0 }, { v, 0 }, { v + 1e-6, 1.0 }, { v + 0.1 * w, 1.0 },
                           { v + 0.1 * w + 1e-6, 0 }, { range[1], 0 } } },
    { "band, step 0.05 voxel (opacity correction)",
      { { range[0], 0 }, { v, 0 }, { v + 0.05 * w, 0.5 }, { v + 0.1 * w, 0 }, { range[1], 0 } }, 0.05 },
    { "band, step 4 voxels",
      { { range[0], 0 }, { v, 0 }, { v + 0.05 * w, 0.5 }, { v + 0.1 * w, 0 }, { range[1], 0 } }, 4.0 },
  };
  for (const T& t : tfs)
  {
    Case s = base;
    s.property = vtkSmartPointer<vtkVolumeProperty>::New();
    vtkNew<vtkPiecewiseFunction> o;
    for (const auto& p : t.points)
    {
      o->AddPoint(p.first, p.second);
    }
    vtkNew<vtkColorTransferFunction> c;
    c->AddRGBPoint(range[0], 1, 1, 1);
    c->AddRGBPoint(range[1], 1, 0.5, 0.2);
    s.property->SetScalarOpacity(o);
    s.property->SetColor(c);
    s.property->SetInterpolationTypeToLinear();
    s.stepVoxels = t.step;
    s.expectShows = t.shows;
    checkCase(t.name, s);
  }
  // The same stiff functions with shading (gradient apron) and in MIP.
  for (int blend : { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, vtkVolumeMapper::COMPOSITE_BLEND })
  {
    Case s = base;
    s.property = vtkSmartPointer<vtkVolumeProperty>::New();
    vtkNew<vtkPiecewiseFunction> o;
    o->AddPoint(range[0], 0);
    o->AddPoint(v, 0);
    o->AddPoint(std::nextafter(v, range[1]), 1.0);
    o->AddPoint(range[1], 1.0);
    s.property->SetScalarOpacity(o);
    s.property->SetShade(blend == vtkVolumeMapper::COMPOSITE_BLEND);
    s.property->SetInterpolationTypeToLinear();
    s.blend = blend;
    checkCase(blend == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND ? "step, MIP" : "step, shaded", s);
  }
}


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
Case syntheticSetup(int n);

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
  checkBad("rectilinear grid input", [](vtkGPUVolumeRayCastMapper* m) {
    vtkNew<vtkRectilinearGrid> grid;
    grid->SetDimensions(4, 4, 4);
    for (int a = 0; a < 3; ++a)
    {
      vtkNew<vtkDoubleArray> x;
      for (double v : { 0.0, 1.0, 3.0, 7.0 })
      {
        x->InsertNextValue(v);
      }
      a == 0 ? grid->SetXCoordinates(x) : a == 1 ? grid->SetYCoordinates(x) : grid->SetZCoordinates(x);
    }
    vtkNew<vtkUnsignedCharArray> s;
    s->SetNumberOfTuples(64);
    s->Fill(100);
    grid->GetPointData()->SetScalars(s);
    m->SetInputData(grid);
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

// ---------------------------------------------------------------- lifecycle

long residentKiB()
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
  {
    if (line.rfind("VmRSS:", 0) == 0)
    {
      return std::atol(line.c_str() + 6);
    }
  }
  return -1;
}

/// A volume showing `s` through `mapper` (ESS forced on), kept in the
/// renderers given, which look through the case's camera.
vtkSmartPointer<vtkVolume> showVolume(
  vtkBVHVolumeMapper* mapper, const Case& s, std::initializer_list<vtkRenderer*> renderers)
{
  mapper->SetMaxActiveFraction(1.0);
  mapper->SetInputData(s.image);
  auto volume = vtkSmartPointer<vtkVolume>::New();
  volume->SetMapper(mapper);
  volume->SetProperty(s.property);
  for (vtkRenderer* r : renderers)
  {
    r->AddVolume(volume);
    r->SetActiveCamera(s.camera);
  }
  return volume;
}

TEST(Lifecycle, ThousandTransferFunctionEdits)
{
  // 1000 opacity edits that move a band across the range (the bits change on
  // most of them: activity, clustering, BVH and upload run each time).
  // Host memory (RSS) and the mapper's GPU bytes must stay flat.
  Case s = syntheticSetup(48);
  const double dir[3] = { 0.6, 0.5, 0.6 };
  lookAt(s.camera, s.image, dir);
  vtkRenderWindow* window = sharedWindow(48);
  vtkRenderer* renderer = sharedRenderer(window);
  renderer->RemoveAllViewProps();
  vtkNew<vtkBVHVolumeMapper> mapper;
  const vtkSmartPointer<vtkVolume> volume = showVolume(mapper, s, { renderer });
  vtkPiecewiseFunction* o = s.property->GetScalarOpacity();
  long rss100 = 0, gpu100 = 0, maxGpu = 0;
  const int edits = 1000;
  for (int i = 0; i < edits; ++i)
  {
    const double c = 20.0 + 160.0 * (0.5 + 0.5 * std::sin(0.37 * i));
    o->RemoveAllPoints();
    o->AddPoint(0, 0);
    o->AddPoint(c - 10, 0);
    o->AddPoint(c, 0.6);
    o->AddPoint(c + 10, 0);
    o->AddPoint(255, 0);
    window->Render();
    maxGpu = std::max<long>(maxGpu, mapper->GetGPUMemoryBytes());
    if (i == 99)
    {
      rss100 = residentKiB();
      gpu100 = mapper->GetGPUMemoryBytes();
    }
  }
  const long rssEnd = residentKiB();
  std::printf("[lifecycle] %d TF edits: activity passes %lld, clusterings %lld, BVH builds %lld, "
              "uploads %lld\n[lifecycle] host RSS after edit 100: %ld KiB, after %d: %ld KiB "
              "(%+ld KiB); mapper host bytes %lld; BVH texture bytes after edit 100: %ld, at the "
              "end: %lld, max %ld\n",
    edits, (long long)mapper->GetActivityPasses(), (long long)mapper->GetClusteringPasses(),
    (long long)mapper->GetBVHBuilds(), (long long)mapper->GetBVHUploads(), rss100, edits, rssEnd,
    rssEnd - rss100, (long long)mapper->GetHostMemoryBytes(), gpu100,
    (long long)mapper->GetGPUMemoryBytes(), maxGpu);
  EXPECT_GT(mapper->GetClusteringPasses(), edits / 2) << "the edits should change the bits";
  // 900 rebuilds leaking even 10 KiB each would add 9 MiB. Under
  // AddressSanitizer freed blocks sit in its quarantine (RSS grows by design)
  // and LeakSanitizer checks for leaks at exit instead.
#if defined(__SANITIZE_ADDRESS__)
  std::printf("[lifecycle] AddressSanitizer build: RSS not checked (quarantine), LSan checks leaks\n");
#else
  EXPECT_LT(rssEnd - rss100, 4 * 1024) << "host memory grows with TF edits";
#endif
  EXPECT_LE(maxGpu, 16 * 4096 * 4) << "the node texture should stay a few rows";
  renderer->RemoveAllViewProps();
}

TEST(Lifecycle, ReleaseRemoveReAddToggle)
{
  Case s = syntheticSetup(48);
  const double dir[3] = { -0.6, 0.5, 0.4 };
  lookAt(s.camera, s.image, dir);
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkRenderer* renderer = sharedRenderer(window);
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  const std::vector<unsigned char> reference = renderWith(stock, s, window).pixels;

  renderer->RemoveAllViewProps();
  vtkNew<vtkBVHVolumeMapper> mapper;
  const vtkSmartPointer<vtkVolume> volume = showVolume(mapper, s, { renderer });
  auto frame = [&](const char* what, bool expectSkipping) {
    window->Render();
    const ImageDiff d = compareImages(grabRGBA(window), reference);
    std::printf("[lifecycle] %-38s vs stock max %d | %s | uploads %lld\n", what, d.maxAbs,
      mapper->GetSkippingStatus(), (long long)mapper->GetBVHUploads());
    EXPECT_EQ(d.maxAbs, 0) << what;
    EXPECT_GT(d.covered, 0) << what;
    EXPECT_EQ(mapper->GetSkippingActive(), expectSkipping) << what << ": " << mapper->GetSkippingStatus();
  };
  frame("first frame", true);
  const vtkIdType uploads = mapper->GetBVHUploads();
  mapper->ReleaseGraphicsResources(window);
  frame("after ReleaseGraphicsResources", true);
  EXPECT_EQ(mapper->GetBVHUploads(), uploads + 1) << "the node texture is uploaded again";
  // (vtkRenderWindow::ReleaseGraphicsResources followed by another render
  // breaks VTK 9.2's own GL state with the stock mapper alone: not tested.)
  volume->ReleaseGraphicsResources(window);
  frame("after the volume released its resources", true);
  renderer->RemoveVolume(volume);
  window->Render();
  renderer->AddVolume(volume);
  frame("volume removed and re-added", true);
  mapper->SetEmptySpaceSkipping(false);
  frame("ESS toggled off", false);
  mapper->SetEmptySpaceSkipping(true);
  frame("ESS toggled on again", true);
  mapper->SetClusteringMethod(vtkBVHVolumeMapper::SAT_CUBES);
  mapper->SetRegionSize(16);
  frame("SAT cubes, region size 16", true);
  renderer->RemoveAllViewProps();
}

TEST(Lifecycle, TwoWindowsShareOneMapper)
{
  // One mapper (one volume) shown in two render windows, i.e. two GL
  // contexts: the node texture follows the context.
  Case s = syntheticSetup(48);
  const double dir[3] = { 0.4, -0.5, -0.7 };
  lookAt(s.camera, s.image, dir);
  vtkRenderWindow* first = sharedWindow(kWindow);
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  const std::vector<unsigned char> reference = renderWith(stock, s, first).pixels;
  vtkRenderer* r1 = sharedRenderer(first);
  r1->RemoveAllViewProps();

  vtkNew<vtkRenderWindow> second;
  second->SetOffScreenRendering(1);
  second->SetMultiSamples(0);
  second->SetSize(kWindow, kWindow);
  vtkNew<vtkRenderer> r2;
  second->AddRenderer(r2);

  vtkNew<vtkBVHVolumeMapper> mapper;
  const vtkSmartPointer<vtkVolume> volume = showVolume(mapper, s, { r1, r2 });
  vtkIdType uploadsAfterRound0 = 0;
  for (int round = 0; round < 2; ++round)
  {
    if (round == 1)
    {
      uploadsAfterRound0 = mapper->GetBVHUploads();
    }
    for (vtkRenderWindow* w : { first, static_cast<vtkRenderWindow*>(second) })
    {
      w->Render();
      const ImageDiff d = compareImages(grabRGBA(w), reference);
      std::printf("[lifecycle] round %d, window %s: vs stock max %d | %s | uploads %lld\n", round,
        w == first ? "1" : "2", d.maxAbs, mapper->GetSkippingStatus(),
        (long long)mapper->GetBVHUploads());
      EXPECT_EQ(d.maxAbs, 0);
      EXPECT_GT(d.covered, 0);
      EXPECT_TRUE(mapper->GetSkippingActive()) << mapper->GetSkippingStatus();
    }
  }
  // VTK's GPU mapper keeps one context's resources: switching windows makes
  // it call ReleaseGraphicsResources(previous window) (and re-upload the
  // volume), so the node texture is uploaded once per switch, never more.
  EXPECT_LE(mapper->GetBVHUploads(), 4);
  r2->RemoveAllViewProps();
  second->Finalize();
  std::printf("[lifecycle] uploads over 4 frames in 2 windows: %lld\n",
    (long long)mapper->GetBVHUploads());
  r1->RemoveAllViewProps();
}

} // namespace
