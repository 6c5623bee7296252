// SPDX-License-Identifier: BSD-3-Clause
// bvhv_egl_bench's volumes: the files and transfer functions of
// bench_mapper.py, NAME@N resampling, and reading them once for the run.
#include "EglBenchCommon.h"

#include "TestVolumes.h"

#include <vtkColorTransferFunction.h>
#include <vtkImageData.h>
#include <vtkImageInterpolator.h>
#include <vtkImageResize.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkVolumeProperty.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>

namespace bvhv::eglbench
{

const std::map<std::string, VolumeSpec>& volumeSpecs()
{
  static const std::map<std::string, VolumeSpec> specs = {
    { "ch2better", { "ch2better.nii.gz", 0.35, 0.60, 0.10 } },
    { "mni152", { "mni152_2009a.nii.gz", 0.30, 0.60, 0.10 } },
    { "inia19", { "inia19-t1-brain.nii.gz", 0.30, 0.60, 0.10 } },
    { "cthead", { "cthead.mha", 0.45, 0.60, 0.15 } },
    { "frog", { "frog.mha", 0.10, 0.30, 0.10 } },
    { "lung1", { "lung1_image.nrrd", 0.42, 0.55, 0.10 } },
    { "stent", { "stent.mha", 0.40, 0.60, 0.15 } },
  };
  return specs;
}

vtkSmartPointer<vtkVolumeProperty> transfer(
  double lo, double hi, double start, double full, double alpha)
{
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkNew<vtkPiecewiseFunction> o;
  o->AddPoint(lo, 0.0);
  if (start > 0)
  {
    o->AddPoint(lo + start * (hi - lo), 0.0);
  }
  o->AddPoint(lo + full * (hi - lo), alpha);
  o->AddPoint(hi, alpha);
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(lo, 0.2, 0.1, 0.1);
  c->AddRGBPoint(lo + 0.5 * (hi - lo), 0.9, 0.6, 0.4);
  c->AddRGBPoint(hi, 1.0, 1.0, 0.9);
  p->SetScalarOpacity(o);
  p->SetColor(c);
  p->SetInterpolationTypeToLinear();
  return p;
}

std::string baseName(const std::string& n)
{
  return n.substr(0, n.find('@'));
}

int resampleTo(const std::string& n)
{
  const auto at = n.find('@');
  return at == std::string::npos ? 0 : std::atoi(n.c_str() + at + 1);
}

std::vector<Loaded> loadVolumes(const std::vector<std::string>& names, const std::string& dataDir)
{
  std::vector<Loaded> volumes;
  for (const auto& n : names)
  {
    const VolumeSpec& spec = volumeSpecs().at(baseName(n));
    Loaded l;
    l.name = n;
    try
    {
      l.image = bvhv::test::readImage(dataDir + "/" + spec.file);
      if (const int to = resampleTo(n))
      {
        const auto t0 = std::chrono::steady_clock::now();
        vtkNew<vtkImageResize> resize;
        vtkNew<vtkImageInterpolator> linear;
        linear->SetInterpolationModeToLinear();
        resize->SetInterpolator(linear);
        resize->SetInputData(l.image);
        resize->SetOutputDimensions(to, to, to);
        resize->Update();
        l.image = resize->GetOutput();
        std::printf("resampled %s to %d^3 in %.1f s\n", baseName(n).c_str(), to,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
    }
    catch (const std::exception& e)
    {
      std::fprintf(stderr, "skipping %s: %s\n", n.c_str(), e.what());
      continue;
    }
    double range[2];
    l.image->GetScalarRange(range);
    l.prop = transfer(range[0], range[1], spec.start, spec.full, spec.alpha);
    l.opaque = transfer(range[0], range[1], 0.0, 0.0, 0.5);
    int dims[3];
    l.image->GetDimensions(dims);
    std::printf("volume %s: %dx%dx%d, %s, range %g..%g\n", n.c_str(), dims[0], dims[1], dims[2],
      l.image->GetScalarTypeAsString(), range[0], range[1]);
    volumes.push_back(l);
  }
  return volumes;
}

} // namespace bvhv::eglbench
