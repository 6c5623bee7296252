// SPDX-License-Identifier: BSD-3-Clause
// Renders a real volume offscreen with vtkBVHVolumeMapper (empty-space
// skipping on), prints the mapper's statistics and frame times, and writes a
// PNG when asked.
//
//   bvhv_example [VOLUME] [--png out.png] [--size 512] [--frames 5]
//                [--region-size 0|8|16|32|...] [--no-ess]
//
// VOLUME: .nii/.nii.gz, .nrrd/.nhdr, .mha/.mhd or .vti; default
// BVHV_DATA_DIR/ch2better.nii.gz (install the data with scripts/setup.sh).
// Transfer function: opacity 0 below 15% of the scalar range (hides the
// air/background), a ramp to 0.8 over the next 10%.
#include "vtkBVHVolumeMapper.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLImageDataReader.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
bool endsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

vtkSmartPointer<vtkImageData> readVolume(const std::string& path)
{
  if (!std::ifstream(path).good())
  {
    std::cerr << "cannot open " << path << " (install the volumes with scripts/setup.sh)\n";
    return nullptr;
  }
  vtkSmartPointer<vtkAlgorithm> reader;
  if (endsWith(path, ".nii") || endsWith(path, ".nii.gz"))
  {
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (endsWith(path, ".nrrd") || endsWith(path, ".nhdr"))
  {
    auto r = vtkSmartPointer<vtkNrrdReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (endsWith(path, ".mha") || endsWith(path, ".mhd"))
  {
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (endsWith(path, ".vti"))
  {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else
  {
    std::cerr << "no reader for " << path << " (.nii[.gz], .nrrd, .mha/.mhd, .vti)\n";
    return nullptr;
  }
  reader->Update();
  vtkSmartPointer<vtkImageData> image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!image || !image->GetPointData()->GetScalars())
  {
    std::cerr << "no point scalars in " << path << "\n";
    return nullptr;
  }
  return image;
}

void usage(const char* argv0)
{
  std::cerr << "usage: " << argv0
            << " [VOLUME] [--png out.png] [--size N] [--frames N] [--region-size N] [--no-ess]\n";
}

double median(std::vector<double> v)
{
  if (v.empty())
  {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Options
{
  std::string volumePath;
  std::string png;
  int size = 512;
  int frames = 5;
  int regionSize = 0;
  bool ess = true;
};

/// The command line; exits with 0 (--help) or 2 (a bad argument).
Options parseArgs(int argc, char* argv[])
{
  Options o;
#ifdef BVHV_DATA_DIR
  o.volumePath = std::string(BVHV_DATA_DIR) + "/ch2better.nii.gz";
#endif
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&](const char* what) -> const char* {
      if (i + 1 >= argc)
      {
        std::cerr << a << " needs " << what << "\n";
        usage(argv[0]);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--png")
    {
      o.png = next("a file name");
    }
    else if (a == "--size")
    {
      o.size = std::max(16, std::atoi(next("a pixel size")));
    }
    else if (a == "--frames")
    {
      o.frames = std::max(1, std::atoi(next("a frame count")));
    }
    else if (a == "--region-size")
    {
      o.regionSize = std::atoi(next("a region edge (0 = automatic)"));
    }
    else if (a == "--no-ess")
    {
      o.ess = false;
    }
    else if (a == "-h" || a == "--help")
    {
      usage(argv[0]);
      std::exit(0);
    }
    else if (!a.empty() && a[0] == '-')
    {
      std::cerr << "unknown option " << a << "\n";
      usage(argv[0]);
      std::exit(2);
    }
    else
    {
      o.volumePath = a;
    }
  }
  if (o.volumePath.empty())
  {
    usage(argv[0]);
    std::exit(2);
  }
  return o;
}

/// Hides the lowest 15% of the scalar range (air/background), a ramp to 0.8
/// over the next 10%.
vtkSmartPointer<vtkVolumeProperty> makeProperty(const double range[2])
{
  const double span = range[1] - range[0];
  const double lo = range[0] + 0.15 * span;
  const double hi = range[0] + 0.25 * span;
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.0);
  opacity->AddPoint(lo, 0.0);
  opacity->AddPoint(hi, 0.8);
  opacity->AddPoint(range[1], 0.8);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(lo, 0.55, 0.25, 0.15);
  color->AddRGBPoint(hi, 0.95, 0.75, 0.55);
  color->AddRGBPoint(range[1], 1.0, 1.0, 0.95);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetScalarOpacity(opacity);
  property->SetColor(color);
  property->SetInterpolationTypeToLinear();
  property->ShadeOff();
  return property;
}

/// Looking along -y (the front of an RAS head), +z up, turned a little;
/// the same view as Examples/render_png.py.
void placeCamera(vtkRenderer* renderer)
{
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0, 0, 0);
  camera->SetPosition(0, 1, 0);
  camera->SetViewUp(0, 0, 1);
  renderer->ResetCamera();
  camera->Azimuth(30);
  camera->Elevation(15);
  camera->OrthogonalizeViewUp();
  camera->Zoom(1.3);
  renderer->ResetCameraClippingRange();
}

/// The GL renderer, from the window's capability report.
std::string glRendererName(vtkRenderWindow* window)
{
  const char* caps = window->ReportCapabilities();
  if (!caps)
  {
    return "?";
  }
  const std::string report = caps;
  const std::string tag = "OpenGL renderer string:";
  const std::size_t at = report.find(tag);
  if (at == std::string::npos)
  {
    return "?";
  }
  const std::size_t begin = report.find_first_not_of(' ', at + tag.size());
  return report.substr(begin, report.find('\n', begin) - begin);
}

/// The mapper's skipping state, region statistics, pass times and counts, memory.
void printStats(vtkBVHVolumeMapper* mapper)
{
  std::printf("skipping: %s (active=%d)\n", mapper->GetSkippingStatus(),
    mapper->GetSkippingActive() ? 1 : 0);
  const int* rs = mapper->GetEffectiveRegionSize();
  std::printf("regions: %lld (edge %d x %d x %d), active %lld (%.1f%%), clusters %lld, "
              "BVH nodes %lld\n",
    static_cast<long long>(mapper->GetNumberOfRegions()), rs[0], rs[1], rs[2],
    static_cast<long long>(mapper->GetNumberOfActiveRegions()),
    100.0 * mapper->GetNumberOfActiveRegions() /
      std::max<double>(1.0, static_cast<double>(mapper->GetNumberOfRegions())),
    static_cast<long long>(mapper->GetNumberOfClusters()),
    static_cast<long long>(mapper->GetNumberOfBVHNodes()));
  std::printf("times (ms): region grid %.3f, activity %.3f, clustering %.3f, BVH %.3f, upload "
              "%.3f\n",
    mapper->GetLastRegionGridTime(), mapper->GetLastActivityTime(),
    mapper->GetLastClusteringTime(), mapper->GetLastBVHBuildTime(), mapper->GetLastUploadTime());
  std::printf("passes: region grid %lld, activity %lld, clustering %lld, BVH %lld, uploads %lld\n",
    static_cast<long long>(mapper->GetRegionGridBuilds()),
    static_cast<long long>(mapper->GetActivityPasses()),
    static_cast<long long>(mapper->GetClusteringPasses()),
    static_cast<long long>(mapper->GetBVHBuilds()),
    static_cast<long long>(mapper->GetBVHUploads()));
  std::printf("memory: host %.1f KiB, GPU %.1f KiB\n", mapper->GetHostMemoryBytes() / 1024.0,
    mapper->GetGPUMemoryBytes() / 1024.0);
}

void writePng(vtkRenderWindow* window, const std::string& png)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(png.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  std::printf("wrote %s\n", png.c_str());
}
} // namespace

int main(int argc, char* argv[])
{
  const Options o = parseArgs(argc, argv);
  vtkSmartPointer<vtkImageData> image = readVolume(o.volumePath);
  if (!image)
  {
    return 1;
  }
  int dims[3];
  image->GetDimensions(dims);
  double range[2];
  image->GetPointData()->GetScalars()->GetRange(range);
  const double* spacing = image->GetSpacing();
  std::cout << "volume: " << o.volumePath << "\n  " << dims[0] << " x " << dims[1] << " x "
            << dims[2] << " " << image->GetPointData()->GetScalars()->GetDataTypeAsString()
            << ", range " << range[0] << " .. " << range[1] << ", spacing " << spacing[0] << " "
            << spacing[1] << " " << spacing[2] << "\n";

  vtkNew<vtkBVHVolumeMapper> mapper;
  mapper->SetInputData(image);
  mapper->SetEmptySpaceSkipping(o.ess);
  mapper->SetRegionSize(o.regionSize);
  mapper->SetBlendModeToComposite();
  // Fixed sampling, so every frame takes the same samples.
  mapper->AutoAdjustSampleDistancesOff();
  mapper->SetSampleDistance(std::min({ spacing[0], spacing[1], spacing[2] }));

  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(makeProperty(range));

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0, 0, 0);
  renderer->AddVolume(volume);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(o.size, o.size);
  window->AddRenderer(renderer);
  placeCamera(renderer);

  using clock = std::chrono::steady_clock;
  std::vector<double> times;
  for (int f = 0; f < o.frames + 1; ++f)
  {
    const auto t0 = clock::now();
    window->Render();
    window->WaitForCompletion();
    times.push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
  }
  const double first = times.front();
  times.erase(times.begin());

  std::printf("OpenGL renderer: %s\n", glRendererName(window).c_str());
  std::printf("frame time: first %.1f ms, median of %d %.1f ms (%dx%d)\n", first, o.frames,
    median(times), o.size, o.size);
  printStats(mapper);
  if (!o.png.empty())
  {
    writePng(window, o.png);
  }
  return 0;
}
