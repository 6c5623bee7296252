// SPDX-License-Identifier: BSD-3-Clause
/// @file EglBenchCommon.h
/// @brief What bvhv_egl_bench's files share (internal to the program): the
/// EGL context, the volumes and their transfer functions, the timed orbit,
/// image differences, the options, and the three kinds of run (Markdown
/// tables, --variants, --csv).
///
/// EglBench.cxx: main and the options; EglBenchContext.cxx: the GLEW shim,
/// the EGL context and the window on it; EglBenchVolumes.cxx: the volumes;
/// EglBenchRun.cxx: the timed orbit and image differences;
/// EglBenchTables.cxx: the default Markdown tables; EglBenchVariants.cxx:
/// --variants (EglBenchVariantSpec.cxx: what its names mean); EglBenchCsv.cxx: --csv; EglBenchRectilinear.cxx: --rectilinear;
/// EglBenchInteractive.cxx: --interactive.
#pragma once

#include <vtkSmartPointer.h>
#include <vtk_glew.h> // GLenum

#include <EGL/egl.h>

#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <vector>

class vtkBVHVolumeMapper;
class vtkGenericOpenGLRenderWindow;
class vtkDataSet;
class vtkImageData;
class vtkRenderer;
class vtkVolumeMapper;
class vtkVolumeProperty;

namespace bvhv::eglbench
{

// ------------------------------------------------ EglBenchContext.cxx ----

struct Egl
{
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext context = EGL_NO_CONTEXT;
  std::string how;
};

/// platform: "device" (EGL_EXT_platform_device, device number `device`),
/// "surfaceless" (EGL_MESA_platform_surfaceless), "default" (EGL_DEFAULT_DISPLAY).
bool makeEglContext(Egl& egl, const std::string& platform, int device, int width, int height);

/// Hands egl's context (current on this thread for the whole run) to
/// `window`, `size` x `size` pixels.
void attachWindow(vtkGenericOpenGLRenderWindow* window, Egl& egl, int size);

void destroyEglContext(Egl& egl);

/// glGetString, "(null)" for none.
const char* glString(GLenum name);

// ------------------------------------------------ EglBenchVolumes.cxx ----

struct VolumeSpec
{
  const char* file;
  double start, full, alpha; // bench_mapper.py's transfer function
};

const std::map<std::string, VolumeSpec>& volumeSpecs();

/// Zero up to `start` (fraction of the scalar range), a ramp to `alpha` at
/// `full`, flat to the top; bench_mapper.py's colours.
vtkSmartPointer<vtkVolumeProperty> transfer(
  double lo, double hi, double start, double full, double alpha);

/// NAME@N: the volume NAME resampled (trilinear, vtkImageResize) to N^3 voxels.
std::string baseName(const std::string& n);
/// N of NAME@N, 0 without '@'.
int resampleTo(const std::string& n);

/// A volume read once, with its transfer function and an all-opaque one.
struct Loaded
{
  std::string name;
  vtkSmartPointer<vtkImageData> image;
  vtkSmartPointer<vtkVolumeProperty> prop;
  vtkSmartPointer<vtkVolumeProperty> opaque;
};

/// Reads every named volume from `dataDir` (NAME@N resampled), printing a
/// line per volume; one that cannot be read is skipped with a message.
std::vector<Loaded> loadVolumes(const std::vector<std::string>& names, const std::string& dataDir);

// ---------------------------------------------------- EglBenchRun.cxx ----

using Clock = std::chrono::steady_clock;
using Image = std::vector<unsigned char>;

struct Run
{
  double first = 0.0;  // ms
  double median = 0.0; // ms
  double min = 0.0;    // ms
  std::vector<double> times;  // ms, every orbit view
  double submitMedian = 0.0;  // ms: Render() alone (before glFinish), orbit views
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
  std::function<void()> beforeRemove = {};
  /// Frames per second the window asks for (vtkRenderWindow::
  /// SetDesiredUpdateRate) with the mapper's AutoAdjustSampleDistances on,
  /// as an interactor does while the camera moves; 0: auto-adjust off (the
  /// fixed sample distance above).
  double desiredRate = 0.0;
  /// Frames rendered at the first view after the first frame and before
  /// the orbit, untimed (the reduction factor settling).
  int warmup = 0;
  /// Called after each orbit frame is timed.
  std::function<void()> afterFrame = {};
  /// vtkVolumeMapper::BlendModes value set on every mapper run() draws
  /// (--blend); with ISOSURFACE_BLEND the property's contour value is set
  /// to isoValue(prop) for the run and removed after it.
  int blend = 0;

  Image pixels();

  double renderTimed();
  /// The last renderTimed()'s Render() alone, before glFinish (ms): the
  /// host's part of the frame up to the commands' hand-over.
  double lastSubmit = 0.0;

  /// After a TF edit is put back: the frame with the TF, the frame after it
  /// (the cost model keeps the edit's size on the first, CostModelEditInterval,
  /// and chooses on the next, maybe in the background), and once that choice
  /// is done one more, so the mapper's size and statistics are the TF's.
  void settle(vtkBVHVolumeMapper* m);

  /// First frame (the mapper's set-up included), then `views` frames over an
  /// orbit; keepFrames keeps every frame's pixels (else the first only).
  /// `data`: a vtkImageData or vtkRectilinearGrid (the sample distance is
  /// sampleDistance x its smallest spacing; a grid's mean spacing per axis).
  Run run(vtkVolumeMapper* mapper, vtkDataSet* data, vtkVolumeProperty* prop, int views,
    bool keepFrames);

  /// Sum over pixels of a diagnostic count (exact 24-bit integer in RGB), first view.
  long long count(vtkBVHVolumeMapper* m, vtkDataSet* data, vtkVolumeProperty* prop, int mode);
  /// The last count() as a SIMD group would pay it if each of its lanes ran
  /// the counted work in one loop (the sum over 8x4-pixel tiles, 32 lanes,
  /// NVIDIA's fragment warp, assumed, of the tile's drawn pixels times its
  /// largest count), over the count itself: how much the lanes' counts
  /// differ (1 = not at all; 0 when the count is 0).
  double lastTileRatio = 0.0;
  /// The last count()'s frame (RGBA, a 24-bit count in RGB where alpha > 0).
  Image lastCounts = {};
};

/// Where the node visits of rays that enter no interval go, from a
/// DIAGNOSTIC_BVH_NODES and a DIAGNOSTIC_INTERVALS frame of the same view:
/// the drawn pixels with no interval, their share of the visits, and the
/// share in 8x4-pixel tiles (NVIDIA's 32-lane fragment group, assumed) where
/// no drawn pixel enters one: what a pass that knew those pixels beforehand
/// (a raster of the boxes) could leave out whole.
struct EmptyRays
{
  double pixels = 0.0; // fraction of the drawn pixels
  double visits = 0.0; // fraction of the visits
  double tileVisits = 0.0;
};
EmptyRays emptyRays(const Image& nodes, const Image& intervals, int size);

/// |RGBA byte difference| over every frame: the largest, and how many pixels
/// differ at all, by more than 2, and are covered (alpha > 0) in `b`.
struct Diff
{
  int max = 0;
  long long over0 = 0;
  long long over2 = 0;
  long long covered = 0;
};

Diff diffImages(const std::vector<Image>& a, const std::vector<Image>& b);

/// Writes an RGBA image (bottom-up rows, as read back) as PNG.
void writePng(const std::string& path, const Image& px, int size);

/// `s` with every character but letters and digits made '_'.
std::string fileLabel(std::string s);

// ----------------------------------------------- EglBenchVariants.cxx ----

/// One --variants entry (its names: EglBenchVariantSpec.cxx).
struct VariantSpec
{
  std::string name;
  bool ess = true;
  int region = 0;
  int k = 16;
  double gap = -1.0;
  double emptyFraction = 0.0;
  bool sat = false;
  bool tight = true; // TightBoxes (the mapper's default)
  bool exact = true;
  int requery = -1;
  bool walk = false;
  bool empty = false;
  bool edit = false; // one TF edit after the orbit, its rebuild printed
  bool drag = false; // a TF drag after the orbit: consecutive edits, one frame each
  double editInterval = -1.0; // CostModelEditInterval in s (-1: the default)
  bool foreground = false;    // fg: CostModelInBackground off (the choice on the edit's frame)
  int jump = -1; // BVHV_JUMP_MODE for this variant (-1: unset)
  int layout = -1; // BVHV_NODE_LAYOUT for this variant (-1: unset)
  int queryEnd = -1; // BVHV_QUERY_END for this variant (-1: unset)
  bool viewOrder = false; // BVHV_VIEW_ORDER=1
  int coverage = -1; // BVHV_COVERAGE (-1: unset, the default: off)
  int lean = -1; // BVHV_WALK_LEAN (-1: unset, the lean walk)
  int fma = -1;  // BVHV_SLAB_FMA (-1: unset, the reference planes)
  int fsExit = -1; // BVHV_FS_EXIT (-1: unset, the whole shader)
  int nextInLoop = -1; // BVHV_NEXT_IN_LOOP (-1: unset, the loop around VTK's)
  int costModel = -1; // RegionSizeByCost (-1: the default, on for hardware GL)
  double nodeWeight = -1.0; // CostModelNodeWeight (-1: the default, per GL)
  bool vtkSmp = false; // Threading THREADING_VTK_SMP (the default is AUTO)
  double collapse = -1.0; // BVHV_COLLAPSE (-1: unset, the default 0.6; 1: binary)
};

/// --blend NAME: composite, mip, minip, average, iso (the vtkVolumeMapper
/// blend mode), -1 for an unknown name.
int parseBlend(const std::string& name);
/// The blend mode's name as --blend takes it.
const char* blendName(int blend);
/// --blend iso's contour value: the lowest scalar at which the property's
/// scalar opacity reaches its largest value (bench_mapper.py's ramp top).
double isoValue(vtkVolumeProperty* prop);

/// false for an unknown setting (EglBenchVariantSpec.cxx).
bool parseVariant(const std::string& text, VariantSpec& v);

double geomean(const std::vector<double>& v);

// ---------------------------------------------------- EglBenchCsv.cxx ----

/// --csv-sd, --csv-regions, --ref-factor, --csv-platform.
struct CsvSweep
{
  std::vector<double> sds = { 1.0, 0.5, 0.25 };
  std::vector<int> regions = { 8, 16, 32, 64, 128 };
  double refFactor = 8.0;
  std::string device;
  std::string platform = "gpu";
};

// -------------------------------------------------------- EglBench.cxx ----

/// The command line (EglBench.cxx: usage()).
struct Options
{
  std::vector<int> sizes = { 1024, 2048 };
  int views = 12;
  std::vector<std::string> names = { "cthead", "stent", "frog", "ch2better", "lung1" };
  std::string dataDir;
  std::string platform = "device";
  int eglDevice = 0;
  int intervals = 16;
  double sampleDistance = 0.5; // --sample-distance: voxels (x min spacing), fixed-step runs
  int blend = 0; // --blend: vtkVolumeMapper::BlendModes (0: composite)
  bool dense = true;
  bool counts = true;
  std::string dumpDir;
  std::string csvPath;
  bool csvOnly = false;
  bool rectilinear = false;
  CsvSweep sweep;
  std::vector<VariantSpec> variants;
  std::vector<double> interactiveRates; // --interactive: frames per second asked
};

// ----------------------------------------------------- the three runs ----

/// The default run (EglBenchTables.cxx), unless --csv-only: per window size a
/// Markdown table, stock against vtkBVHVolumeMapper with skipping off / on /
/// on with fast positions; appends the ESS-on speedups (exact positions, fast
/// positions) of the sparse cases.
void runTables(const Options& o, vtkGenericOpenGLRenderWindow* window, vtkRenderer* renderer,
  const std::vector<Loaded>& volumes, std::vector<double>& speedAuto,
  std::vector<double>& speedZero);

/// --variants (EglBenchVariants.cxx): a table per window size, then the
/// geometric means of the speedups.
void runVariants(const Options& o, vtkGenericOpenGLRenderWindow* window, vtkRenderer* renderer,
  const std::vector<Loaded>& volumes);

/// --rectilinear (EglBenchRectilinear.cxx): each volume on a vtkRectilinearGrid
/// with growing spacing, per window size stock against ours with every sample
/// taken (the same shader: the lookup alone) and ESS on; times and image
/// differences.
void runRectilinear(const Options& o, vtkGenericOpenGLRenderWindow* window,
  vtkRenderer* renderer, const std::vector<Loaded>& volumes);

/// --interactive RATES (EglBenchInteractive.cxx): per window size, rate and
/// volume, the stock mapper and ours with AutoAdjustSampleDistances on and
/// the window's DesiredUpdateRate at the rate (what a camera drag gets):
/// frame times, VTK's reduction factor per frame, and the image difference
/// over the frames where both mappers took the same factor.
void runInteractive(const Options& o, vtkGenericOpenGLRenderWindow* window,
  vtkRenderer* renderer, const std::vector<Loaded>& volumes);

/// --csv (EglBenchCsv.cxx): the sweep into o.csvPath and meta.json beside it;
/// 0, or 1 when the CSV cannot be written.
int runCsv(const Options& o, vtkGenericOpenGLRenderWindow* window, vtkRenderer* renderer,
  const std::vector<Loaded>& volumes);

} // namespace bvhv::eglbench
