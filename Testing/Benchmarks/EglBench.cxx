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
//                  [--dump DIR]
#include "TestVolumes.h"
#include "vtkBVHVolumeMapper.h"

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageInterpolator.h>
#include <vtkImageResize.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkVersion.h>
#include <vtk_glew.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

// ------------------------------------------------------- GLEW shim ----
// Debian's GLEW is a GLX build: glewInit() loads every GL entry point
// (glewContextInit) and then fails in glxewInit() with
// GLEW_ERROR_NO_GLX_DISPLAY, since an EGL context has no GLX display. VTK
// then leaves the window uninitialised and calls glewInit() again on every
// frame (logging "GLEW could not be initialized" and marking the context as
// new each time). This definition, exported from the executable
// (--export-dynamic-symbol=glewInit), comes before libGLEW's in symbol
// lookup: it calls the real one and reports success when the GL part
// succeeded and only the GLX part failed. BVHV_EGL_NO_GLEW_SHIM=1 turns it off.
extern "C" GLenum GLEWAPIENTRY glewInit(void)
{
  using Fn = GLenum (*)();
  static Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "glewInit"));
  if (!real)
  {
    std::fprintf(stderr, "glewInit shim: no libGLEW glewInit (%s)\n", dlerror());
    return GLEW_ERROR_NO_GL_VERSION;
  }
  const GLenum r = real();
  static const bool off = std::getenv("BVHV_EGL_NO_GLEW_SHIM") != nullptr;
  return (r == GLEW_ERROR_NO_GLX_DISPLAY && !off) ? GLenum(GLEW_OK) : r;
}

namespace
{

// ---------------------------------------------------------------- EGL ----

struct Egl
{
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext context = EGL_NO_CONTEXT;
  std::string how;
};

const char* eglErrorName(EGLint e)
{
  switch (e)
  {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return "EGL error";
  }
}

bool fail(const char* what)
{
  const EGLint e = eglGetError();
  std::fprintf(stderr, "EGL: %s failed (%s, 0x%x)\n", what, eglErrorName(e), unsigned(e));
  return false;
}

/// platform: "device" (EGL_EXT_platform_device, device number `device`),
/// "surfaceless" (EGL_MESA_platform_surfaceless), "default" (EGL_DEFAULT_DISPLAY).
bool makeEglContext(Egl& egl, const std::string& platform, int device, int width, int height)
{
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::printf("EGL client extensions: %s\n", clientExt ? clientExt : "(none)");
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
    eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (platform == "device")
  {
    auto queryDevices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto queryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
    if (!queryDevices || !getPlatformDisplay)
    {
      std::fprintf(stderr, "EGL: no eglQueryDevicesEXT / eglGetPlatformDisplayEXT\n");
      return false;
    }
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (!queryDevices(16, devices, &count) || count < 1)
    {
      return fail("eglQueryDevicesEXT");
    }
    for (EGLint i = 0; i < count; ++i)
    {
      const char* ext = queryDeviceString ? queryDeviceString(devices[i], EGL_EXTENSIONS) : nullptr;
      std::printf("EGL device %d: %s\n", int(i), ext ? ext : "(no extensions)");
    }
    if (device >= count)
    {
      std::fprintf(stderr, "EGL: device %d asked for, %d found\n", device, int(count));
      return false;
    }
    egl.display = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[device], nullptr);
    egl.how = "EGL_EXT_platform_device, device " + std::to_string(device) + " of " +
      std::to_string(count);
  }
  else if (platform == "surfaceless")
  {
    if (!getPlatformDisplay)
    {
      std::fprintf(stderr, "EGL: no eglGetPlatformDisplayEXT\n");
      return false;
    }
    egl.display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    egl.how = "EGL_MESA_platform_surfaceless";
  }
  else
  {
    egl.display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    egl.how = "EGL_DEFAULT_DISPLAY";
  }
  if (egl.display == EGL_NO_DISPLAY)
  {
    return fail("getting a display");
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(egl.display, &major, &minor))
  {
    return fail("eglInitialize");
  }
  std::printf("EGL %d.%d, vendor %s, display: %s\n", int(major), int(minor),
    eglQueryString(egl.display, EGL_VENDOR), egl.how.c_str());
  const EGLint configAttribs[] = { EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE, 8,
    EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24,
    EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE };
  EGLConfig config;
  EGLint configs = 0;
  if (!eglChooseConfig(egl.display, configAttribs, &config, 1, &configs) || configs < 1)
  {
    return fail("eglChooseConfig (pbuffer, RGBA8, depth 24, desktop GL)");
  }
  const EGLint pbufferAttribs[] = { EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE };
  egl.surface = eglCreatePbufferSurface(egl.display, config, pbufferAttribs);
  if (egl.surface == EGL_NO_SURFACE)
  {
    return fail("eglCreatePbufferSurface");
  }
  if (!eglBindAPI(EGL_OPENGL_API))
  {
    return fail("eglBindAPI(EGL_OPENGL_API)");
  }
  const EGLint contextAttribs[] = { EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE };
  egl.context = eglCreateContext(egl.display, config, EGL_NO_CONTEXT, contextAttribs);
  if (egl.context == EGL_NO_CONTEXT)
  {
    return fail("eglCreateContext (GL 4.5 core)");
  }
  if (!eglMakeCurrent(egl.display, egl.surface, egl.surface, egl.context))
  {
    return fail("eglMakeCurrent");
  }
  return true;
}

// ------------------------------------------------------------ volumes ----

struct VolumeSpec
{
  const char* file;
  double start, full, alpha; // bench_mapper.py's transfer function
};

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

/// Zero up to `start` (fraction of the scalar range), a ramp to `alpha` at
/// `full`, flat to the top; bench_mapper.py's colours.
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

// -------------------------------------------------------------- bench ----

using Clock = std::chrono::steady_clock;
using Image = std::vector<unsigned char>;

struct Run
{
  double first = 0.0;  // ms
  double median = 0.0; // ms
  double min = 0.0;    // ms
  std::vector<double> times;  // ms, every orbit view
  std::vector<Image> frames; // first view, then every orbit view
};

struct Bench
{
  vtkGenericOpenGLRenderWindow* window;
  vtkRenderer* renderer;
  int size;
  double sampleDistance = 0.5; // voxels (x min spacing)
  /// Called after the last frame of run(), before the volume leaves the
  /// renderer (which releases the mapper's GPU resources).
  std::function<void()> beforeRemove;

  Image pixels()
  {
    vtkNew<vtkUnsignedCharArray> a;
    window->GetRGBACharPixelData(0, 0, size - 1, size - 1, 0, a);
    const unsigned char* p = a->GetPointer(0);
    return Image(p, p + std::size_t(size) * size * 4);
  }

  double renderTimed()
  {
    const auto t = Clock::now();
    window->Render();
    glFinish();
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  }

  /// First frame (the mapper's set-up included), then `views` frames over an
  /// orbit; keepFrames keeps every frame's pixels (else the first only).
  Run run(vtkVolumeMapper* mapper, vtkImageData* image, vtkVolumeProperty* prop, int views,
    bool keepFrames)
  {
    Run r;
    renderer->RemoveAllViewProps();
    mapper->SetInputData(image);
    if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper))
    {
      gpu->SetAutoAdjustSampleDistances(0);
      const double* spacing = image->GetSpacing();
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
    r.first = renderTimed();
    r.frames.push_back(pixels());
    std::vector<double> times;
    for (int v = 0; v < views; ++v)
    {
      cam->Azimuth(360.0 / views);
      renderer->ResetCameraClippingRange();
      times.push_back(renderTimed());
      if (keepFrames)
      {
        r.frames.push_back(pixels());
      }
    }
    if (beforeRemove)
    {
      beforeRemove();
    }
    renderer->RemoveAllViewProps();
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
    return r;
  }

  /// Sum over pixels of a diagnostic count (exact 24-bit integer in RGB), first view.
  long long count(vtkBVHVolumeMapper* m, vtkImageData* image, vtkVolumeProperty* prop, int mode)
  {
    m->SetDiagnosticMode(mode);
    m->SetDiagnosticCounts(true);
    Run r = run(m, image, prop, 0, false);
    m->SetDiagnosticMode(vtkBVHVolumeMapper::DIAGNOSTIC_OFF);
    m->SetDiagnosticCounts(false);
    long long total = 0;
    const Image& px = r.frames.front();
    for (std::size_t i = 0; i < px.size(); i += 4)
    {
      if (px[i + 3])
      {
        total += px[i] + 256LL * px[i + 1] + 65536LL * px[i + 2];
      }
    }
    return total;
  }
};

/// |RGBA byte difference| over every frame: the largest, and how many pixels
/// differ at all, by more than 2, and are covered (alpha > 0) in `b`.
struct Diff
{
  int max = 0;
  long long over0 = 0;
  long long over2 = 0;
  long long covered = 0;
};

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

/// Writes an RGBA image (bottom-up rows, as read back) as PNG.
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

const char* glString(GLenum name)
{
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "(null)";
}

void usage()
{
  std::printf("bvhv_egl_bench [--size 1024,2048] [--views 12] [--volumes a,b,...] [--data DIR]\n"
              "               [--platform device|default|surfaceless] [--egl-device N]\n"
              "               [--intervals K] [--no-dense] [--no-counts] [--dump DIR]\n"
              "               [--variants base,r4,k8,g4,e25,sat,fast,noreq,walk,empty,off,r4+g4,...]\n"
              "               [--csv FILE [--csv-only] [--csv-sd 1,0.5,0.25] [--csv-regions 8,16,32,64,128]\n"
              "                [--ref-factor 8]]\n"
              "--dump DIR writes the first view of the stock and the ESS-on image as PNG.\n"
              "--csv FILE also runs bvhv_bench.py's sweep and writes its CSV schema (plus FILE's\n"
              "folder/meta.json); --csv-only leaves out the Markdown tables.\n");
}

// ------------------------------------------------------ CSV sweep ----
// --csv FILE: the bvhv_bench.py schema (Testing/Benchmarks/bvhv_bench.py,
// FIELDS), so that `bvhv_bench.py --report DIR` turns a GPU run into the same
// tables and plots. Per volume and window: a reference at the finest sample
// distance / refFactor (stock mapper, every view), then the stock mapper at
// each sample distance, vtkBVHVolumeMapper with skipping off (0.5 voxel) and
// on (each sample distance), and the region sizes with both clusterings
// (0.5 voxel). Configurations run one after the other over the orbit (the
// GPU is not shared, unlike the llvmpipe machine). SSIM is left empty (no
// image library here); RMSE / PSNR / max abs are over RGB of every view.

const char* const kCsvFields[] = { "platform", "device", "group", "volume", "dims", "tf", "window",
  "renderer", "config", "ess", "region_req", "region", "clustering", "sd", "isd", "views",
  "error_views", "ref_sd", "first_ms", "median_ms", "p25_ms", "p75_ms", "min_ms", "max_ms", "rmse",
  "psnr", "maxabs", "ssim", "maxdiff_vs_stock", "samples_taken", "samples_useful", "nodes_visited",
  "skipping", "status", "regions", "active", "clusters", "bvh_nodes", "grid_ms",
  "build_activity_ms", "build_clustering_ms", "build_bvh_ms", "build_upload_ms", "edit_frame_ms",
  "edit_activity_ms", "edit_clustering_ms", "edit_bvh_ms", "edit_upload_ms", "edit_reclustered",
  "host_bytes", "gpu_bytes" };

struct CsvRow
{
  std::map<std::string, std::string> v;
  void set(const std::string& k, const std::string& x) { v[k] = x; }
  void set(const std::string& k, double x, int digits = 3)
  {
    char b[64];
    std::snprintf(b, sizeof(b), "%.*f", digits, x);
    v[k] = b;
  }
  void seti(const std::string& k, long long x) { v[k] = std::to_string(x); }
};

std::string csvQuote(const std::string& s)
{
  if (s.find_first_of(",\"\n") == std::string::npos)
  {
    return s;
  }
  std::string q = "\"";
  for (char c : s)
  {
    q += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return q + "\"";
}

void writeCsvRow(FILE* f, const CsvRow& r)
{
  bool firstField = true;
  for (const char* k : kCsvFields)
  {
    auto it = r.v.find(k);
    std::fprintf(f, "%s%s", firstField ? "" : ",", it == r.v.end() ? "" : csvQuote(it->second).c_str());
    firstField = false;
  }
  std::fprintf(f, "\n");
  std::fflush(f);
}

double quantile(std::vector<double> t, double q)
{
  // Python's statistics.quantiles(method="inclusive"), as bvhv_bench.py
  std::sort(t.begin(), t.end());
  if (t.size() < 2)
  {
    return t.empty() ? 0.0 : t.front();
  }
  const double pos = q * double(t.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const std::size_t j = std::min(i + 1, t.size() - 1);
  return t[i] + (pos - double(i)) * (t[j] - t[i]);
}

/// RMSE, PSNR, max |diff| over RGB of every frame.
void imageError(const std::vector<Image>& a, const std::vector<Image>& ref, CsvRow& row)
{
  double se = 0.0;
  long long n = 0;
  int mx = 0;
  for (std::size_t f = 0; f < a.size() && f < ref.size(); ++f)
  {
    for (std::size_t i = 0; i + 3 < a[f].size() && i + 3 < ref[f].size(); i += 4)
    {
      for (int c = 0; c < 3; ++c)
      {
        const int d = int(a[f][i + c]) - int(ref[f][i + c]);
        se += double(d) * d;
        mx = std::max(mx, std::abs(d));
        ++n;
      }
    }
  }
  const double rmse = n ? std::sqrt(se / n) : 0.0;
  row.set("rmse", rmse, 4);
  row.set("psnr", rmse > 0 ? 20.0 * std::log10(255.0 / rmse) : 999.0, 3);
  row.seti("maxabs", mx);
}

int maxDiffRgb(const std::vector<Image>& a, const std::vector<Image>& b)
{
  int mx = 0;
  for (std::size_t f = 0; f < a.size() && f < b.size(); ++f)
  {
    for (std::size_t i = 0; i + 3 < a[f].size() && i + 3 < b[f].size(); i += 4)
    {
      for (int c = 0; c < 3; ++c)
      {
        mx = std::max(mx, std::abs(int(a[f][i + c]) - int(b[f][i + c])));
      }
    }
  }
  return mx;
}

struct CsvCase
{
  std::string name;
  vtkImageData* image;
  vtkVolumeProperty* prop;
  std::string tf; // hide | opaque
  double lo, hi, start, full, alpha;
};

struct CsvSweep
{
  std::vector<double> sds = { 1.0, 0.5, 0.25 };
  std::vector<int> regions = { 8, 16, 32, 64, 128 };
  double refFactor = 8.0;
  std::string device;
  std::string platform = "gpu";
};

void csvSweep(FILE* f, Bench& bench, const CsvCase& c, int views, const CsvSweep& sw, bool counts)
{
  const int size = bench.size;
  int d[3];
  c.image->GetDimensions(d);
  const std::string dims = std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
  const double finest = std::min(0.25, *std::min_element(sw.sds.begin(), sw.sds.end()));
  const double refSd = finest / sw.refFactor;
  auto base = [&](const std::string& group) {
    CsvRow r;
    r.set("platform", sw.platform);
    r.set("device", sw.device);
    r.set("group", group);
    r.set("volume", c.name);
    r.set("dims", dims);
    r.set("tf", c.tf);
    r.seti("window", size);
    r.set("isd", "1.0");
    r.set("ref_sd", refSd, 5);
    return r;
  };
  auto sdName = [](double sd) {
    char b[32];
    std::snprintf(b, sizeof(b), "%g", sd);
    return std::string(b);
  };
  // the reference
  bench.sampleDistance = refSd;
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> refMapper;
  const Run ref = bench.run(refMapper, c.image, c.prop, views, true);
  refMapper->ReleaseGraphicsResources(bench.window);
  std::printf("csv: %s %s %d^2 reference sd %g: first %.1f ms, median %.2f ms\n", c.name.c_str(),
    c.tf.c_str(), size, refSd, ref.first, ref.median);
  std::fflush(stdout);

  auto timing = [&](CsvRow& row, const Run& r) {
    row.seti("views", static_cast<long long>(r.times.size()));
    row.seti("error_views", static_cast<long long>(r.frames.size()));
    row.set("first_ms", r.first);
    row.set("median_ms", r.median);
    row.set("p25_ms", quantile(r.times, 0.25));
    row.set("p75_ms", quantile(r.times, 0.75));
    row.set("min_ms", *std::min_element(r.times.begin(), r.times.end()));
    row.set("max_ms", *std::max_element(r.times.begin(), r.times.end()));
    imageError(r.frames, ref.frames, row);
  };
  auto statsOf = [&](CsvRow& row, vtkBVHVolumeMapper* m) {
    row.seti("skipping", m->GetSkippingActive() ? 1 : 0);
    row.set("status", m->GetSkippingStatus());
    row.seti("host_bytes", m->GetHostMemoryBytes());
    row.seti("gpu_bytes", m->GetGPUMemoryBytes());
    if (m->GetEmptySpaceSkipping() && m->GetNumberOfRegions() > 0)
    {
      row.seti("region", m->GetEffectiveRegionSize()[0]);
      row.seti("regions", m->GetNumberOfRegions());
      row.seti("active", m->GetNumberOfActiveRegions());
      row.seti("clusters", m->GetNumberOfClusters());
      row.seti("bvh_nodes", m->GetNumberOfBVHNodes());
    }
  };
  std::map<double, std::vector<Image>> stockFrames;
  std::map<double, long long> stockSamples;
  // the stock mapper at each sample distance
  for (double sd : sw.sds)
  {
    bench.sampleDistance = sd;
    vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
    const Run r = bench.run(stock, c.image, c.prop, views, true);
    stock->ReleaseGraphicsResources(bench.window);
    stockFrames[sd] = r.frames;
    CsvRow row = base("main");
    row.set("renderer", "stock");
    row.set("config", "stock sd" + sdName(sd));
    row.set("sd", sd, 4);
    timing(row, r);
    row.seti("maxdiff_vs_stock", 0);
    if (counts)
    {
      vtkNew<vtkBVHVolumeMapper> off; // skipping off: the stock shader, counted
      off->SetEmptySpaceSkipping(false);
      stockSamples[sd] = bench.count(off, c.image, c.prop, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES);
      row.seti("samples_taken", stockSamples[sd]);
      off->ReleaseGraphicsResources(bench.window);
    }
    writeCsvRow(f, row);
  }
  // vtkBVHVolumeMapper: skipping off, on (auto region) per sample distance,
  // and the region sizes x clusterings at 0.5 voxel
  struct Cfg
  {
    std::string group;
    bool ess;
    int region;
    int clustering;
    double sd;
  };
  std::vector<Cfg> cfgs;
  cfgs.push_back({ "main", false, 0, vtkBVHVolumeMapper::GREEDY_BOXES, 0.5 });
  for (double sd : sw.sds)
  {
    cfgs.push_back({ "main", true, 0, vtkBVHVolumeMapper::GREEDY_BOXES, sd });
  }
  if (c.tf == "hide")
  {
    for (int rs : sw.regions)
    {
      for (int cl : { int(vtkBVHVolumeMapper::SAT_CUBES), int(vtkBVHVolumeMapper::GREEDY_BOXES) })
      {
        cfgs.push_back({ "region-size", true, rs, cl, 0.5 });
      }
    }
  }
  for (const Cfg& cf : cfgs)
  {
    bench.sampleDistance = cf.sd;
    vtkNew<vtkBVHVolumeMapper> m;
    m->SetEmptySpaceSkipping(cf.ess);
    m->SetRegionSize(cf.region);
    m->SetClusteringMethod(cf.clustering);
    long long gpuBytes = 0;
    bench.beforeRemove = [&]() { gpuBytes = m->GetGPUMemoryBytes(); };
    const Run r = bench.run(m, c.image, c.prop, views, true);
    bench.beforeRemove = nullptr;
    const double build[5] = { m->GetLastRegionGridTime(), m->GetLastActivityTime(),
      m->GetLastClusteringTime(), m->GetLastBVHBuildTime(), m->GetLastUploadTime() };
    CsvRow row = base(cf.group);
    const std::string cl = cf.clustering == vtkBVHVolumeMapper::SAT_CUBES ? "sat" : "greedy";
    row.set("renderer", "bvh");
    row.set("config", cf.ess ? "bvh-on r" + (cf.region ? std::to_string(cf.region) : std::string("auto")) +
          " " + cl + " sd" + sdName(cf.sd)
                             : "bvh-off sd" + sdName(cf.sd));
    row.seti("ess", cf.ess ? 1 : 0);
    row.set("sd", cf.sd, 4);
    if (cf.ess)
    {
      row.seti("region_req", cf.region);
      row.set("clustering", cl);
    }
    timing(row, r);
    auto sf = stockFrames.find(cf.sd);
    if (sf != stockFrames.end())
    {
      row.seti("maxdiff_vs_stock", maxDiffRgb(r.frames, sf->second));
    }
    statsOf(row, m);
    row.seti("gpu_bytes", gpuBytes);
    if (cf.ess && m->GetNumberOfRegions() > 0)
    {
      row.set("grid_ms", build[0]);
      row.set("build_activity_ms", build[1]);
      row.set("build_clustering_ms", build[2]);
      row.set("build_bvh_ms", build[3]);
      row.set("build_upload_ms", build[4]);
    }
    if (counts && (cf.group == "region-size" || cf.region == 0))
    {
      row.seti("samples_taken", bench.count(m, c.image, c.prop, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES));
      if (cf.ess && m->GetSkippingActive())
      {
        row.seti("samples_useful",
          bench.count(m, c.image, c.prop, vtkBVHVolumeMapper::DIAGNOSTIC_USEFUL_SAMPLES));
        row.seti("nodes_visited", bench.count(m, c.image, c.prop, vtkBVHVolumeMapper::DIAGNOSTIC_BVH_NODES));
      }
    }
    if (cf.ess && c.tf == "hide" && m->GetSkippingActive())
    {
      // TF edit: the opacity points move up by 3% of the range (bvhv_bench.py's EDIT_SHIFT)
      vtkPiecewiseFunction* o = c.prop->GetScalarOpacity();
      const double span = c.hi - c.lo;
      const long long passes = m->GetClusteringPasses();
      const long long builds = m->GetBVHBuilds(), uploads = m->GetBVHUploads();
      auto setPoints = [&](double shift) {
        o->RemoveAllPoints();
        o->AddPoint(c.lo, 0.0);
        o->AddPoint(c.lo + (c.start + shift) * span, 0.0);
        o->AddPoint(c.lo + (c.full + shift) * span, c.alpha);
        o->AddPoint(c.hi, c.alpha);
      };
      setPoints(0.03);
      const Run e = bench.run(m, c.image, c.prop, 0, false);
      const bool reclustered = m->GetClusteringPasses() > passes;
      row.set("edit_frame_ms", e.first);
      row.set("edit_activity_ms", m->GetLastActivityTime());
      row.set("edit_clustering_ms", reclustered ? m->GetLastClusteringTime() : 0.0);
      // a pass that did not run keeps its last time: 0 then
      row.set("edit_bvh_ms", m->GetBVHBuilds() > builds ? m->GetLastBVHBuildTime() : 0.0);
      row.set("edit_upload_ms", m->GetBVHUploads() > uploads ? m->GetLastUploadTime() : 0.0);
      row.seti("edit_reclustered", m->GetClusteringPasses() - passes);
      setPoints(0.0);
    }
    m->ReleaseGraphicsResources(bench.window);
    writeCsvRow(f, row);
    std::printf("csv: %s %s %d^2 %s: median %s ms, RMSE %s, max diff vs stock %s\n", c.name.c_str(),
      c.tf.c_str(), size, row.v["config"].c_str(), row.v["median_ms"].c_str(), row.v["rmse"].c_str(),
      row.v["maxdiff_vs_stock"].c_str());
    std::fflush(stdout);
  }
  bench.sampleDistance = 0.5;
}

} // namespace

// ------------------------------------------------------- variants ----
// --variants LIST: stock, then each mapper variant of LIST, one volume and
// window at a time, orbit medians side by side (for design decisions, issue 7).
// A variant is settings joined by '+': base (defaults), off (ESS off), rN
// (RegionSize N), kN (IntervalsPerQuery N), gN (IntervalMergeGap N steps), eN
// (MaxEmptyFraction N/100), sat (SAT cubes), fast (ExactSamplePositions off),
// noreq (InLoopRequery 0), walk (DIAGNOSTIC_WALK_ONLY: walks, then every
// sample), empty (an all-transparent TF; its speedup is against the stock
// mapper on the same TF: the fixed cost of a frame), jN (BVHV_JUMP_MODE=N:
// how exact jumps are coded, see vtkBVHVolumeShaderPass.cxx).
struct VariantSpec
{
  std::string name;
  bool ess = true;
  int region = 0;
  int k = 16;
  double gap = -1.0;
  double emptyFraction = 0.0;
  bool sat = false;
  bool exact = true;
  int requery = -1;
  bool walk = false;
  bool empty = false;
  int jump = -1; // BVHV_JUMP_MODE for this variant (-1: unset)
};

bool parseVariant(const std::string& text, VariantSpec& v)
{
  v = VariantSpec();
  v.name = text;
  std::stringstream in(text);
  std::string t;
  while (std::getline(in, t, '+'))
  {
    const char* num = t.c_str() + 1;
    if (t == "base") {}
    else if (t == "off") { v.ess = false; }
    else if (t == "sat") { v.sat = true; }
    else if (t == "fast") { v.exact = false; }
    else if (t == "noreq") { v.requery = 0; }
    else if (t == "walk") { v.walk = true; }
    else if (t == "empty") { v.empty = true; }
    else if (t.size() > 1 && t[0] == 'j') { v.jump = std::atoi(num); }
    else if (t.size() > 1 && t[0] == 'r') { v.region = std::atoi(num); }
    else if (t.size() > 1 && t[0] == 'k') { v.k = std::atoi(num); }
    else if (t.size() > 1 && t[0] == 'g') { v.gap = std::atof(num); }
    else if (t.size() > 1 && t[0] == 'e') { v.emptyFraction = std::atof(num) / 100.0; }
    else { return false; }
  }
  return true;
}

double geomean(const std::vector<double>& v)
{
  double s = 0.0;
  for (double x : v)
  {
    s += std::log(x);
  }
  return v.empty() ? 0.0 : std::exp(s / v.size());
}

template <class LoadedT>
void variantSweep(Bench& bench, const std::vector<LoadedT>& volumes,
  const std::vector<VariantSpec>& variants, int views, bool counts,
  std::map<std::string, std::vector<double>>& sparseSpeed,
  std::map<std::string, std::vector<double>>& allSpeed)
{
  std::printf("\n### variants, window %d^2, %d views (median ms; speedup = stock median / "
              "variant median; samples and nodes visited: first view, summed)\n\n",
    bench.size, views);
  std::printf("| volume | size | variant | first | median | min | speedup | maxdiff | region | "
              "active | clusters | nodes | samples | nodes visited | rebuild ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  for (const auto& l : volumes)
  {
    double range[2];
    l.image->GetScalarRange(range);
    auto emptyProp = transfer(range[0], range[1], 0.0, 0.0, 0.0);
    vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
    Run ref = bench.run(stock, l.image, l.prop, views, true);
    stock->ReleaseGraphicsResources(bench.window);
    std::printf("| %s | %d | stock | %.1f | %.2f | %.2f | 1.00 | 0 | | | | | | | |\n",
      l.name.c_str(), bench.size, ref.first, ref.median, ref.min);
    Run refEmpty;
    bool haveEmpty = false;
    for (const VariantSpec& v : variants)
    {
      if (v.empty && !haveEmpty)
      {
        vtkNew<vtkOpenGLGPUVolumeRayCastMapper> s2;
        refEmpty = bench.run(s2, l.image, emptyProp, views, true);
        s2->ReleaseGraphicsResources(bench.window);
        std::printf("| %s | %d | stock, empty TF | %.1f | %.2f | %.2f | 1.00 | 0 | | | | | | | |\n",
          l.name.c_str(), bench.size, refEmpty.first, refEmpty.median, refEmpty.min);
        haveEmpty = true;
      }
      vtkVolumeProperty* prop = v.empty ? emptyProp.Get() : l.prop.Get();
      const Run& base = v.empty ? refEmpty : ref;
      if (v.jump >= 0)
      {
        setenv("BVHV_JUMP_MODE", std::to_string(v.jump).c_str(), 1);
      }
      else
      {
        unsetenv("BVHV_JUMP_MODE");
      }
      vtkNew<vtkBVHVolumeMapper> m;
      m->SetEmptySpaceSkipping(v.ess);
      m->SetRegionSize(v.region);
      m->SetIntervalsPerQuery(v.k);
      m->SetIntervalMergeGap(v.gap);
      m->SetMaxEmptyFraction(v.emptyFraction);
      m->SetClusteringMethod(v.sat ? vtkBVHVolumeMapper::SAT_CUBES : vtkBVHVolumeMapper::GREEDY_BOXES);
      m->SetExactSamplePositions(v.exact);
      m->SetInLoopRequery(v.requery);
      m->SetDiagnosticMode(v.walk ? vtkBVHVolumeMapper::DIAGNOSTIC_WALK_ONLY : 0);
      Run r = bench.run(m, l.image, prop, views, true);
      const Diff diff = diffImages(r.frames, base.frames);
      const double speed = base.median / r.median;
      std::string samples, visited;
      if (counts && v.ess && !v.walk && m->GetSkippingActive())
      {
        samples = std::to_string(bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES));
        visited = std::to_string(bench.count(m, l.image, prop, vtkBVHVolumeMapper::DIAGNOSTIC_BVH_NODES));
      }
      std::printf("| %s | %d | %s | %.1f | %.2f | %.2f | %.2f | %d | %d | %.1f%% | %lld | %lld | %s | %s | "
                  "%.2f |\n",
        l.name.c_str(), bench.size, v.name.c_str(), r.first, r.median, r.min, speed, diff.max,
        m->GetEffectiveRegionSize()[0],
        m->GetNumberOfRegions() ? 100.0 * m->GetNumberOfActiveRegions() / m->GetNumberOfRegions() : 0.0,
        (long long)m->GetNumberOfClusters(), (long long)m->GetNumberOfBVHNodes(), samples.c_str(),
        visited.c_str(),
        m->GetLastActivityTime() + m->GetLastClusteringTime() + m->GetLastBVHBuildTime() +
          m->GetLastUploadTime());
      std::fflush(stdout);
      m->ReleaseGraphicsResources(bench.window);
      unsetenv("BVHV_JUMP_MODE");
      const std::string base0 = l.name.substr(0, l.name.find('@'));
      allSpeed[v.name].push_back(speed);
      if (base0 != "ch2better")
      {
        sparseSpeed[v.name].push_back(speed);
      }
    }
  }
}

int main(int argc, char* argv[])
{
  std::vector<int> sizes = { 1024, 2048 };
  int views = 12;
  std::vector<std::string> names = { "cthead", "stent", "frog", "ch2better", "lung1" };
  std::string dataDir = std::getenv("BVHV_DATA_DIR") ? std::getenv("BVHV_DATA_DIR") : BVHV_DATA_DIR;
  std::string platform = "device";
  int eglDevice = 0;
  int intervals = 16;
  bool dense = true;
  bool counts = true;
  std::string dumpDir;
  std::string csvPath;
  bool csvOnly = false;
  CsvSweep sweep;
  std::vector<VariantSpec> variants;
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
      sizes.clear();
      for (const auto& s : split(next()))
      {
        sizes.push_back(std::atoi(s.c_str()));
      }
    }
    else if (a == "--views")
    {
      views = std::atoi(next().c_str());
    }
    else if (a == "--volumes")
    {
      names = split(next());
    }
    else if (a == "--data")
    {
      dataDir = next();
    }
    else if (a == "--platform")
    {
      platform = next();
    }
    else if (a == "--egl-device")
    {
      eglDevice = std::atoi(next().c_str());
    }
    else if (a == "--intervals")
    {
      intervals = std::atoi(next().c_str());
    }
    else if (a == "--no-dense")
    {
      dense = false;
    }
    else if (a == "--dump")
    {
      dumpDir = next();
    }
    else if (a == "--no-counts")
    {
      counts = false;
    }
    else if (a == "--csv")
    {
      csvPath = next();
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
        variants.push_back(v);
      }
    }
    else if (a == "--csv-only")
    {
      csvOnly = true;
    }
    else if (a == "--csv-sd")
    {
      sweep.sds.clear();
      for (const auto& x : split(next()))
      {
        sweep.sds.push_back(std::atof(x.c_str()));
      }
    }
    else if (a == "--csv-regions")
    {
      sweep.regions.clear();
      for (const auto& x : split(next()))
      {
        sweep.regions.push_back(std::atoi(x.c_str()));
      }
    }
    else if (a == "--csv-platform")
    {
      sweep.platform = next();
    }
    else if (a == "--ref-factor")
    {
      sweep.refFactor = std::max(1.0, std::atof(next().c_str()));
    }
    else
    {
      usage();
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  // NAME@N: the volume resampled (trilinear, vtkImageResize) to N^3 voxels.
  auto baseName = [](const std::string& n) { return n.substr(0, n.find('@')); };
  auto resampleTo = [](const std::string& n) {
    const auto at = n.find('@');
    return at == std::string::npos ? 0 : std::atoi(n.c_str() + at + 1);
  };
  for (const auto& n : names)
  {
    if (!volumeSpecs().count(baseName(n)))
    {
      std::fprintf(stderr, "unknown volume %s\n", n.c_str());
      return 2;
    }
  }
  if (sizes.empty() || names.empty())
  {
    usage();
    return 2;
  }
  const int maxSize = *std::max_element(sizes.begin(), sizes.end());

  Egl egl;
  if (!makeEglContext(egl, platform, eglDevice, maxSize, maxSize))
  {
    return 1;
  }

  vtkNew<vtkGenericOpenGLRenderWindow> window;
  // VTK asks the window to make its context current and whether it is: the
  // context is ours, current on this thread for the whole run.
  vtkNew<vtkCallbackCommand> makeCurrent;
  makeCurrent->SetClientData(&egl);
  makeCurrent->SetCallback([](vtkObject*, unsigned long, void* clientData, void*) {
    auto* e = static_cast<Egl*>(clientData);
    if (eglGetCurrentContext() != e->context)
    {
      eglMakeCurrent(e->display, e->surface, e->surface, e->context);
    }
  });
  window->AddObserver(vtkCommand::WindowMakeCurrentEvent, makeCurrent);
  window->SetMultiSamples(0);
  window->SetReadyForRendering(true);
  window->SetIsCurrent(true);
  window->SetSize(sizes.front(), sizes.front());
  window->InitializeFromCurrentContext();
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);

  std::printf("GL_VENDOR: %s\nGL_RENDERER: %s\nGL_VERSION: %s\nGL_SHADING_LANGUAGE_VERSION: %s\n",
    glString(GL_VENDOR), glString(GL_RENDERER), glString(GL_VERSION),
    glString(GL_SHADING_LANGUAGE_VERSION));
  std::fflush(stdout);

  // Load every volume once.
  struct Loaded
  {
    std::string name;
    vtkSmartPointer<vtkImageData> image;
    vtkSmartPointer<vtkVolumeProperty> prop;
    vtkSmartPointer<vtkVolumeProperty> opaque;
  };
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
  if (volumes.empty())
  {
    std::fprintf(stderr, "no volume could be read from %s\n", dataDir.c_str());
    return 1;
  }

  if (!variants.empty())
  {
    std::map<std::string, std::vector<double>> sparseSpeed, allSpeed;
    for (int size : sizes)
    {
      window->SetSize(size, size);
      Bench bench{ window, renderer, size };
      variantSweep(bench, volumes, variants, views, counts, sparseSpeed, allSpeed);
    }
    std::printf("\n### variants: geometric mean of the speedups over every window\n\n"
                "| variant | all volumes | without ch2better |\n|---|---|---|\n");
    for (const VariantSpec& v : variants)
    {
      std::printf("| %s | %.2fx (%zu) | %.2fx (%zu) |\n", v.name.c_str(), geomean(allSpeed[v.name]),
        allSpeed[v.name].size(), geomean(sparseSpeed[v.name]), sparseSpeed[v.name].size());
    }
    std::fflush(stdout);
    return 0;
  }

  bool checkedReadback = false;
  std::vector<double> speedAuto, speedZero;
  for (int size : (csvOnly ? std::vector<int>() : sizes))
  {
    window->SetSize(size, size);
    Bench bench{ window, renderer, size };
    std::printf("\n### window %d^2, %d views, sample distance 0.5 x min spacing, times in ms "
                "(first frame; median and min over the orbit, each frame up to glFinish)\n\n",
      size, views);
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

    std::vector<std::pair<const Loaded*, bool>> cases;
    for (const auto& l : volumes)
    {
      cases.emplace_back(&l, false);
    }
    if (dense)
    {
      cases.emplace_back(&volumes.front(), true);
    }
    for (const auto& c : cases)
    {
      const Loaded& l = *c.first;
      const bool opaque = c.second;
      vtkVolumeProperty* prop = opaque ? l.opaque.Get() : l.prop.Get();
      const std::string label = l.name + (opaque ? " (all opaque)" : "");

      vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
      Run ref = bench.run(stock, l.image, prop, views, true);
      stock->ReleaseGraphicsResources(window);
      std::printf("| %s | %d | stock GPU | %.1f | %.2f | %.2f | 1.00 | 0 | | | | | | | | | | | |\n",
        label.c_str(), size, ref.first, ref.median, ref.min);
      std::fflush(stdout);
      if (!dumpDir.empty())
      {
        writePng(dumpDir + "/" + fileLabel(label) + "_" + std::to_string(size) + "_stock.png",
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

      struct Variant
      {
        const char* name;
        bool ess;
        int requery; // 0 here: the fast-positions variant (ExactSamplePositions off)
      };
      const Variant variants[] = { { "BVH, ESS off", false, -1 },
        { "BVH, ESS on (exact positions)", true, -1 },
        { "BVH, ESS on, fast positions", true, 0 } };
      for (const Variant& v : variants)
      {
        if (opaque && v.requery == 0)
        {
          continue; // skipping turns itself off: same shader as requery auto
        }
        vtkNew<vtkBVHVolumeMapper> m;
        m->SetEmptySpaceSkipping(v.ess);
        m->SetExactSamplePositions(v.requery != 0);
        m->SetIntervalsPerQuery(intervals);
        Run r = bench.run(m, l.image, prop, views, true);
        const Diff diff = diffImages(r.frames, ref.frames);
        if (!dumpDir.empty() && v.ess && v.requery < 0)
        {
          writePng(dumpDir + "/" + fileLabel(label) + "_" + std::to_string(size) + "_bvh.png",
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
        if (counts && v.ess && m->GetSkippingActive() && v.requery < 0)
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
        if (!opaque && v.ess)
        {
          (v.requery < 0 ? speedAuto : speedZero).push_back(speed);
        }
        m->ReleaseGraphicsResources(window);
      }
    }
  }
  if (!csvPath.empty())
  {
    FILE* csv = std::fopen(csvPath.c_str(), "w");
    if (!csv)
    {
      std::fprintf(stderr, "cannot write %s\n", csvPath.c_str());
      return 1;
    }
    bool firstField = true;
    for (const char* k : kCsvFields)
    {
      std::fprintf(csv, "%s%s", firstField ? "" : ",", k);
      firstField = false;
    }
    std::fprintf(csv, "\n");
    sweep.device = glString(GL_RENDERER);
    const auto t0 = Clock::now();
    for (int size : sizes)
    {
      window->SetSize(size, size);
      Bench bench{ window, renderer, size };
      for (const auto& l : volumes)
      {
        const VolumeSpec& spec = volumeSpecs().at(l.name.substr(0, l.name.find('@')));
        double range[2];
        l.image->GetScalarRange(range);
        csvSweep(csv, bench, { l.name, l.image, l.prop, "hide", range[0], range[1], spec.start, spec.full, spec.alpha },
          views, sweep, counts);
      }
      if (dense)
      {
        const auto& l = volumes.front();
        double range[2];
        l.image->GetScalarRange(range);
        csvSweep(csv, bench, { l.name, l.image, l.opaque, "opaque", range[0], range[1], 0.0, 0.0, 0.5 },
          views, sweep, counts);
      }
    }
    std::fclose(csv);
    // meta.json next to the CSV, for bvhv_bench.py --report
    std::string dir = csvPath.find('/') == std::string::npos ? "." : csvPath.substr(0, csvPath.rfind('/'));
    FILE* meta = std::fopen((dir + "/meta.json").c_str(), "w");
    if (meta)
    {
      const std::time_t now = std::time(nullptr);
      char date[64];
      std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
      auto esc = [](std::string x) {
        std::string o;
        for (char ch : x)
        {
          if (ch == '"' || ch == '\\')
          {
            o += '\\';
          }
          o += ch;
        }
        return o;
      };
      std::fprintf(meta,
        "{\"date\": \"%s\", \"mode\": \"bvhv_egl_bench --csv\", \"platform\": \"%s\", \"gl_renderer\": \"%s\", "
        "\"gl_version\": \"%s\", \"device\": \"%s\", \"commit\": \"%s\", \"orbit\": %d, "
        "\"ref_factor\": %g, \"elapsed_s\": %.1f, \"os\": \"EGL, no X\", \"cpu\": \"?\", \"cores\": \"?\", "
        "\"vtk\": \"%s\", \"command\": \"bvhv_egl_bench --csv\", "
        "\"orbit_note\": \"EGL, no X: first frame at azimuth 0, then %d views 360/%d degrees apart (20 degrees "
        "elevation); configurations one after the other over the orbit (not interleaved; the GPU is not shared); "
        "every frame timed up to glFinish(); median and IQR over the views; error over the first frame and every "
        "view; SSIM not computed\"}\n",
        date, sweep.platform.c_str(), esc(glString(GL_RENDERER)).c_str(), esc(glString(GL_VERSION)).c_str(),
        esc(glString(GL_RENDERER)).c_str(), std::getenv("BVHV_COMMIT") ? std::getenv("BVHV_COMMIT") : "?",
        views, sweep.refFactor, std::chrono::duration<double>(Clock::now() - t0).count(),
        vtkVersion::GetVTKVersion(), views, views);
      std::fclose(meta);
    }
    std::printf("csv: wrote %s and %s/meta.json\n", csvPath.c_str(), dir.c_str());
  }
  std::printf("\ngeometric mean speedup over stock (median frame times, every size and volume): "
              "ESS on (exact positions) %.2fx; fast positions %.2fx (%zu cases)\n",
    geomean(speedAuto), geomean(speedZero), speedAuto.size());
  std::printf("GL_RENDERER: %s | GL_VERSION: %s\n", glString(GL_RENDERER), glString(GL_VERSION));

  renderer->RemoveAllViewProps();
  window->Finalize();
  eglMakeCurrent(egl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(egl.display, egl.context);
  eglDestroySurface(egl.display, egl.surface);
  eglTerminate(egl.display);
  return 0;
}
