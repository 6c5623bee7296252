// SPDX-License-Identifier: BSD-3-Clause
/// @file StiffCaseHelpers.h
/// @brief What the TestStiffCases program's files share: the captured VTK
/// output, the synthetic blob volumes and their transfer function, the case a
/// test sets up, the camera, one render with one mapper, and the stock / ESS
/// off / ESS on / plain boxes comparison of a case.
///
/// One program, TestStiffCases (issue 6): TestStiffCases.cxx (Stiff.*, the
/// stiff and extreme cases), TestBadInput.cxx (BadInput.*), TestLifecycle.cxx
/// (Lifecycle.*); StiffCaseHelpers.cxx: the functions declared here.
#pragma once

#include "RenderHelpers.h"

#include <vtkOutputWindow.h>
#include <vtkPointData.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace bvhv::stiff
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

/// The process's one CaptureOutput, made VTK's output window on first use.
CaptureOutput* capture();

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
void bumpsTF(vtkVolumeProperty* property, double lo, double hi);

/// What one case sets up before the four renders.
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
  bool parallel = false, vtkVolume* transformed = nullptr);

struct Rendered
{
  std::vector<unsigned char> pixels;
  bool skipping = false;
  std::string status;
  long long active = 0, regions = 0;
};

Rendered renderWith(vtkGPUVolumeRayCastMapper* mapper, const Case& s, vtkRenderWindow* window);

/// Renders stock, ESS off, ESS on (tight boxes, the default), plain boxes;
/// prints and checks.
void checkCase(const std::string& name, const Case& s);

/// The blob volume, n^3 unsigned char, with bumpsTF over 0..200.
Case syntheticSetup(int n = 48);

} // namespace bvhv::stiff
