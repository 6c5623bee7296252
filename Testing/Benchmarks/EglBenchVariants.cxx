// SPDX-License-Identifier: BSD-3-Clause
// --variants LIST: stock, then each mapper variant of LIST, one volume and
// window at a time, orbit medians side by side (for design decisions, issue 7).
// A variant is settings joined by '+'; the names are in EglBenchVariantSpec.cxx.
// With counts, the stock row carries the stock loop's samples and the
// useful ones (positive opacity) of the first view: Testing/Benchmarks/floor.py
// turns a table into each variant's distance from its sample floor.
#include "EglBenchCommon.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderer.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <sstream>

namespace bvhv::eglbench
{

double geomean(const std::vector<double>& v)
{
  double s = 0.0;
  for (double x : v)
  {
    s += std::log(x);
  }
  return v.empty() ? 0.0 : std::exp(s / v.size());
}

namespace
{

/// A probe's environment variable for the next variant: `value`, or unset when negative.
void setProbe(const char* name, int value)
{
  if (value >= 0)
  {
    setenv(name, std::to_string(value).c_str(), 1);
  }
  else
  {
    unsetenv(name);
  }
}

/// The stock mapper's orbit and its row. With counts, the row carries the
/// stock loop's samples (our mapper with ESS off runs the stock shader) and
/// those that read a positive opacity, first view: what floor.py figures
/// each variant's floor from.
Run stockRow(Bench& bench, const Loaded& l, int views, bool counts)
{
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  Run ref = bench.run(stock, l.image, l.prop, views, true);
  stock->ReleaseGraphicsResources(bench.window);
  std::string samples, useful;
  double stockTiles = 0.0;
  if (counts)
  {
    vtkNew<vtkBVHVolumeMapper> off;
    off->SetEmptySpaceSkipping(false);
    const long long n = bench.count(off, l.image, l.prop, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES);
    samples = std::to_string(n);
    stockTiles = bench.lastTileRatio;
    useful = std::to_string(
      bench.count(off, l.image, l.prop, vtkBVHVolumeMapper::DIAGNOSTIC_USEFUL_SAMPLES));
    off->ReleaseGraphicsResources(bench.window);
  }
  std::printf("| %s | %d | stock | %.1f | %.2f | %.2f | 1.00 | 0 | | | | | %s | | | | | %s |\n",
    l.name.c_str(), bench.size, ref.first, ref.median, ref.min, samples.c_str(), useful.c_str());
  std::printf("(stock: Render() returned after %.2f ms (median), before glFinish)\n",
    ref.submitMedian);
  if (stockTiles > 0.0)
  {
    std::printf("(stock: 8x4 tiles at their longest ray take %.3f x the samples)\n", stockTiles);
  }
  return ref;
}

/// Frames of the window with nothing in the renderer (clear, VTK's
/// framebuffer blits, glFinish): the part of an empty-TF frame that no
/// volume mapper adds.
Run windowAlone(Bench& bench, int views)
{
  bench.renderer->RemoveAllViewProps();
  Run r;
  r.first = bench.renderTimed();
  std::vector<double> t;
  for (int v = 0; v < std::max(views, 1); ++v)
  {
    t.push_back(bench.renderTimed());
  }
  std::sort(t.begin(), t.end());
  const std::size_t n = t.size();
  r.median = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  r.min = t.front();
  return r;
}

/// The variant's settings on a fresh mapper, and its probes' environment.
void configure(vtkBVHVolumeMapper* m, const VariantSpec& v)
{
  setProbe("BVHV_JUMP_MODE", v.jump);
  setProbe("BVHV_VIEW_ORDER", v.viewOrder ? 1 : -1);
  setProbe("BVHV_WALK_LEAN", v.lean);
  setProbe("BVHV_NODE_LAYOUT", v.layout);
  setProbe("BVHV_SLAB_FMA", v.fma);
  setProbe("BVHV_FS_EXIT", v.fsExit);
  setProbe("BVHV_NEXT_IN_LOOP", v.nextInLoop);
  setProbe("BVHV_QUERY_END", v.queryEnd);
  setProbe("BVHV_COVERAGE", v.coverage);
  if (v.collapse >= 0.0)
  {
    setenv("BVHV_COLLAPSE", std::to_string(v.collapse).c_str(), 1);
  }
  else
  {
    unsetenv("BVHV_COLLAPSE");
  }
  m->SetEmptySpaceSkipping(v.ess);
  m->SetRegionSize(v.region);
  m->SetIntervalsPerQuery(v.k);
  m->SetIntervalMergeGap(v.gap);
  m->SetMaxEmptyFraction(v.emptyFraction);
  m->SetClusteringMethod(v.sat ? vtkBVHVolumeMapper::SAT_CUBES : vtkBVHVolumeMapper::GREEDY_BOXES);
  m->SetTightBoxes(v.tight);
  m->SetRegionSizeByCost(v.costModel);
  if (v.foreground)
  {
    m->CostModelInBackgroundOff();
  }
  if (v.editInterval >= 0.0)
  {
    m->SetCostModelEditInterval(v.editInterval);
  }
  if (v.nodeWeight >= 0.0)
  {
    m->SetCostModelNodeWeight(v.nodeWeight);
  }
  m->SetExactSamplePositions(v.exact);
  m->SetInLoopRequery(v.requery);
  m->SetDiagnosticMode(v.walk ? vtkBVHVolumeMapper::DIAGNOSTIC_WALK_ONLY : 0);
  m->SetThreading(v.vtkSmp ? vtkBVHVolumeMapper::THREADING_VTK_SMP : vtkBVHVolumeMapper::THREADING_AUTO);
}

/// The lines under a variant's row: what the mapper chose on this GL and host.
void printNotes(vtkBVHVolumeMapper* m, const VariantSpec& v)
{
  if (v.layout > 0 && m->GetSkippingActive() && m->GetNodeLayoutActive() != v.layout)
  {
    std::printf("(%s: node layout %d asked, %d used)\n", v.name.c_str(), v.layout,
      m->GetNodeLayoutActive());
  }
  if (v.name == "base" && m->GetSkippingActive())
  {
    // What the defaults chose on this GL (binade-run jumps need
    // GL_ARB_shader_bit_encoding; one-texel nodes need 16-bit bounds).
    std::printf("(base: jump coding %d, node layout %d; region grid %.1f ms, %lld built; "
                "CPU passes on %s)\n",
      m->GetJumpCodingActive(), m->GetNodeLayoutActive(), m->GetLastRegionGridTime(),
      static_cast<long long>(m->GetRegionGridBuilds()), m->GetThreadingDescription());
  }
  if (v.vtkSmp && m->GetSkippingActive())
  {
    std::printf("(%s: region grid %.1f ms, %lld built; CPU passes on %s)\n", v.name.c_str(),
      m->GetLastRegionGridTime(), static_cast<long long>(m->GetRegionGridBuilds()),
      m->GetThreadingDescription());
  }
  if (m->GetLastRegionChoiceTime() > 0.0 && m->GetSkippingActive())
  {
    std::printf("(%s: the cost model chose %d^3 in %.1f ms; it estimated %.0f samples and "
                "%.0f node visits for the first view, %.0f samples with skipping off; the "
                "renderer's region grid %.1f ms, %lld built)\n",
      v.name.c_str(), m->GetEffectiveRegionSize()[0], m->GetLastRegionChoiceTime(),
      m->GetEstimatedSamples(), m->GetEstimatedNodeVisits(),
      m->GetEstimatedSamplesWithoutSkipping(), m->GetLastRegionGridTime(),
      static_cast<long long>(m->GetRegionGridBuilds()));
  }
}

/// The scalar opacity points of `prop` as they were, placed again moved up
/// by `fraction` of the volume's scalar range (place(0) puts them back).
class OpacityShift
{
public:
  OpacityShift(vtkVolumeProperty* prop, const Loaded& l)
    : Opacity(prop->GetScalarOpacity())
  {
    this->Points.resize(static_cast<std::size_t>(this->Opacity->GetSize()));
    for (int i = 0; i < this->Opacity->GetSize(); ++i)
    {
      this->Opacity->GetNodeValue(i, this->Points[static_cast<std::size_t>(i)].data());
    }
    double range[2];
    l.image->GetScalarRange(range);
    this->Span = range[1] - range[0];
  }
  void place(double fraction)
  {
    this->Opacity->RemoveAllPoints();
    for (const auto& p : this->Points)
    {
      this->Opacity->AddPoint(p[0] + fraction * this->Span, p[1], p[2], p[3]);
    }
  }

private:
  vtkPiecewiseFunction* Opacity;
  std::vector<std::array<double, 4>> Points;
  double Span = 0.0;
};

/// What the variant `drag` measured: consecutive TF edits, one frame each.
struct DragFrames
{
  bool ran = false;
  std::vector<double> frames; // ms, one per edit
  double settled = 0.0;       // ms, the frame after the drag (no change)
  long long choices = 0;      // the cost model's choices during the drag
  long long deferred = 0;     // frames that kept its size
  bool settleChose = false;   // the frame after the drag chose
};

/// A TF drag at the end of the orbit, in its pipeline, after a pause of
/// CostModelEditInterval: 8 edits in a row
/// (the opacity points up by 3% of the range and back, alternately: each
/// frame's opacity differs from the frame before's), one frame each, then
/// one frame with no change; the points are put back.
DragFrames dragFrames(Bench& bench, vtkBVHVolumeMapper* m, const Loaded& l, vtkVolumeProperty* prop)
{
  OpacityShift shift(prop, l);
  DragFrames d;
  d.ran = true;
  // A drag after a pause, as a user's: its first frame may choose.
  std::this_thread::sleep_for(std::chrono::duration<double>(m->GetCostModelEditInterval()));
  const long long deferred = m->GetRegionChoicesDeferred();
  // (GetRegionChoices counts a background choice when it starts.)
  const long long before = m->GetRegionChoices();
  for (int i = 0; i < 8; ++i)
  {
    shift.place(i % 2 == 0 ? 0.03 : 0.0);
    d.frames.push_back(bench.renderTimed());
  }
  const long long drag = m->GetRegionChoices();
  d.choices = drag - before;
  d.settled = bench.renderTimed();
  d.settleChose = m->GetRegionChoices() != drag;
  d.deferred = m->GetRegionChoicesDeferred() - deferred;
  shift.place(0.0);
  bench.settle(m); // back to the orbit's TF: the row's counts and statistics are its
  return d;
}

void printDrag(const DragFrames& d, const VariantSpec& v, double before)
{
  std::vector<double> t = d.frames;
  std::sort(t.begin(), t.end());
  const double median = 0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]);
  std::printf("(%s: TF drag, 8 edits in a row, same pipeline: frame median %.2f ms, max %.2f ms "
              "(the same view before the drag %.2f ms); the cost model chose (on the frame or in the "
              "background) on %lld of them and "
              "kept its size on %lld; the frame after the drag %.2f ms%s)\n",
    v.name.c_str(), median, t.back(), before, d.choices, d.deferred, d.settled,
    d.settleChose ? ", a choice" : "");
}

/// What the variant `edit` measured: one frame after a TF edit, and the
/// rebuild's parts.
struct EditFrame
{
  bool ran = false;
  double frame = 0.0; // ms, up to glFinish
  bool chose = false; // the cost model chose again on the edit's frame
  bool background = false; // it started a choice in the background
  double choice = 0.0, activity = 0.0, clustering = 0.0, bvh = 0.0, upload = 0.0; // ms
  long long passes = 0;
  int region = 0;
  double active = 0.0; // % of the regions
  double next = 0.0;   // background: ms of the frame after the worker is done
  int nextRegion = 0;  // the size that frame took
};

/// One TF edit on `m` at the end of its orbit, in the same pipeline (the
/// same vtkVolume, camera and window: what a user's edit costs; until
/// 2026-12-22 the frame was a fresh volume's first one, which re-uploads
/// the volume): every opacity point of `prop` up by 3% of the scalar range,
/// one frame timed, the rebuild's parts; the points are put back afterwards.
EditFrame editFrame(Bench& bench, vtkBVHVolumeMapper* m, const Loaded& l, vtkVolumeProperty* prop)
{
  OpacityShift shift(prop, l);
  const long long passes = m->GetClusteringPasses();
  const long long builds = m->GetBVHBuilds();
  const long long uploads = m->GetBVHUploads();
  const long long choices = m->GetRegionChoices();
  const long long background = m->GetRegionChoicesInBackground();
  // An edit after a pause, as a user's first one (the cost model keeps its
  // size for the frames of a drag, CostModelEditInterval; variant drag).
  std::this_thread::sleep_for(std::chrono::duration<double>(m->GetCostModelEditInterval()));
  shift.place(0.03);
  EditFrame e;
  e.ran = true;
  e.frame = bench.renderTimed();
  e.background = m->GetRegionChoicesInBackground() > background;
  e.chose = m->GetRegionChoices() > choices && !e.background;
  e.choice = e.chose ? m->GetLastRegionChoiceTime() : 0.0;
  // A pass that did not run keeps its last time: 0 then.
  e.passes = m->GetClusteringPasses() - passes;
  e.clustering = e.passes > 0 ? m->GetLastClusteringTime() : 0.0;
  e.bvh = m->GetBVHBuilds() > builds ? m->GetLastBVHBuildTime() : 0.0;
  e.upload = m->GetBVHUploads() > uploads ? m->GetLastUploadTime() : 0.0;
  e.activity = m->GetLastActivityTime();
  e.region = m->GetEffectiveRegionSize()[0];
  e.active = m->GetNumberOfRegions()
    ? 100.0 * m->GetNumberOfActiveRegions() / m->GetNumberOfRegions()
    : 0.0;
  if (e.background)
  {
    // The worker's size arrives with the next frame (a changed size
    // rebuilds the clusters there).
    m->WaitForRegionChoice();
    e.next = bench.renderTimed();
    e.choice = m->GetLastRegionChoiceTime();
    e.nextRegion = m->GetEffectiveRegionSize()[0];
  }
  shift.place(0.0);
  bench.settle(m); // back to the orbit's TF: the row's counts and statistics are its
  return e;
}

/// `before`: the orbit's last frame, the same camera as the edit's.
void printEdit(const EditFrame& e, const VariantSpec& v, double before)
{
  const char* choiceText = e.chose ? ", the cost model's choice "
    : e.background                   ? ", the cost model's choice in the background "
                                     : ", no new choice ";
  std::printf("(%s: TF edit (opacity +3%% of the range), same pipeline: frame %.1f ms (the same "
              "view before the edit %.2f ms); region size %d%s%.1f ms; activity %.1f ms, "
              "clustering %.1f ms (%lld passes), BVH %.1f ms, upload %.1f ms; %.1f%% active",
    v.name.c_str(), e.frame, before, e.region, choiceText, e.choice, e.activity, e.clustering,
    e.passes, e.bvh, e.upload, e.active);
  if (e.background)
  {
    std::printf("; the frame that takes its size (%d) %.1f ms", e.nextRegion, e.next);
  }
  std::printf(")\n");
}

/// The stock mapper on the all-transparent TF, and the window with no
/// volume (the reference rows of the `empty` variants).
Run emptyRows(Bench& bench, const Loaded& l, vtkVolumeProperty* emptyProp, int views)
{
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> s2;
  const Run refEmpty = bench.run(s2, l.image, emptyProp, views, true);
  s2->ReleaseGraphicsResources(bench.window);
  std::printf("| %s | %d | stock, empty TF | %.1f | %.2f | %.2f | 1.00 | 0 | | | | | | | | | | |\n",
    l.name.c_str(), bench.size, refEmpty.first, refEmpty.median, refEmpty.min);
  const Run none = windowAlone(bench, views);
  std::printf("| %s | %d | no volume (the window's own frame) | %.1f | %.2f | %.2f | | | | | | | | | | | | |\n",
    l.name.c_str(), bench.size, none.first, none.median, none.min);
  return refEmpty;
}

/// One variant's orbit against `base` (the stock orbit on the same TF), its
/// row and notes; the speedup.
double variantRow(Bench& bench, const Loaded& l, const VariantSpec& v, vtkVolumeProperty* prop,
  const Run& base, int views, bool counts)
{
  vtkNew<vtkBVHVolumeMapper> m;
  configure(m, v);
  EditFrame edit;
  DragFrames drag;
  if (v.edit || v.drag)
  {
    bench.beforeRemove = [&]() {
      if (m->GetSkippingActive() && v.edit)
      {
        edit = editFrame(bench, m, l, prop);
      }
      if (m->GetSkippingActive() && v.drag)
      {
        drag = dragFrames(bench, m, l, prop);
      }
    };
  }
  Run r = bench.run(m, l.image, prop, views, true);
  bench.beforeRemove = nullptr;
  const Diff diff = diffImages(r.frames, base.frames);
  const double speed = base.median / r.median;
  std::string samples, visited, needed, intervals;
  long long jumpAdds = -1, jumpRuns = -1;
  double tiles[3] = { 0.0, 0.0, 0.0 }; // tile max / sum: samples, additions, intervals
  EmptyRays empty;
  if (counts && v.ess && !v.walk && m->GetSkippingActive())
  {
    jumpAdds = bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_JUMP_ADDITIONS);
    tiles[1] = bench.lastTileRatio;
    jumpRuns = bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_JUMP_RUNS);
    const long long n = bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES);
    tiles[0] = bench.lastTileRatio;
    samples = std::to_string(n);
    visited = std::to_string(bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_BVH_NODES));
    const Image nodeFrame = bench.lastCounts;
    needed = std::to_string(bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_NEEDED_NODES));
    const long long k = bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_INTERVALS);
    tiles[2] = bench.lastTileRatio;
    intervals = std::to_string(k);
    empty = emptyRays(nodeFrame, bench.lastCounts, bench.size);
  }
  std::printf("| %s | %d | %s | %.1f | %.2f | %.2f | %.2f | %d | %d | %.1f%% | %lld | %lld | %s | %s | "
              "%s | %s | %.2f | |\n",
    l.name.c_str(), bench.size, v.name.c_str(), r.first, r.median, r.min, speed, diff.max,
    m->GetEffectiveRegionSize()[0],
    m->GetNumberOfRegions() ? 100.0 * m->GetNumberOfActiveRegions() / m->GetNumberOfRegions() : 0.0,
    (long long)m->GetNumberOfClusters(), (long long)m->GetNumberOfBVHNodes(), samples.c_str(),
    visited.c_str(), needed.c_str(), intervals.c_str(),
    m->GetLastActivityTime() + m->GetLastClusteringTime() + m->GetLastBVHBuildTime() +
      m->GetLastUploadTime());
  printNotes(m, v);
  std::printf("(%s: Render() returned after %.2f ms (median), before glFinish)\n",
    v.name.c_str(), r.submitMedian);
  if (jumpAdds >= 0)
  {
    // What this variant's jump coding did (first view, summed): the coding
    // that makes every addition counts the steps jumped.
    std::printf("(%s: jump coding %d, jump additions %lld, binade runs %lld; 8x4 tiles at "
                "their longest ray take %.3f x the samples, %.3f x the additions, %.3f x the "
                "intervals)\n",
      v.name.c_str(), m->GetJumpCodingActive(), jumpAdds, jumpRuns, tiles[0], tiles[1], tiles[2]);
  }
  if (jumpAdds >= 0)
  {
    std::printf("(%s: rays that enter no interval: %.1f%% of the drawn pixels, %.1f%% of the node "
                "visits; 8x4 tiles where no ray enters one: %.1f%% of the visits)\n",
      v.name.c_str(), 100.0 * empty.pixels, 100.0 * empty.visits, 100.0 * empty.tileVisits);
  }
  if (edit.ran)
  {
    printEdit(edit, v, r.times.back());
  }
  if (drag.ran)
  {
    printDrag(drag, v, r.times.back());
  }
  std::fflush(stdout);
  m->ReleaseGraphicsResources(bench.window);
  for (const char* probe : { "BVHV_JUMP_MODE", "BVHV_VIEW_ORDER", "BVHV_NODE_LAYOUT", "BVHV_QUERY_END", "BVHV_COVERAGE", "BVHV_COLLAPSE",
         "BVHV_WALK_LEAN", "BVHV_SLAB_FMA", "BVHV_FS_EXIT" })
  {
    unsetenv(probe);
  }
  return speed;
}

void variantSweep(Bench& bench, const std::vector<Loaded>& volumes,
  const std::vector<VariantSpec>& variants, int views, bool counts,
  std::map<std::string, std::vector<double>>& sparseSpeed,
  std::map<std::string, std::vector<double>>& allSpeed)
{
  std::printf("\n### variants, window %d^2, %d views, sample distance %g x min spacing, %s blend (median "
              "ms; speedup = stock median / "
              "variant median; samples, nodes visited, nodes needed (one walk over only the "
              "marched part of each ray) and intervals entered: first view, summed)\n\n",
    bench.size, views, bench.sampleDistance, blendName(bench.blend));
  std::printf("| volume | size | variant | first | median | min | speedup | maxdiff | region | "
              "active | clusters | nodes | samples | nodes visited | nodes needed | intervals | "
              "rebuild ms | useful |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  for (const auto& l : volumes)
  {
    double range[2];
    l.image->GetScalarRange(range);
    auto emptyProp = transfer(range[0], range[1], 0.0, 0.0, 0.0);
    const Run ref = stockRow(bench, l, views, counts);
    Run refEmpty;
    bool haveEmpty = false;
    for (const VariantSpec& v : variants)
    {
      if (v.empty && !haveEmpty)
      {
        refEmpty = emptyRows(bench, l, emptyProp, views);
        haveEmpty = true;
      }
      const double speed = variantRow(bench, l, v, v.empty ? emptyProp.Get() : l.prop.Get(),
        v.empty ? refEmpty : ref, views, counts);
      allSpeed[v.name].push_back(speed);
      if (l.name.substr(0, l.name.find('@')) != "ch2better")
      {
        sparseSpeed[v.name].push_back(speed);
      }
    }
  }
}

} // namespace

void runVariants(const Options& o, vtkGenericOpenGLRenderWindow* window, vtkRenderer* renderer,
  const std::vector<Loaded>& volumes)
{
  std::map<std::string, std::vector<double>> sparseSpeed, allSpeed;
  for (int size : o.sizes)
  {
    window->SetSize(size, size);
    Bench bench{ window, renderer, size };
    bench.sampleDistance = o.sampleDistance;
    bench.blend = o.blend;
    variantSweep(bench, volumes, o.variants, o.views, o.counts, sparseSpeed, allSpeed);
  }
  std::printf("\n### variants: geometric mean of the speedups over every window\n\n"
              "| variant | all volumes | without ch2better |\n|---|---|---|\n");
  for (const VariantSpec& v : o.variants)
  {
    std::printf("| %s | %.2fx (%zu) | %.2fx (%zu) |\n", v.name.c_str(), geomean(allSpeed[v.name]),
      allSpeed[v.name].size(), geomean(sparseSpeed[v.name]), sparseSpeed[v.name].size());
  }
  std::fflush(stdout);
}

} // namespace bvhv::eglbench
