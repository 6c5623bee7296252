// SPDX-License-Identifier: BSD-3-Clause
// bvhv_egl_bench's measurement: one mapper over the orbit, each frame timed
// up to glFinish() and read back; the mapper's diagnostic counts; image
// differences and PNG dumps.
#include "EglBenchCommon.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkCamera.h>
#include <vtkContourValues.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPNGWriter.h>
#include <vtkRectilinearGrid.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <map>

namespace bvhv::eglbench
{

int parseBlend(const std::string& name)
{
  static const std::map<std::string, int> modes = {
    { "composite", vtkVolumeMapper::COMPOSITE_BLEND },
    { "mip", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND },
    { "minip", vtkVolumeMapper::MINIMUM_INTENSITY_BLEND },
    { "average", vtkVolumeMapper::AVERAGE_INTENSITY_BLEND },
    { "iso", vtkVolumeMapper::ISOSURFACE_BLEND },
  };
  const auto it = modes.find(name);
  return it == modes.end() ? -1 : it->second;
}

const char* blendName(int blend)
{
  switch (blend)
  {
    case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
      return "mip";
    case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
      return "minip";
    case vtkVolumeMapper::AVERAGE_INTENSITY_BLEND:
      return "average";
    case vtkVolumeMapper::ISOSURFACE_BLEND:
      return "iso";
    default:
      return "composite";
  }
}

double isoValue(vtkVolumeProperty* prop)
{
  vtkPiecewiseFunction* f = prop->GetScalarOpacity();
  double best = -1.0, at = 0.0, node[4];
  for (int i = 0; i < f->GetSize(); ++i)
  {
    f->GetNodeValue(i, node);
    if (node[1] > best)
    {
      best = node[1];
      at = node[0];
    }
  }
  return at;
}

namespace
{
/// The diagnostic count (a 24-bit integer in RGB) of the pixel at byte `i`.
long long countAt(const Image& px, std::size_t i)
{
  return px[i] + 256LL * px[i + 1] + 65536LL * px[i + 2];
}
} // namespace

EmptyRays emptyRays(const Image& nodes, const Image& intervals, int size)
{
  long long drawn = 0, empty = 0, visits = 0, emptyVisits = 0, tileVisits = 0;
  for (int ty = 0; ty < size; ty += 4)
  {
    for (int tx = 0; tx < size; tx += 8)
    {
      long long tileSum = 0;
      bool anyInterval = false;
      for (int y = ty; y < std::min(ty + 4, size); ++y)
      {
        for (int x = tx; x < std::min(tx + 8, size); ++x)
        {
          const std::size_t i = 4 * (std::size_t(y) * size + x);
          if (!nodes[i + 3])
          {
            continue;
          }
          const long long n = countAt(nodes, i);
          ++drawn;
          visits += n;
          tileSum += n;
          if (intervals[i + 3] && countAt(intervals, i) > 0)
          {
            anyInterval = true;
          }
          else
          {
            ++empty;
            emptyVisits += n;
          }
        }
      }
      if (!anyInterval)
      {
        tileVisits += tileSum;
      }
    }
  }
  EmptyRays e;
  if (drawn > 0 && visits > 0)
  {
    e.pixels = double(empty) / drawn;
    e.visits = double(emptyVisits) / visits;
    e.tileVisits = double(tileVisits) / visits;
  }
  return e;
}

Image Bench::pixels()
{
  vtkNew<vtkUnsignedCharArray> a;
  window->GetRGBACharPixelData(0, 0, size - 1, size - 1, 0, a);
  const unsigned char* p = a->GetPointer(0);
  return Image(p, p + std::size_t(size) * size * 4);
}

double Bench::renderTimed()
{
  const auto t = Clock::now();
  window->Render();
  lastSubmit = std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  glFinish();
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

void Bench::settle(vtkBVHVolumeMapper* m)
{
  window->Render();
  window->Render();
  m->WaitForRegionChoice();
  window->Render();
}

Run Bench::run(vtkVolumeMapper* mapper, vtkDataSet* data, vtkVolumeProperty* prop, int views,
  bool keepFrames)
{
  Run r;
  renderer->RemoveAllViewProps();
  mapper->SetInputData(data);
  mapper->SetBlendMode(blend);
  const bool iso = blend == vtkVolumeMapper::ISOSURFACE_BLEND;
  if (iso)
  {
    prop->GetIsoSurfaceValues()->SetNumberOfContours(1);
    prop->GetIsoSurfaceValues()->SetValue(0, isoValue(prop));
  }
  if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper))
  {
    gpu->SetAutoAdjustSampleDistances(desiredRate > 0.0 ? 1 : 0);
    double spacing[3] = { 1.0, 1.0, 1.0 };
    if (auto* image = vtkImageData::SafeDownCast(data))
    {
      image->GetSpacing(spacing);
    }
    else if (auto* grid = vtkRectilinearGrid::SafeDownCast(data))
    {
      int dims[3];
      grid->GetDimensions(dims);
      const double* b = grid->GetBounds();
      for (int a = 0; a < 3; ++a)
      {
        spacing[a] = dims[a] > 1 ? (b[2 * a + 1] - b[2 * a]) / (dims[a] - 1) : 1.0;
      }
    }
    gpu->SetSampleDistance(sampleDistance * std::min({ spacing[0], spacing[1], spacing[2] }));
  }
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  renderer->AddVolume(vol);
  vtkNew<vtkCamera> cam;
  renderer->SetActiveCamera(cam);
  renderer->ResetCamera();
  cam->Elevation(20);
  cam->OrthogonalizeViewUp();
  renderer->ResetCameraClippingRange();
  const double stillRate = window->GetDesiredUpdateRate();
  if (desiredRate > 0.0)
  {
    window->SetDesiredUpdateRate(desiredRate); // the renderer's allocated time: 1 / rate
  }
  r.first = renderTimed();
  r.frames.push_back(pixels());
  for (int w = 0; w < warmup; ++w)
  {
    renderTimed();
  }
  std::vector<double> times, submits;
  for (int v = 0; v < views; ++v)
  {
    cam->Azimuth(360.0 / views);
    renderer->ResetCameraClippingRange();
    times.push_back(renderTimed());
    submits.push_back(lastSubmit);
    if (afterFrame)
    {
      afterFrame();
    }
    if (keepFrames)
    {
      r.frames.push_back(pixels());
    }
  }
  window->SetDesiredUpdateRate(stillRate);
  if (beforeRemove)
  {
    beforeRemove();
  }
  renderer->RemoveAllViewProps();
  if (iso)
  {
    prop->GetIsoSurfaceValues()->SetNumberOfContours(0);
  }
  if (times.empty())
  {
    times.push_back(r.first);
  }
  r.times = times;
  std::vector<double> sorted = times;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  r.median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  r.min = sorted.front();
  if (!submits.empty())
  {
    std::sort(submits.begin(), submits.end());
    const std::size_t m = submits.size();
    r.submitMedian = m % 2 ? submits[m / 2] : 0.5 * (submits[m / 2 - 1] + submits[m / 2]);
  }
  return r;
}

long long Bench::count(
  vtkBVHVolumeMapper* m, vtkDataSet* image, vtkVolumeProperty* prop, int mode)
{
  m->SetDiagnosticMode(mode);
  m->SetDiagnosticCounts(true);
  Run r = run(m, image, prop, 0, false);
  m->SetDiagnosticMode(vtkBVHVolumeMapper::DIAGNOSTIC_OFF);
  m->SetDiagnosticCounts(false);
  long long total = 0;
  lastCounts = r.frames.front();
  const Image& px = lastCounts;
  auto at = [&](std::size_t i) { return countAt(px, i); };
  for (std::size_t i = 0; i < px.size(); i += 4)
  {
    if (px[i + 3])
    {
      total += at(i);
    }
  }
  long long tileMax = 0;
  for (int ty = 0; ty < size; ty += 4)
  {
    for (int tx = 0; tx < size; tx += 8)
    {
      long long most = 0, lanes = 0;
      for (int y = ty; y < std::min(ty + 4, size); ++y)
      {
        for (int x = tx; x < std::min(tx + 8, size); ++x)
        {
          const std::size_t i = 4 * (std::size_t(y) * size + x);
          if (px[i + 3])
          {
            ++lanes;
            most = std::max(most, at(i));
          }
        }
      }
      tileMax += lanes * most;
    }
  }
  lastTileRatio = total > 0 ? double(tileMax) / total : 0.0;
  return total;
}

Diff diffImages(const std::vector<Image>& a, const std::vector<Image>& b)
{
  Diff d;
  if (a.size() != b.size())
  {
    d.max = 256;
    return d;
  }
  for (std::size_t f = 0; f < a.size(); ++f)
  {
    if (a[f].size() != b[f].size())
    {
      d.max = 256;
      return d;
    }
    for (std::size_t i = 0; i < a[f].size(); i += 4)
    {
      int m = 0;
      for (int c = 0; c < 4; ++c)
      {
        m = std::max(m, std::abs(int(a[f][i + c]) - int(b[f][i + c])));
      }
      d.max = std::max(d.max, m);
      d.over0 += m > 0;
      d.over2 += m > 2;
      d.covered += b[f][i + 3] > 0;
    }
  }
  return d;
}

void writePng(const std::string& path, const Image& px, int size)
{
  vtkNew<vtkImageData> img;
  img->SetDimensions(size, size, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
  std::memcpy(img->GetScalarPointer(), px.data(), px.size());
  vtkNew<vtkPNGWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(img);
  w->Write();
}

std::string fileLabel(std::string s)
{
  for (char& c : s)
  {
    if (!std::isalnum(static_cast<unsigned char>(c)))
    {
      c = '_';
    }
  }
  return s;
}

} // namespace bvhv::eglbench
