// SPDX-License-Identifier: BSD-3-Clause
/// @file RenderHelpers.h
/// @brief Scenes, random transfer functions and image comparison for the mapper tests.
#pragma once

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkContourValues.h>
#include <vtkDataArray.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace bvhv::test
{

/// One shared offscreen window per process (Xvfb: see README).
inline vtkRenderWindow* sharedWindow(int size)
{
  static vtkSmartPointer<vtkRenderWindow> window;
  static vtkSmartPointer<vtkRenderer> renderer;
  if (!window)
  {
    window = vtkSmartPointer<vtkRenderWindow>::New();
    renderer = vtkSmartPointer<vtkRenderer>::New();
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(0);
    window->AddRenderer(renderer);
  }
  window->SetSize(size, size);
  return window;
}

inline vtkRenderer* sharedRenderer(vtkRenderWindow* window)
{
  return window->GetRenderers()->GetFirstRenderer();
}

/// A random transfer function over [lo, hi] with zero gaps: 1-3 bumps of
/// positive opacity separated (and surrounded) by zero, each centred on the
/// value of a random voxel above the data minimum (so the scene shows
/// something), 2-20% of the range wide.
inline void randomTransfer(vtkVolumeProperty* property, vtkDataArray* scalars, std::mt19937& rng)
{
  double range[2];
  scalars->GetRange(range, 0);
  const double lo = range[0];
  const double hi = range[1];
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<vtkIdType> pick(0, scalars->GetNumberOfTuples() - 1);
  vtkNew<vtkPiecewiseFunction> opacity;
  vtkNew<vtkColorTransferFunction> color;
  const int bumps = 1 + static_cast<int>(u(rng) * 3.0) % 3;
  std::vector<std::pair<double, double>> spans;
  for (int b = 0; b < bumps; ++b)
  {
    double centre = lo;
    for (int tries = 0; tries < 1000 && centre <= lo + 0.02 * (hi - lo); ++tries)
    {
      centre = scalars->GetComponent(pick(rng), 0);
    }
    const double half = (0.01 + 0.09 * u(rng)) * (hi - lo);
    spans.emplace_back(std::max(lo + 1e-3 * (hi - lo), centre - half), std::min(hi, centre + half));
  }
  std::sort(spans.begin(), spans.end());
  opacity->AddPoint(lo, 0.0);
  double last = lo;
  for (const auto& span : spans)
  {
    const double a = std::max(span.first, last + 1e-6 * (hi - lo));
    const double e = span.second;
    if (e <= a)
    {
      continue;
    }
    opacity->AddPoint(a, 0.0);
    opacity->AddPoint(0.5 * (a + e), 0.05 + 0.6 * u(rng));
    opacity->AddPoint(e, 0.0);
    last = e;
  }
  if (last < hi)
  {
    opacity->AddPoint(hi, 0.0);
  }
  for (int i = 0; i < 4; ++i)
  {
    color->AddRGBPoint(lo + i * (hi - lo) / 3.0, u(rng), u(rng), u(rng));
  }
  property->SetScalarOpacity(opacity);
  property->SetColor(color);
}

/// Per-pixel comparison of two RGBA images.
struct ImageDiff
{
  int maxAbs = 0;
  double meanAbs = 0.0;
  long differing = 0;
  long covered = 0; ///< pixels with alpha > 0 in the first image
};

inline ImageDiff compareImages(
  const std::vector<unsigned char>& a, const std::vector<unsigned char>& b)
{
  ImageDiff d;
  if (a.size() != b.size() || a.empty())
  {
    d.maxAbs = 256;
    return d;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); i += 4)
  {
    int pixelMax = 0;
    for (int c = 0; c < 4; ++c)
    {
      const int diff = std::abs(int(a[i + c]) - int(b[i + c]));
      pixelMax = std::max(pixelMax, diff);
      sum += diff;
    }
    d.maxAbs = std::max(d.maxAbs, pixelMax);
    d.differing += pixelMax > 0 ? 1 : 0;
    d.covered += a[i + 3] > 0 ? 1 : 0;
  }
  d.meanAbs = sum / double(a.size());
  return d;
}

/// The window's RGBA pixels after a render.
inline std::vector<unsigned char> grabRGBA(vtkRenderWindow* window)
{
  vtkNew<vtkUnsignedCharArray> pixels;
  const int* size = window->GetSize();
  window->GetRGBACharPixelData(0, 0, size[0] - 1, size[1] - 1, 0, pixels);
  const auto* p = pixels->GetPointer(0);
  return std::vector<unsigned char>(p, p + size_t(size[0]) * size[1] * 4);
}

} // namespace bvhv::test
