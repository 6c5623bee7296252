// SPDX-License-Identifier: BSD-3-Clause
// Stiff and extreme cases (issue 6): geometry, spacing, orientation, scalar
// ranges, special float values, degenerate extents and steep transfer
// functions. In each case the mapper with ESS forced on, with ESS off and the
// stock vtkOpenGLGPUVolumeRayCastMapper render the same image (max |diff|
// printed, 0 required), nothing crashes, and VTK reports no error. Bad
// inputs (BadInput.*, TestBadInput.cxx) must give a VTK error or warning and
// no crash; the lifecycle cases (Lifecycle.*, TestLifecycle.cxx) edit,
// release, share and toggle. All three files make one program,
// TestStiffCases; StiffCaseHelpers.h says what they share.
//
// The framebuffer is RGBA8: a NaN produced by a ray cannot show as NaN, it
// shows as a pixel that differs from the stock mapper's (or as black where
// the stock one is not), which the comparison catches.
#include "StiffCaseHelpers.h"
#include "TestVolumes.h"

#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkMatrix3x3.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkTransform.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace bvhv::test;
using namespace bvhv::stiff;

namespace
{
// ---------------------------------------------------------------- geometry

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

} // namespace
