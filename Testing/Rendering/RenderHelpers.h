// SPDX-License-Identifier: BSD-3-Clause
/// @file RenderHelpers.h
/// @brief Scenes, random transfer functions and image comparison for the mapper tests.
#pragma once

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkContourValues.h>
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
/// positive opacity separated (and surrounded) by zero.
inline void randomTransfer(vtkVolumeProperty* property, double lo, double hi, std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  vtkNew<vtkPiecewiseFunction> opacity;
  vtkNew<vtkColorTransferFunction> color;
  const int bumps = 1 + static_cast<int>(u(rng) * 3.0) % 3;
  std::vector<double> cuts;
  for (int i = 0; i < 2 * bumps; ++i)
  {
    cuts.push_back(0.15 + 0.85 * u(rng));
  }
  std::sort(cuts.begin(), cuts.end());
  opacity->AddPoint(lo, 0.0);
  for (int b = 0; b < bumps; ++b)
  {
    const double a = lo + cuts[2 * b] * (hi - lo);
    const double e = lo + cuts[2 * b + 1] * (hi - lo);
    const double peak = 0.05 + 0.6 * u(rng);
    opacity->AddPoint(a, 0.0);
    opacity->AddPoint(0.5 * (a + e), peak);
    opacity->AddPoint(e, 0.0);
  }
  opacity->AddPoint(hi, 0.0);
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
