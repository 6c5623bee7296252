// SPDX-License-Identifier: BSD-3-Clause
// bvhv_egl_bench --interactive RATES: what a camera drag gets. An
// interactor asks the window for its DesiredUpdateRate while the camera
// moves, and with AutoAdjustSampleDistances on (ParaView's representation
// turns it on then) VTK's GPU mapper picks a reduction factor per frame from
// the last frame's time: 1, 0.5, 0.2 or 0.1, the sample distance the smallest
// spacing over it. Both mappers go through that same VTK code; a faster
// frame keeps a finer sample distance at the same rate. Per window size,
// rate and volume: the stock mapper and ours (the defaults) over the same
// orbit, each frame's time and factor, and the image difference over the
// frames where both took the same factor (the same samples: 0 expected).
#include "EglBenchCommon.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <type_traits>

namespace bvhv::eglbench
{

namespace
{

/// The stock mapper with its reduction factor readable (a protected member).
class StockWithFactor : public vtkOpenGLGPUVolumeRayCastMapper
{
public:
  static StockWithFactor* New();
  vtkTypeMacro(StockWithFactor, vtkOpenGLGPUVolumeRayCastMapper);
  double Factor() const { return this->ReductionFactor; }
};
vtkStandardNewMacro(StockWithFactor);

/// Ours, the same way.
class OursWithFactor : public vtkBVHVolumeMapper
{
public:
  static OursWithFactor* New();
  vtkTypeMacro(OursWithFactor, vtkBVHVolumeMapper);
  double Factor() const { return this->ReductionFactor; }
};
vtkStandardNewMacro(OursWithFactor);

/// An orbit's frame times and the factor each frame was drawn with.
struct Drag
{
  Run run;
  std::vector<double> factors;
  std::vector<double> regions; // ours: the region edge per frame (0: skipping off)
};

template <typename Mapper>
Drag drag(Bench& bench, Mapper* m, const Loaded& l, int views)
{
  Drag d;
  bench.afterFrame = [&]() {
    d.factors.push_back(m->Factor());
    if constexpr (std::is_base_of_v<vtkBVHVolumeMapper, Mapper>)
    {
      // The region size each frame drew with (the cost model's choice for
      // the step of the factor before, taken when its worker is done).
      d.regions.push_back(m->GetSkippingActive() ? m->GetEffectiveRegionSize()[0] : 0);
    }
  };
  d.run = bench.run(m, l.image, l.prop, views, true);
  bench.afterFrame = nullptr;
  m->ReleaseGraphicsResources(bench.window);
  return d;
}

/// "1: 6, 0.5: 2": how many frames took each factor, the largest first.
std::string factorText(const std::vector<double>& f)
{
  std::map<double, int, std::greater<double>> n;
  for (double x : f)
  {
    ++n[x];
  }
  std::string s;
  char buf[48];
  for (const auto& [factor, count] : n)
  {
    std::snprintf(buf, sizeof(buf), "%s%g: %d", s.empty() ? "" : ", ", factor, count);
    s += buf;
  }
  return s;
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void printRow(const Loaded& l, int size, double rate, const char* who, const Drag& d,
  const std::string& diff)
{
  const std::string regions = d.regions.empty() ? std::string() : factorText(d.regions);
  double spacing[3];
  l.image->GetSpacing(spacing);
  const double minSpacing = std::min({ spacing[0], spacing[1], spacing[2] });
  const double f = median(d.factors);
  std::printf("| %s | %d | %g | %s | %.2f | %.2f | %.2f | %s | %.3g | %.1f | %s | %s |\n",
    l.name.c_str(), size, rate, who, d.run.median, d.run.min,
    *std::max_element(d.run.times.begin(), d.run.times.end()), factorText(d.factors).c_str(),
    f > 0.0 ? minSpacing / f : 0.0, f > 0.0 ? 1.0 / f : 0.0, diff.c_str(), regions.c_str());
}

} // namespace

void runInteractive(const Options& o, vtkGenericOpenGLRenderWindow* window,
  vtkRenderer* renderer, const std::vector<Loaded>& volumes)
{
  for (int size : o.sizes)
  {
    window->SetSize(size, size);
    Bench bench{ window, renderer, size };
    bench.warmup = 4;
    bench.blend = o.blend;
    std::printf("\n### interactive: window %d^2, %d views, %s blend, AutoAdjustSampleDistances on, the "
                "window's DesiredUpdateRate as given (ms up to glFinish; VTK's reduction factor "
                "per frame; sample distance = smallest spacing / the median factor; max diff "
                "over the frames where both mappers took the same factor)\n\n",
      size, o.views, blendName(o.blend));
    std::printf("| volume | size | frames/s asked | mapper | median ms | min | max | factors "
                "(frames) | sample distance | voxels per sample | max diff (same factor) | region edge "
                "(frames) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::fflush(stdout);
    for (double rate : o.interactiveRates)
    {
      bench.desiredRate = rate;
      for (const auto& l : volumes)
      {
        vtkNew<StockWithFactor> stock;
        const Drag s = drag(bench, stock.Get(), l, o.views);
        printRow(l, size, rate, "stock", s, "");
        std::fflush(stdout);
        vtkNew<OursWithFactor> ours;
        const Drag b = drag(bench, ours.Get(), l, o.views);
        // frames[0] is the first frame (factor 1 for both: nothing timed yet).
        std::vector<Image> a, c;
        for (std::size_t i = 0; i < b.factors.size() && i < s.factors.size(); ++i)
        {
          if (b.factors[i] == s.factors[i])
          {
            a.push_back(b.run.frames[i + 1]);
            c.push_back(s.run.frames[i + 1]);
          }
        }
        std::string diff = "no frame";
        if (!a.empty())
        {
          const Diff d = diffImages(a, c);
          diff = std::to_string(d.max) + " (" + std::to_string(a.size()) + " frames)";
        }
        printRow(l, size, rate, ours->GetSkippingActive() ? "ours, skipping" : "ours, skipping off",
          b, diff);
        std::fflush(stdout);
      }
    }
    bench.desiredRate = 0.0;
  }
}

} // namespace bvhv::eglbench
