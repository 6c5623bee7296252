// SPDX-License-Identifier: BSD-3-Clause
// bvhv_egl_bench: the mapper benchmark without X, for a GPU machine that has
// EGL and no display (the device's H100: see scripts/gpu/).
//
// It makes its own EGL context (EGL_EXT_platform_device on the first device,
// a pbuffer surface, a desktop GL 4.5 core context) and hands it to
// vtkGenericOpenGLRenderWindow. Per volume and window size it renders the
// same orbit with the stock vtkOpenGLGPUVolumeRayCastMapper, with
// vtkBVHVolumeMapper with skipping off, and with skipping on (in-loop
// with exact sample positions, and with fast positions), timing each frame up to glFinish().
// It prints a Markdown table: first frame, median and min over the orbit,
// speedup over stock (medians), max |RGBA byte difference| from the stock
// image over every view (and how many pixels differ at all / by more than 2,
// of those the stock image covers), and the mapper's statistics; plus, with skipping
// on, the samples taken / the stock ray caster's samples / samples that read
// a positive opacity (exact, from the mapper's diagnostic counts, first
// view). The transfer functions are bench_mapper.py's. A last case per size
// renders the first volume all opaque (skipping turns itself off).
//
//   bvhv_egl_bench [--size 1024,2048] [--views 12] [--volumes cthead,stent,...|ch2better@2048]
//                  [--data DIR] [--platform device|default|surfaceless]
//                  [--egl-device N] [--intervals K] [--no-dense] [--no-counts]
//                  [--dump DIR] [--interactive 10,30]
//
// EglBenchCommon.h says which file holds what.
#include "EglBenchCommon.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

using namespace bvhv::eglbench;

namespace
{

/// VTK errors printed during the run (a shader that fails to compile only
/// prints one and leaves the image black): the exit code says whether any came.
int vtkErrorCount = 0;

void countError(vtkObject*, unsigned long, void*, void*)
{
  ++vtkErrorCount;
}

/// The exit code of a run that got to its end: 3 when VTK printed errors.
int finish(int rc)
{
  if (vtkErrorCount > 0)
  {
    std::printf("\nFAILED: VTK printed %d error(s) during the run (above); the figures of the "
                "rows they concern are not valid\n",
      vtkErrorCount);
    std::fflush(stdout);
    return rc != 0 ? rc : 3;
  }
  return rc;
}

std::vector<std::string> split(const std::string& s)
{
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
  {
    if (!item.empty())
    {
      out.push_back(item);
    }
  }
  return out;
}

void usage()
{
  std::printf("bvhv_egl_bench [--size 1024,2048] [--views 12] [--volumes a,b,...] [--data DIR]\n"
              "               [--platform device|default|surfaceless] [--egl-device N]\n"
              "               [--intervals K] [--no-dense] [--no-counts] [--dump DIR] [--rectilinear]\n"
              "               [--variants base,r4,k8,g4,e25,sat,fast,noreq,walk,empty,off,r4+g4,...]\n"
              "               [--interactive 10,30] [--sample-distance 0.5]\n"
              "               [--blend composite|mip|minip|average|iso]\n"
              "               [--csv FILE [--csv-only] [--csv-sd 1,0.5,0.25] [--csv-regions 8,16,32,64,128]\n"
              "                [--ref-factor 8]]\n"
              "--dump DIR writes the first view of the stock and the ESS-on image as PNG.\n"
              "--rectilinear runs each volume as a vtkRectilinearGrid (growing spacing) instead.\n"
              "--sample-distance V: the fixed step of the tables, --variants and --rectilinear,\n"
              "V x the smallest spacing (default 0.5).\n"
              "--blend MODE: every mapper's blend mode (iso: one contour at the top of each\n"
              "volume's opacity ramp).\n"
              "--interactive RATES: stock and ours with AutoAdjustSampleDistances on at each\n"
              "frames/s asked (the window's DesiredUpdateRate, as during a camera drag).\n"
              "--csv FILE also runs bvhv_bench.py's sweep and writes its CSV schema (plus FILE's\n"
              "folder/meta.json); --csv-only leaves out the Markdown tables.\n");
}

/// Reads the command line into `o` and checks the volume names; -1 to go
/// on, else the exit code.
int parseArgs(int argc, char* argv[], Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc)
      {
        usage();
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--size")
    {
      o.sizes.clear();
      for (const auto& s : split(next()))
      {
        o.sizes.push_back(std::atoi(s.c_str()));
      }
    }
    else if (a == "--views")
    {
      o.views = std::atoi(next().c_str());
    }
    else if (a == "--volumes")
    {
      o.names = split(next());
    }
    else if (a == "--data")
    {
      o.dataDir = next();
    }
    else if (a == "--platform")
    {
      o.platform = next();
    }
    else if (a == "--egl-device")
    {
      o.eglDevice = std::atoi(next().c_str());
    }
    else if (a == "--intervals")
    {
      o.intervals = std::atoi(next().c_str());
    }
    else if (a == "--no-dense")
    {
      o.dense = false;
    }
    else if (a == "--dump")
    {
      o.dumpDir = next();
    }
    else if (a == "--rectilinear")
    {
      o.rectilinear = true;
    }
    else if (a == "--no-counts")
    {
      o.counts = false;
    }
    else if (a == "--csv")
    {
      o.csvPath = next();
    }
    else if (a == "--variants")
    {
      for (const auto& t : split(next()))
      {
        VariantSpec v;
        if (!parseVariant(t, v))
        {
          std::fprintf(stderr, "unknown variant %s\n", t.c_str());
          return 2;
        }
        o.variants.push_back(v);
      }
    }
    else if (a == "--sample-distance")
    {
      o.sampleDistance = std::atof(next().c_str());
      if (!(o.sampleDistance > 0.0))
      {
        std::fprintf(stderr, "--sample-distance: voxels must be positive\n");
        return 2;
      }
    }
    else if (a == "--blend")
    {
      const std::string name = next();
      o.blend = parseBlend(name);
      if (o.blend < 0)
      {
        std::fprintf(stderr, "--blend: composite, mip, minip, average or iso, got %s\n", name.c_str());
        return 2;
      }
    }
    else if (a == "--interactive")
    {
      for (const auto& x : split(next()))
      {
        const double rate = std::atof(x.c_str());
        if (!(rate > 0.0))
        {
          std::fprintf(stderr, "--interactive: frames per second must be positive, got %s\n", x.c_str());
          return 2;
        }
        o.interactiveRates.push_back(rate);
      }
    }
    else if (a == "--csv-only")
    {
      o.csvOnly = true;
    }
    else if (a == "--csv-sd")
    {
      o.sweep.sds.clear();
      for (const auto& x : split(next()))
      {
        o.sweep.sds.push_back(std::atof(x.c_str()));
      }
    }
    else if (a == "--csv-regions")
    {
      o.sweep.regions.clear();
      for (const auto& x : split(next()))
      {
        o.sweep.regions.push_back(std::atoi(x.c_str()));
      }
    }
    else if (a == "--csv-platform")
    {
      o.sweep.platform = next();
    }
    else if (a == "--ref-factor")
    {
      o.sweep.refFactor = std::max(1.0, std::atof(next().c_str()));
    }
    else
    {
      usage();
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  for (const auto& n : o.names)
  {
    if (!volumeSpecs().count(baseName(n)))
    {
      std::fprintf(stderr, "unknown volume %s\n", n.c_str());
      return 2;
    }
  }
  if (o.sizes.empty() || o.names.empty())
  {
    usage();
    return 2;
  }
  return -1;
}

} // namespace

int main(int argc, char* argv[])
{
  Options o;
  o.dataDir = std::getenv("BVHV_DATA_DIR") ? std::getenv("BVHV_DATA_DIR") : BVHV_DATA_DIR;
  if (const int rc = parseArgs(argc, argv, o); rc >= 0)
  {
    return rc;
  }
  const int maxSize = *std::max_element(o.sizes.begin(), o.sizes.end());
  vtkNew<vtkCallbackCommand> onError;
  onError->SetCallback(countError);
  vtkOutputWindow::GetInstance()->AddObserver(vtkCommand::ErrorEvent, onError);

  Egl egl;
  if (!makeEglContext(egl, o.platform, o.eglDevice, maxSize, maxSize))
  {
    return 1;
  }

  vtkNew<vtkGenericOpenGLRenderWindow> window;
  attachWindow(window, egl, o.sizes.front());
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);

  std::printf("GL_VENDOR: %s\nGL_RENDERER: %s\nGL_VERSION: %s\nGL_SHADING_LANGUAGE_VERSION: %s\n",
    glString(GL_VENDOR), glString(GL_RENDERER), glString(GL_VERSION),
    glString(GL_SHADING_LANGUAGE_VERSION));
  std::fflush(stdout);

  // Load every volume once.
  const std::vector<Loaded> volumes = loadVolumes(o.names, o.dataDir);
  if (volumes.empty())
  {
    std::fprintf(stderr, "no volume could be read from %s\n", o.dataDir.c_str());
    return 1;
  }

  if (o.rectilinear)
  {
    runRectilinear(o, window, renderer, volumes);
    return finish(0);
  }
  if (!o.interactiveRates.empty())
  {
    runInteractive(o, window, renderer, volumes);
    return finish(0);
  }
  if (!o.variants.empty())
  {
    runVariants(o, window, renderer, volumes);
    return finish(0);
  }

  std::vector<double> speedAuto, speedZero;
  runTables(o, window, renderer, volumes, speedAuto, speedZero);
  if (!o.csvPath.empty() && runCsv(o, window, renderer, volumes) != 0)
  {
    return finish(1);
  }
  std::printf("\ngeometric mean speedup over stock (median frame times, every size and volume): "
              "ESS on (exact positions) %.2fx; fast positions %.2fx (%zu cases)\n",
    geomean(speedAuto), geomean(speedZero), speedAuto.size());
  std::printf("GL_RENDERER: %s | GL_VERSION: %s\n", glString(GL_RENDERER), glString(GL_VERSION));

  renderer->RemoveAllViewProps();
  window->Finalize();
  destroyEglContext(egl);
  return finish(0);
}
