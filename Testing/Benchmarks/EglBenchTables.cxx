// SPDX-License-Identifier: BSD-3-Clause
// bvhv_egl_bench's default run: per window size a Markdown table, per volume
// the stock vtkOpenGLGPUVolumeRayCastMapper, then vtkBVHVolumeMapper with
// skipping off, on with exact sample positions and on with fast positions
// (with the first volume all opaque as a last case, unless --no-dense).
#include "EglBenchCommon.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkVolumeProperty.h>

#include <cstdio>
#include <string>
#include <utility>

namespace bvhv::eglbench
{

namespace
{

/// The vtkBVHVolumeMapper rows of a case, after its stock row.
struct Variant
{
  const char* name;
  bool ess;
  int requery; // 0 here: the fast-positions variant (ExactSamplePositions off)
};

const Variant kVariants[] = { { "BVH, ESS off", false, -1 },
  { "BVH, ESS on (exact positions)", true, -1 },
  { "BVH, ESS on, fast positions", true, 0 } };

void printHeader(int size, int views, double sampleDistance, int blend)
{
  std::printf("\n### window %d^2, %d views, sample distance %g x min spacing, %s blend, times in ms "
              "(first frame; median and min over the orbit, each frame up to glFinish)\n\n",
    size, views, sampleDistance, blendName(blend));
  const char* header[] = { "volume", "size", "renderer", "first", "median", "min", "speedup",
    "maxdiff", "px diff >0 / >2 / covered", "skipping", "region", "active", "clusters", "nodes", "samples", "stock samples",
    "useful", "T_act+clu+bvh+up ms", "ESS host+GPU KiB" };
  std::printf("|");
  for (const char* h : header)
  {
    std::printf(" %s |", h);
  }
  std::printf("\n|");
  for (std::size_t i = 0; i < sizeof(header) / sizeof(header[0]); ++i)
  {
    std::printf("---|");
  }
  std::printf("\n");
  std::fflush(stdout);
}

/// The stock row of a case; the first one also checks the readback.
Run stockRow(Bench& bench, const Options& o, const Loaded& l, vtkVolumeProperty* prop,
  const std::string& label, bool& checkedReadback)
{
  const int size = bench.size;
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  Run ref = bench.run(stock, l.image, prop, o.views, true);
  stock->ReleaseGraphicsResources(bench.window);
  std::printf("| %s | %d | stock GPU | %.1f | %.2f | %.2f | 1.00 | 0 | | | | | | | | | | | |\n",
    label.c_str(), size, ref.first, ref.median, ref.min);
  std::fflush(stdout);
  if (!o.dumpDir.empty())
  {
    writePng(o.dumpDir + "/" + fileLabel(label) + "_" + std::to_string(size) + "_stock.png",
      ref.frames.front(), size);
  }
  if (!checkedReadback)
  {
    // GetRGBACharPixelData reads VTK's own framebuffer; check it holds
    // the image (something drawn) once.
    long covered = 0;
    for (std::size_t i = 3; i < ref.frames.front().size(); i += 4)
    {
      covered += ref.frames.front()[i] ? 1 : 0;
    }
    std::printf("(readback check: %ld of %d pixels with alpha > 0 in the stock first view)\n",
      covered, size * size);
    checkedReadback = true;
  }
  return ref;
}

/// One vtkBVHVolumeMapper row of a case; returns its speedup over `ref`.
double bvhRow(Bench& bench, const Options& o, const Loaded& l, vtkVolumeProperty* prop,
  const std::string& label, const Variant& v, const Run& ref)
{
  const int size = bench.size;
  vtkNew<vtkBVHVolumeMapper> m;
  m->SetEmptySpaceSkipping(v.ess);
  m->SetExactSamplePositions(v.requery != 0);
  m->SetIntervalsPerQuery(o.intervals);
  Run r = bench.run(m, l.image, prop, o.views, true);
  const Diff diff = diffImages(r.frames, ref.frames);
  if (!o.dumpDir.empty() && v.ess && v.requery < 0)
  {
    writePng(o.dumpDir + "/" + fileLabel(label) + "_" + std::to_string(size) + "_bvh.png",
      r.frames.front(), size);
  }
  const double speed = ref.median / r.median;
  std::string state;
  if (!v.ess)
  {
    state = "off";
  }
  else if (m->GetSkippingActive())
  {
    state = "on";
  }
  else
  {
    state = std::string("not active: ") + m->GetSkippingStatus();
  }
  std::string samples, stockSamples, useful;
  if (o.counts && v.ess && m->GetSkippingActive() && v.requery < 0)
  {
    samples = std::to_string(bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES));
    useful = std::to_string(
      bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_USEFUL_SAMPLES));
    // Verification on this GPU: positive-opacity samples skipping would drop.
    useful += " (missed " +
      std::to_string(bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_MISSED_SAMPLES)) +
      ")";
    m->SetEmptySpaceSkipping(false);
    stockSamples =
      std::to_string(bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES));
    m->SetEmptySpaceSkipping(true);
  }
  const int* rs = m->GetEffectiveRegionSize();
  char region[64] = "";
  char active[64] = "";
  char clusters[32] = "";
  char nodes[32] = "";
  char passes[96] = "";
  if (v.ess && m->GetNumberOfRegions() > 0)
  {
    std::snprintf(region, sizeof(region), "%d", rs[0]);
    std::snprintf(active, sizeof(active), "%lld/%lld (%.1f%%)",
      (long long)m->GetNumberOfActiveRegions(), (long long)m->GetNumberOfRegions(),
      100.0 * m->GetNumberOfActiveRegions() / double(m->GetNumberOfRegions()));
    std::snprintf(clusters, sizeof(clusters), "%lld", (long long)m->GetNumberOfClusters());
    std::snprintf(nodes, sizeof(nodes), "%lld", (long long)m->GetNumberOfBVHNodes());
    std::snprintf(passes, sizeof(passes), "%.2f+%.2f+%.2f+%.2f (grid %.1f)",
      m->GetLastActivityTime(), m->GetLastClusteringTime(), m->GetLastBVHBuildTime(),
      m->GetLastUploadTime(), m->GetLastRegionGridTime());
  }
  std::printf("| %s | %d | %s | %.1f | %.2f | %.2f | %.2f | %d | %lld / %lld / %lld | %s | %s | "
              "%s | %s | %s | %s | %s | %s | %s | %.0f |\n",
    label.c_str(), size, v.name, r.first, r.median, r.min, speed, diff.max, diff.over0,
    diff.over2, diff.covered, state.c_str(), region,
    active, clusters, nodes, samples.c_str(), stockSamples.c_str(), useful.c_str(), passes,
    (m->GetHostMemoryBytes() + m->GetGPUMemoryBytes()) / 1024.0);
  std::fflush(stdout);
  m->ReleaseGraphicsResources(bench.window);
  return speed;
}

} // namespace

void runTables(const Options& o, vtkGenericOpenGLRenderWindow* window, vtkRenderer* renderer,
  const std::vector<Loaded>& volumes, std::vector<double>& speedAuto,
  std::vector<double>& speedZero)
{
  bool checkedReadback = false;
  for (int size : (o.csvOnly ? std::vector<int>() : o.sizes))
  {
    window->SetSize(size, size);
    Bench bench{ window, renderer, size };
    bench.sampleDistance = o.sampleDistance;
    bench.blend = o.blend;
    printHeader(size, o.views, o.sampleDistance, o.blend);

    std::vector<std::pair<const Loaded*, bool>> cases;
    for (const auto& l : volumes)
    {
      cases.emplace_back(&l, false);
    }
    if (o.dense)
    {
      cases.emplace_back(&volumes.front(), true);
    }
    for (const auto& c : cases)
    {
      const Loaded& l = *c.first;
      const bool opaque = c.second;
      vtkVolumeProperty* prop = opaque ? l.opaque.Get() : l.prop.Get();
      const std::string label = l.name + (opaque ? " (all opaque)" : "");
      const Run ref = stockRow(bench, o, l, prop, label, checkedReadback);
      for (const Variant& v : kVariants)
      {
        if (opaque && v.requery == 0)
        {
          continue; // skipping turns itself off: same shader as requery auto
        }
        const double speed = bvhRow(bench, o, l, prop, label, v, ref);
        if (!opaque && v.ess)
        {
          (v.requery < 0 ? speedAuto : speedZero).push_back(speed);
        }
      }
    }
  }
}

} // namespace bvhv::eglbench
