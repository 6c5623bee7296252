// SPDX-License-Identifier: BSD-3-Clause
// bvhv_cost_pixels (a diagnostic, issue 7): the cost model's CPU counts
// (Module/SkipCost.h, one ray per pixel) against the shader's exact
// per-pixel diagnostic counts, for a .mha volume (point data, axis-aligned),
// a region size and a view (128^2, the Python tests' transfer function);
// prints the totals, the spread of the per-pixel node differences and the
// pixels that differ most. PROBE=x,y prints one pixel's ray and walk.
// OFFSET: where in the pixel the CPU ray goes (0.5, the centre, matches).
// MAXPCT: exit 1 when the CPU's node or sample total is further than that
// many percent from the shader's (a test).
//   bvhv_cost_pixels FILE.mha SIZE AZIMUTH ELEVATION PARALLEL [OFFSET [MAXPCT]]
// It found that queries ran to the far plane (gpu-opt-notes-2026-12-18.md).
#include "EmptySpaceSkipper.h"
#include "SkipCost.h"
#include "vtkBVHVolumeActivity.h"
#include "vtkBVHVolumeCostModel.h"
#include "vtkBVHVolumeMapper.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageReader.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <vector>

using namespace bvhv;

namespace
{
constexpr int W = 128;
constexpr double kSampleDistance = 0.8;

std::vector<long> counts(vtkBVHVolumeMapper* m, vtkRenderWindow* w, int mode)
{
  m->SetDiagnosticMode(mode);
  m->SetDiagnosticCounts(true);
  w->Render();
  vtkNew<vtkUnsignedCharArray> px;
  w->GetRGBACharPixelData(0, 0, W - 1, W - 1, 0, px);
  m->SetDiagnosticMode(0);
  m->SetDiagnosticCounts(false);
  std::vector<long> c(W * W, -1);
  for (int i = 0; i < W * W; ++i)
  {
    const unsigned char* p = px->GetPointer(4 * i);
    if (p[3])
    {
      c[i] = p[0] + 256L * p[1] + 65536L * p[2];
    }
  }
  return c;
}
} // namespace

int main(int argc, char** argv)
{
  if (argc < 6)
  {
    std::fprintf(stderr, "usage: %s FILE.mha SIZE AZIMUTH ELEVATION PARALLEL [OFFSET [MAXPCT]]\n", argv[0]);
    return 2;
  }
  const double maxPct = argc > 7 ? std::atof(argv[7]) : -1.0;
  const int size = std::atoi(argv[2]);
  const double offset = argc > 6 ? std::atof(argv[6]) : 0.5;
  vtkNew<vtkMetaImageReader> reader;
  if (!reader->CanReadFile(argv[1]))
  {
    std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return 2;
  }
  reader->SetFileName(argv[1]);
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  double range[2];
  image->GetScalarRange(range);
  const double lo = range[0], hi = range[1];
  vtkNew<vtkVolumeProperty> prop;
  vtkNew<vtkPiecewiseFunction> o;
  o->AddPoint(lo, 0.0);
  o->AddPoint(lo + 0.3 * (hi - lo), 0.0);
  o->AddPoint(lo + 0.5 * (hi - lo), 0.3);
  o->AddPoint(hi, 0.3);
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(lo, 0, 0, 0);
  c->AddRGBPoint(hi, 1, 0.9, 0.8);
  prop->SetScalarOpacity(o);
  prop->SetColor(c);
  prop->SetInterpolationTypeToLinear();

  vtkNew<vtkBVHVolumeMapper> m;
  m->SetInputData(image);
  m->SetAutoAdjustSampleDistances(0);
  m->SetSampleDistance(kSampleDistance);
  m->SetRegionSize(size);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(prop);
  vtkNew<vtkRenderWindow> w;
  w->SetOffScreenRendering(1);
  w->SetMultiSamples(0);
  w->SetSize(W, W);
  vtkNew<vtkRenderer> ren;
  w->AddRenderer(ren);
  ren->AddVolume(vol);
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetParallelProjection(std::atoi(argv[5]));
  ren->ResetCamera();
  cam->Azimuth(std::atof(argv[3]));
  cam->Elevation(std::atof(argv[4]));
  ren->ResetCameraClippingRange();
  w->Render();
  const std::vector<long> gpuNodes = counts(m, w, vtkBVHVolumeMapper::DIAGNOSTIC_BVH_NODES);
  const std::vector<long> gpuSamples = counts(m, w, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES);
  const std::vector<long> gpuIntervals = counts(m, w, vtkBVHVolumeMapper::DIAGNOSTIC_INTERVALS);
  const std::vector<long> gpuNeeded = counts(m, w, vtkBVHVolumeMapper::DIAGNOSTIC_NEEDED_NODES);

  // The CPU side, built as the mapper builds it.
  VolumeView view;
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  ActivityParams params;
  std::string key;
  const std::string problem = rendering::makeVolumeView(image, scalars, 0, view) +
    rendering::makeActivityParams(m, prop, scalars, params, key);
  if (!problem.empty() || !m->GetSkippingActive())
  {
    std::fprintf(stderr, "no skipping to compare: %s %s\n", problem.c_str(), m->GetSkippingStatus());
    return 2;
  }
  rendering::fillOpacityTables(prop, params);
  const bool tight = tightBoxesApply(view.dims, size);
  RegionGridConfig gc;
  gc.regionSize = glm::ivec3(tight ? size / 2 : size);
  EmptySpaceSkipper skipper;
  skipper.setRegionGrid(RegionGrid::build(view, gc));
  ClusteringConfig clustering;
  clustering.maxEmptyFraction = m->GetMaxEmptyFraction();
  clustering.blockFactor = tight ? 2 : 1;
  skipper.update(params, clustering);
  std::printf("BVH nodes: mapper %lld, here %zu\n", static_cast<long long>(m->GetNumberOfBVHNodes()),
    skipper.bvh().nodes.size());
  const SkipLoopConfig loop = rendering::skipLoopConfig(m, params, true);
  const OpacityTable shown = rendering::shownOpacity(prop, params, 0, kSampleDistance);

  vtkNew<vtkMatrix4x4> toLocal;
  vtkMatrix4x4::Invert(vol->GetMatrix(), toLocal);
  // Index-space length of a segment in physical units (the spacing).
  double spacing[3];
  image->GetSpacing(spacing);
  auto physicalLength = [&](glm::dvec3 a, glm::dvec3 b) {
    const glm::dvec3 d = (b - a) * glm::dvec3(spacing[0], spacing[1], spacing[2]);
    return glm::length(d);
  };
  auto toIndex = [&](double x, double y, double depth) {
    ren->SetDisplayPoint(x, y, depth);
    ren->DisplayToWorld();
    double wp[4];
    ren->GetWorldPoint(wp);
    const double p[3] = { wp[0] / wp[3], wp[1] / wp[3], wp[2] / wp[3] };
    double ijk[3];
    image->TransformPhysicalPointToContinuousIndex(p, ijk);
    return glm::dvec3(ijk[0], ijk[1], ijk[2]);
  };
  const glm::vec3 boxHi = glm::vec3(view.dims - 1);
  double sum[2][3] = {};
  std::map<long, int> hist;
  struct Worst
  {
    long d;
    int px, py;
    long gn, cn, gs, cs, gi, ci;
    glm::vec3 dir;
  };
  std::vector<Worst> worst;
  int onlyGpu = 0, onlyCpu = 0, sameSamples = 0;
  for (int py = 0; py < W; ++py)
  {
    for (int px = 0; px < W; ++px)
    {
      const int i = py * W + px;
      const glm::dvec3 a = toIndex(px + offset, py + offset, 0.0);
      const glm::dvec3 b = toIndex(px + offset, py + offset, 1.0);
      const glm::dvec3 step = (b - a) * (kSampleDistance / physicalLength(a, b));
      Ray ray{ glm::vec3(a), glm::vec3(step) };
      Interval box;
      const bool hit = intersectBox(ray, glm::vec3(0.0f), boxHi, 0.0f, 3.0e38f, box);
      if (!hit || gpuNodes[i] < 0)
      {
        onlyGpu += !hit && gpuNodes[i] >= 0;
        onlyCpu += hit && gpuNodes[i] < 0;
        continue;
      }
      Ray r{ glm::vec3(a + double(box.enter) * step), glm::vec3(step) };
      const float last = std::floor(box.exit - box.enter);
      const float end = rayEnd(view, shown, r, last);
      const SkipCounts k = walkLikeTheShader(skipper.bvh(), r, last, end, loop);
      sum[0][0] += gpuNodes[i];
      sum[1][0] += k.nodes;
      sum[0][1] += gpuSamples[i];
      sum[1][1] += k.samples;
      sum[0][2] += gpuIntervals[i];
      sum[1][2] += k.intervals;
      sameSamples += gpuSamples[i] == static_cast<long>(k.samples);
      const long d = gpuNodes[i] - static_cast<long>(k.nodes);
      ++hist[d];
      worst.push_back({ d, px, py, gpuNodes[i], long(k.nodes), gpuSamples[i], long(k.samples),
        gpuIntervals[i], long(k.intervals), glm::vec3(step) });
    }
  }
  std::printf("pixels only GPU %d, only CPU %d, same samples %d\n", onlyGpu, onlyCpu, sameSamples);
  std::printf("nodes GPU %.0f CPU %.0f; samples GPU %.0f CPU %.0f; intervals GPU %.0f CPU %.0f\n",
    sum[0][0], sum[1][0], sum[0][1], sum[1][1], sum[0][2], sum[1][2]);
  std::printf("GPU - CPU nodes per pixel: ");
  for (const auto& h : hist)
  {
    std::printf("%ld:%d ", h.first, h.second);
  }
  std::printf("\n");
  std::sort(worst.begin(), worst.end(), [](const Worst& x, const Worst& y) { return std::abs(x.d) > std::abs(y.d); });
  for (std::size_t i = 0; i < std::min<std::size_t>(12, worst.size()); ++i)
  {
    const Worst& x = worst[i];
    std::printf("px %3d %3d: nodes %ld/%ld samples %ld/%ld intervals %ld/%ld dir %.4f %.4f %.4f\n",
      x.px, x.py, x.gn, x.cn, x.gs, x.cs, x.gi, x.ci, x.dir.x, x.dir.y, x.dir.z);
  }
  if (const char* probe = std::getenv("PROBE"))
  {
    int px = 0, py = 0;
    std::sscanf(probe, "%d,%d", &px, &py);
    const glm::dvec3 a = toIndex(px + offset, py + offset, 0.0);
    const glm::dvec3 b = toIndex(px + offset, py + offset, 1.0);
    const glm::dvec3 step = (b - a) * (kSampleDistance / physicalLength(a, b));
    Ray ray{ glm::vec3(a), glm::vec3(step) };
    Interval box;
    intersectBox(ray, glm::vec3(0.0f), boxHi, 0.0f, 3.0e38f, box);
    Ray r{ glm::vec3(a + double(box.enter) * step), glm::vec3(step) };
    std::printf("GPU at the probe: nodes %ld, needed %ld, samples %ld, intervals %ld\n",
      gpuNodes[py * W + px], gpuNeeded[py * W + px], gpuSamples[py * W + px], gpuIntervals[py * W + px]);
    std::printf("probe %d,%d: near %.3f %.3f %.3f far %.3f %.3f %.3f box %.2f..%.2f origin %.3f %.3f %.3f exit %.3f %.3f %.3f\n",
      px, py, a.x, a.y, a.z, b.x, b.y, b.z, box.enter, box.exit, r.origin.x, r.origin.y, r.origin.z,
      r.origin.x + (box.exit - box.enter) * step.x, r.origin.y + (box.exit - box.enter) * step.y,
      r.origin.z + (box.exit - box.enter) * step.z);
    for (float tmax : { std::floor(box.exit - box.enter) + 1.0f, 1.0e6f })
    {
      std::vector<Interval> leaves;
      TraversalCounters tc;
      firstLeaves(skipper.bvh(), r, 0.0f, tmax, 16, leaves, &tc);
      std::printf("  tmax %.1f: %zu leaves, %llu nodes;", tmax, leaves.size(),
        static_cast<unsigned long long>(tc.nodesVisited));
      for (const Interval& iv : leaves)
      {
        std::printf(" [%.2f, %.2f]", iv.enter, iv.exit);
      }
      std::printf("\n");
    }
    const GpuBvhNode& root = skipper.bvh().nodes[0];
    std::printf("  root box %u %u %u .. %u %u %u\n", root.lo[0], root.lo[1], root.lo[2], root.hi[0], root.hi[1], root.hi[2]);
  }
  if (maxPct >= 0.0)
  {
    const double nodes = 100.0 * std::abs(sum[1][0] - sum[0][0]) / std::max(1.0, sum[0][0]);
    const double samples = 100.0 * std::abs(sum[1][1] - sum[0][1]) / std::max(1.0, sum[0][1]);
    std::printf("CPU vs shader: nodes %.2f%%, samples %.2f%% apart (allowed %.2f%%)\n", nodes, samples, maxPct);
    // The CPU's BVH must be the mapper's, or the comparison says nothing.
    if (!(nodes <= maxPct && samples <= maxPct) || sum[0][0] <= 0.0 ||
      m->GetNumberOfBVHNodes() != static_cast<vtkIdType>(skipper.bvh().nodes.size()))
    {
      return 1;
    }
  }
  return 0;
}
