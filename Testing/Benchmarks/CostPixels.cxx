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
#include "vtkBVHVolumeNodeTextures.h"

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

/// The view: the volume, the Python tests' transfer function, the mapper at
/// a fixed region size and sample distance, and a W x W offscreen window.
struct Scene
{
  vtkNew<vtkMetaImageReader> reader;
  vtkImageData* image = nullptr;
  vtkNew<vtkVolumeProperty> prop;
  vtkNew<vtkBVHVolumeMapper> m;
  vtkNew<vtkVolume> vol;
  vtkNew<vtkRenderWindow> w;
  vtkNew<vtkRenderer> ren;
};

bool setUp(Scene& s, const char* file, int size, double azimuth, double elevation, int parallel)
{
  if (!s.reader->CanReadFile(file))
  {
    std::fprintf(stderr, "cannot read %s\n", file);
    return false;
  }
  s.reader->SetFileName(file);
  s.reader->Update();
  s.image = s.reader->GetOutput();
  double range[2];
  s.image->GetScalarRange(range);
  const double lo = range[0], hi = range[1];
  vtkNew<vtkPiecewiseFunction> o;
  o->AddPoint(lo, 0.0);
  o->AddPoint(lo + 0.3 * (hi - lo), 0.0);
  o->AddPoint(lo + 0.5 * (hi - lo), 0.3);
  o->AddPoint(hi, 0.3);
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(lo, 0, 0, 0);
  c->AddRGBPoint(hi, 1, 0.9, 0.8);
  s.prop->SetScalarOpacity(o);
  s.prop->SetColor(c);
  s.prop->SetInterpolationTypeToLinear();

  s.m->SetInputData(s.image);
  s.m->SetAutoAdjustSampleDistances(0);
  s.m->SetSampleDistance(kSampleDistance);
  s.m->SetRegionSize(size);
  s.vol->SetMapper(s.m);
  s.vol->SetProperty(s.prop);
  s.w->SetOffScreenRendering(1);
  s.w->SetMultiSamples(0);
  s.w->SetSize(W, W);
  s.w->AddRenderer(s.ren);
  s.ren->AddVolume(s.vol);
  vtkCamera* cam = s.ren->GetActiveCamera();
  cam->SetParallelProjection(parallel);
  s.ren->ResetCamera();
  cam->Azimuth(azimuth);
  cam->Elevation(elevation);
  s.ren->ResetCameraClippingRange();
  s.w->Render();
  return true;
}

/// The shader's exact per-pixel counts (-1: the pixel drew nothing).
struct GpuCounts
{
  std::vector<long> nodes, samples, intervals, needed;
};

GpuCounts gpuCounts(Scene& s)
{
  GpuCounts g;
  g.nodes = counts(s.m, s.w, vtkBVHVolumeMapper::DIAGNOSTIC_BVH_NODES);
  g.samples = counts(s.m, s.w, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES);
  g.intervals = counts(s.m, s.w, vtkBVHVolumeMapper::DIAGNOSTIC_INTERVALS);
  g.needed = counts(s.m, s.w, vtkBVHVolumeMapper::DIAGNOSTIC_NEEDED_NODES);
  return g;
}

/// The CPU side, built as the mapper builds it: the skipper at `size`, the
/// shader's loop settings and the opacity that ends the rays.
struct CpuSide
{
  VolumeView view;
  EmptySpaceSkipper skipper;
  SkipLoopConfig loop;
  OpacityTable shown;
};

bool buildCpuSide(Scene& s, int size, CpuSide& cpu)
{
  vtkDataArray* scalars = s.image->GetPointData()->GetScalars();
  ActivityParams params;
  std::string key;
  const std::string problem = rendering::makeVolumeView(s.image, scalars, 0, cpu.view) +
    rendering::makeActivityParams(s.m, s.prop, scalars, params, key);
  if (!problem.empty() || !s.m->GetSkippingActive())
  {
    std::fprintf(stderr, "no skipping to compare: %s %s\n", problem.c_str(), s.m->GetSkippingStatus());
    return false;
  }
  rendering::fillOpacityTables(s.prop, params);
  const bool tight = tightBoxesApply(cpu.view.dims, size);
  RegionGridConfig gc;
  gc.regionSize = glm::ivec3(tight ? size / 2 : size);
  cpu.skipper.setRegionGrid(RegionGrid::build(cpu.view, gc));
  ClusteringConfig clustering;
  clustering.maxEmptyFraction = s.m->GetMaxEmptyFraction();
  clustering.blockFactor = tight ? 2 : 1;
  clustering.collapseAreaRatio = rendering::treeCollapseRatio(); // the mapper's tree
  cpu.skipper.update(params, clustering);
  std::printf("BVH nodes: mapper %lld, here %zu\n", static_cast<long long>(s.m->GetNumberOfBVHNodes()),
    cpu.skipper.bvh().nodes.size());
  cpu.loop = rendering::skipLoopConfig(s.m, params, true);
  cpu.shown = rendering::shownOpacity(s.prop, params, 0, kSampleDistance);
  return true;
}

/// One CPU ray per pixel, through the point `offset` inside it, in voxel
/// index space, one sample distance per unit.
struct PixelRay
{
  glm::dvec3 near, far, step;
  bool hit = false;
  Interval box;
  Ray r; ///< from where the ray enters the voxel box
};

class PixelRays
{
public:
  PixelRays(Scene& s, const CpuSide& cpu, double offset)
    : S(s)
    , Offset(offset)
    , BoxHi(glm::vec3(cpu.view.dims - 1))
  {
    s.image->GetSpacing(this->Spacing);
  }

  PixelRay at(int px, int py) const
  {
    PixelRay p;
    p.near = this->toIndex(px + this->Offset, py + this->Offset, 0.0);
    p.far = this->toIndex(px + this->Offset, py + this->Offset, 1.0);
    const glm::dvec3 d =
      (p.far - p.near) * glm::dvec3(this->Spacing[0], this->Spacing[1], this->Spacing[2]);
    p.step = (p.far - p.near) * (kSampleDistance / glm::length(d));
    Ray ray{ glm::vec3(p.near), glm::vec3(p.step) };
    p.hit = intersectBox(ray, glm::vec3(0.0f), this->BoxHi, 0.0f, 3.0e38f, p.box);
    p.r = Ray{ glm::vec3(p.near + double(p.box.enter) * p.step), glm::vec3(p.step) };
    return p;
  }

private:
  glm::dvec3 toIndex(double x, double y, double depth) const
  {
    this->S.ren->SetDisplayPoint(x, y, depth);
    this->S.ren->DisplayToWorld();
    double wp[4];
    this->S.ren->GetWorldPoint(wp);
    const double p[3] = { wp[0] / wp[3], wp[1] / wp[3], wp[2] / wp[3] };
    double ijk[3];
    this->S.image->TransformPhysicalPointToContinuousIndex(p, ijk);
    return glm::dvec3(ijk[0], ijk[1], ijk[2]);
  }

  Scene& S;
  double Offset;
  glm::vec3 BoxHi;
  double Spacing[3];
};

/// Totals ([0] the shader's, [1] the CPU's: nodes, samples, intervals).
struct Totals
{
  double sum[2][3] = {};
};

/// Every pixel both sides draw: the totals, the histogram of the node
/// differences and the pixels that differ most, printed.
Totals compare(const GpuCounts& g, const CpuSide& cpu, const PixelRays& rays)
{
  Totals t;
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
      const PixelRay p = rays.at(px, py);
      if (!p.hit || g.nodes[i] < 0)
      {
        onlyGpu += !p.hit && g.nodes[i] >= 0;
        onlyCpu += p.hit && g.nodes[i] < 0;
        continue;
      }
      const float last = std::floor(p.box.exit - p.box.enter);
      const float end = rayEnd(cpu.view, cpu.shown, p.r, last);
      const SkipCounts k = walkLikeTheShader(cpu.skipper.bvh(), p.r, last, end, cpu.loop);
      t.sum[0][0] += g.nodes[i];
      t.sum[1][0] += k.nodes;
      t.sum[0][1] += g.samples[i];
      t.sum[1][1] += k.samples;
      t.sum[0][2] += g.intervals[i];
      t.sum[1][2] += k.intervals;
      sameSamples += g.samples[i] == static_cast<long>(k.samples);
      const long d = g.nodes[i] - static_cast<long>(k.nodes);
      ++hist[d];
      worst.push_back({ d, px, py, g.nodes[i], long(k.nodes), g.samples[i], long(k.samples),
        g.intervals[i], long(k.intervals), glm::vec3(p.step) });
    }
  }
  std::printf("pixels only GPU %d, only CPU %d, same samples %d\n", onlyGpu, onlyCpu, sameSamples);
  std::printf("nodes GPU %.0f CPU %.0f; samples GPU %.0f CPU %.0f; intervals GPU %.0f CPU %.0f\n",
    t.sum[0][0], t.sum[1][0], t.sum[0][1], t.sum[1][1], t.sum[0][2], t.sum[1][2]);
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
  return t;
}

/// PROBE=x,y: that pixel's ray, its box and the CPU's first leaves.
void printProbe(const char* probe, const GpuCounts& g, const CpuSide& cpu, const PixelRays& rays)
{
  int px = 0, py = 0;
  std::sscanf(probe, "%d,%d", &px, &py);
  const PixelRay p = rays.at(px, py);
  const glm::dvec3& a = p.near;
  const glm::dvec3& b = p.far;
  const Interval& box = p.box;
  const Ray& r = p.r;
  const int i = py * W + px;
  std::printf("GPU at the probe: nodes %ld, needed %ld, samples %ld, intervals %ld\n",
    g.nodes[i], g.needed[i], g.samples[i], g.intervals[i]);
  std::printf("probe %d,%d: near %.3f %.3f %.3f far %.3f %.3f %.3f box %.2f..%.2f origin %.3f %.3f %.3f exit %.3f %.3f %.3f\n",
    px, py, a.x, a.y, a.z, b.x, b.y, b.z, box.enter, box.exit, r.origin.x, r.origin.y, r.origin.z,
    r.origin.x + (box.exit - box.enter) * p.step.x, r.origin.y + (box.exit - box.enter) * p.step.y,
    r.origin.z + (box.exit - box.enter) * p.step.z);
  for (float tmax : { std::floor(box.exit - box.enter) + 1.0f, 1.0e6f })
  {
    std::vector<Interval> leaves;
    TraversalCounters tc;
    firstLeaves(cpu.skipper.bvh(), r, 0.0f, tmax, 16, leaves, &tc);
    std::printf("  tmax %.1f: %zu leaves, %llu nodes;", tmax, leaves.size(),
      static_cast<unsigned long long>(tc.nodesVisited));
    for (const Interval& iv : leaves)
    {
      std::printf(" [%.2f, %.2f]", iv.enter, iv.exit);
    }
    std::printf("\n");
  }
  const GpuBvhNode& root = cpu.skipper.bvh().nodes[0];
  std::printf("  root box %u %u %u .. %u %u %u\n", root.lo[0], root.lo[1], root.lo[2], root.hi[0], root.hi[1], root.hi[2]);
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
  Scene s;
  if (!setUp(s, argv[1], size, std::atof(argv[3]), std::atof(argv[4]), std::atoi(argv[5])))
  {
    return 2;
  }
  const GpuCounts g = gpuCounts(s);
  CpuSide cpu;
  if (!buildCpuSide(s, size, cpu))
  {
    return 2;
  }
  const PixelRays rays(s, cpu, offset);
  const Totals t = compare(g, cpu, rays);
  if (const char* probe = std::getenv("PROBE"))
  {
    printProbe(probe, g, cpu, rays);
  }
  if (maxPct >= 0.0)
  {
    const double nodes = 100.0 * std::abs(t.sum[1][0] - t.sum[0][0]) / std::max(1.0, t.sum[0][0]);
    const double samples = 100.0 * std::abs(t.sum[1][1] - t.sum[0][1]) / std::max(1.0, t.sum[0][1]);
    std::printf("CPU vs shader: nodes %.2f%%, samples %.2f%% apart (allowed %.2f%%)\n", nodes, samples, maxPct);
    // The CPU's BVH must be the mapper's, or the comparison says nothing.
    if (!(nodes <= maxPct && samples <= maxPct) || t.sum[0][0] <= 0.0 ||
      s.m->GetNumberOfBVHNodes() != static_cast<vtkIdType>(cpu.skipper.bvh().nodes.size()))
    {
      return 1;
    }
  }
  return 0;
}
