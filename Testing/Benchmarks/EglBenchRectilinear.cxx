// SPDX-License-Identifier: BSD-3-Clause
// bvhv_egl_bench --rectilinear: each volume's voxels on a vtkRectilinearGrid
// whose spacing grows from 0.5 to 1.5 times the image's along every axis.
// Per window size, side by side in one run: VTK's mapper; ours taking every
// sample (DIAGNOSTIC_WALK_ONLY: the normal image from our shader, whose
// coordinate lookup is a binary search instead of VTK's walk); ours with
// skipping. Median frame times over the orbit, and the image differences
// (skipping against every sample, and against VTK's mapper); --dump DIR
// writes the first view of VTK's and of ours (skipping) as PNG.
#include "EglBenchCommon.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkPointData.h>
#include <vtkRectilinearGrid.h>
#include <vtkRenderer.h>
#include <vtkVolumeProperty.h>

#include <cstdio>

namespace bvhv::eglbench
{

namespace
{

vtkSmartPointer<vtkRectilinearGrid> growingGrid(vtkImageData* image)
{
  int dims[3];
  image->GetDimensions(dims);
  double origin[3], spacing[3];
  image->GetOrigin(origin);
  image->GetSpacing(spacing);
  auto grid = vtkSmartPointer<vtkRectilinearGrid>::New();
  grid->SetDimensions(dims);
  for (int a = 0; a < 3; ++a)
  {
    vtkNew<vtkDoubleArray> c;
    c->SetNumberOfTuples(dims[a]);
    double x = origin[a];
    for (int i = 0; i < dims[a]; ++i)
    {
      c->SetValue(i, x);
      x += spacing[a] * (0.5 + (dims[a] > 1 ? double(i) / (dims[a] - 1) : 0.0));
    }
    (a == 0 ? grid->SetXCoordinates(c) : a == 1 ? grid->SetYCoordinates(c) : grid->SetZCoordinates(c));
  }
  grid->GetPointData()->SetScalars(image->GetPointData()->GetScalars());
  return grid;
}

} // namespace

void runRectilinear(const Options& o, vtkGenericOpenGLRenderWindow* window,
  vtkRenderer* renderer, const std::vector<Loaded>& volumes)
{
  for (int size : o.sizes)
  {
    window->SetSize(size, size);
    Bench bench{ window, renderer, size };
    bench.sampleDistance = o.sampleDistance;
    std::printf("\n### vtkRectilinearGrid (spacing 0.5x to 1.5x), %d^2, %d views, median ms\n\n"
                "| volume | stock | ours, every sample | ours, ESS on | stock / ESS on | every / ESS on "
                "| max diff ESS vs every | max diff ESS vs stock (pixels > 0) | missed samples (view 1) | pixels drawn ESS / stock | status |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n",
      size, o.views);
    for (const auto& l : volumes)
    {
      auto grid = growingGrid(l.image);
      vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
      const Run ref = bench.run(stock, grid, l.prop, o.views, true);
      vtkNew<vtkBVHVolumeMapper> every;
      every->SetDiagnosticMode(vtkBVHVolumeMapper::DIAGNOSTIC_WALK_ONLY);
      const Run all = bench.run(every, grid, l.prop, o.views, true);
      vtkNew<vtkBVHVolumeMapper> ess;
      std::string status;
      bench.beforeRemove = [&]() { status = ess->GetSkippingStatus(); };
      const Run on = bench.run(ess, grid, l.prop, o.views, true);
      bench.beforeRemove = {};
      vtkNew<vtkBVHVolumeMapper> check;
      const long long missed = bench.count(check, grid, l.prop, vtkBVHVolumeMapper::DIAGNOSTIC_MISSED_SAMPLES);
      if (!o.dumpDir.empty() && !ref.frames.empty() && !on.frames.empty())
      {
        const std::string stem = o.dumpDir + "/" + l.name + "_" + std::to_string(size) + "_rect_";
        writePng(stem + "stock.png", ref.frames.front(), size);
        writePng(stem + "bvh.png", on.frames.front(), size);
      }
      const Diff toEvery = diffImages(on.frames, all.frames);
      const Diff toStock = diffImages(on.frames, ref.frames);
      long long drawn = 0; // pixels covered (alpha > 0) over every frame of ESS on
      for (const Image& px : on.frames)
      {
        for (std::size_t i = 3; i < px.size(); i += 4)
        {
          drawn += px[i] > 0;
        }
      }
      std::printf("| %s | %.2f | %.2f | %.2f | %.2fx | %.2fx | %d | %d (%lld) | %lld | %lld / %lld | %s |\n",
        l.name.c_str(), ref.median, all.median, on.median, ref.median / on.median,
        all.median / on.median, toEvery.max, toStock.max, toStock.over0, missed, drawn,
        toStock.covered, status.c_str());
      std::fflush(stdout);
    }
  }
}

} // namespace bvhv::eglbench
