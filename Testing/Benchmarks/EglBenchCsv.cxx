// SPDX-License-Identifier: BSD-3-Clause
// --csv FILE: the bvhv_bench.py schema (Testing/Benchmarks/bvhv_bench_lib/
// results.py, FIELDS), so that `bvhv_bench.py --report DIR` turns a GPU run into the same
// tables and plots. Per volume and window: a reference at the finest sample
// distance / refFactor (stock mapper, every view), then the stock mapper at
// each sample distance, vtkBVHVolumeMapper with skipping off (0.5 voxel) and
// on (each sample distance), and the region sizes with both clusterings
// (0.5 voxel). Configurations run one after the other over the orbit (the
// GPU is not shared, unlike the llvmpipe machine). SSIM is left empty (no
// image library here); RMSE / PSNR / max abs are over RGB of every view.
#include "EglBenchCommon.h"

#include "vtkBVHVolumeMapper.h"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkPiecewiseFunction.h>
#include <vtkVersion.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <ctime>

namespace bvhv::eglbench
{

namespace
{

const char* const kCsvFields[] = { "platform", "device", "group", "volume", "dims", "tf", "window",
  "renderer", "config", "ess", "region_req", "region", "clustering", "sd", "isd", "views",
  "error_views", "ref_sd", "first_ms", "median_ms", "p25_ms", "p75_ms", "min_ms", "max_ms", "rmse",
  "psnr", "maxabs", "ssim", "maxdiff_vs_stock", "samples_taken", "samples_useful", "nodes_visited",
  "skipping", "status", "regions", "active", "clusters", "bvh_nodes", "grid_ms",
  "build_activity_ms", "build_clustering_ms", "build_bvh_ms", "build_upload_ms", "edit_frame_ms",
  "edit_activity_ms", "edit_clustering_ms", "edit_bvh_ms", "edit_upload_ms", "edit_reclustered",
  "edit_choice_bg", "edit_next_frame_ms", "host_bytes", "gpu_bytes" };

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

/// The TF edit of an ESS row, at the end of its orbit in the same pipeline
/// (the same vtkVolume, camera and window; until 2026-12-22 it was a fresh
/// volume's first frame): the opacity points move up by 3% of the range
/// (bvhv_bench_lib/common.py's EDIT_SHIFT), one frame, the mapper's pass
/// times; the points are put back.
void editFrame(Bench& bench, vtkBVHVolumeMapper* m, const CsvCase& c, CsvRow& row)
{
  vtkPiecewiseFunction* o = c.prop->GetScalarOpacity();
  const double span = c.hi - c.lo;
  const long long passes = m->GetClusteringPasses();
  const long long builds = m->GetBVHBuilds(), uploads = m->GetBVHUploads();
  const long long backgroundBefore = m->GetRegionChoicesInBackground();
  auto setPoints = [&](double shift) {
    o->RemoveAllPoints();
    o->AddPoint(c.lo, 0.0);
    o->AddPoint(c.lo + (c.start + shift) * span, 0.0);
    o->AddPoint(c.lo + (c.full + shift) * span, c.alpha);
    o->AddPoint(c.hi, c.alpha);
  };
  // An edit after a pause, as a user's first one (the cost model keeps its
  // size for the frames of a drag, CostModelEditInterval).
  std::this_thread::sleep_for(std::chrono::duration<double>(m->GetCostModelEditInterval()));
  setPoints(0.03);
  row.set("edit_frame_ms", bench.renderTimed());
  const bool reclustered = m->GetClusteringPasses() > passes;
  row.set("edit_activity_ms", m->GetLastActivityTime());
  row.set("edit_clustering_ms", reclustered ? m->GetLastClusteringTime() : 0.0);
  // a pass that did not run keeps its last time: 0 then
  row.set("edit_bvh_ms", m->GetBVHBuilds() > builds ? m->GetLastBVHBuildTime() : 0.0);
  row.set("edit_upload_ms", m->GetBVHUploads() > uploads ? m->GetLastUploadTime() : 0.0);
  row.seti("edit_reclustered", m->GetClusteringPasses() - passes);
  // The cost model's choice in the background (CostModelInBackground): its
  // size arrives with the next frame, timed once the worker is done.
  const bool background = m->GetRegionChoicesInBackground() > backgroundBefore;
  row.seti("edit_choice_bg", background ? 1 : 0);
  if (background)
  {
    m->WaitForRegionChoice();
    row.set("edit_next_frame_ms", bench.renderTimed());
  }
  setPoints(0.0);
  bench.settle(m); // back to the row's TF: its counts and statistics are its
}

/// What every row of one volume and TF shares: the row's identity, the
/// reference frames its error is against.
struct CsvContext
{
  Bench& bench;
  const CsvCase& c;
  const CsvSweep& sw;
  int views;
  bool counts;
  std::string dims;
  double refSd;
  Run ref;

  CsvRow base(const std::string& group) const
  {
    CsvRow r;
    r.set("platform", sw.platform);
    r.set("device", sw.device);
    r.set("group", group);
    r.set("volume", c.name);
    r.set("dims", dims);
    r.set("tf", c.tf);
    r.seti("window", bench.size);
    r.set("isd", "1.0");
    r.set("ref_sd", refSd, 5);
    return r;
  }

  void timing(CsvRow& row, const Run& r) const
  {
    row.seti("views", static_cast<long long>(r.times.size()));
    row.seti("error_views", static_cast<long long>(r.frames.size()));
    row.set("first_ms", r.first);
    row.set("median_ms", r.median);
    row.set("p25_ms", quantile(r.times, 0.25));
    row.set("p75_ms", quantile(r.times, 0.75));
    row.set("min_ms", *std::min_element(r.times.begin(), r.times.end()));
    row.set("max_ms", *std::max_element(r.times.begin(), r.times.end()));
    imageError(r.frames, ref.frames, row);
  }
};

std::string sdName(double sd)
{
  char b[32];
  std::snprintf(b, sizeof(b), "%g", sd);
  return std::string(b);
}

void mapperStats(CsvRow& row, vtkBVHVolumeMapper* m)
{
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
}

/// The stock mapper's rows, one per sample distance; returns their frames.
std::map<double, std::vector<Image>> stockRows(FILE* f, CsvContext& x)
{
  std::map<double, std::vector<Image>> frames;
  for (double sd : x.sw.sds)
  {
    x.bench.sampleDistance = sd;
    vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
    const Run r = x.bench.run(stock, x.c.image, x.c.prop, x.views, true);
    stock->ReleaseGraphicsResources(x.bench.window);
    frames[sd] = r.frames;
    CsvRow row = x.base("main");
    row.set("renderer", "stock");
    row.set("config", "stock sd" + sdName(sd));
    row.set("sd", sd, 4);
    x.timing(row, r);
    row.seti("maxdiff_vs_stock", 0);
    if (x.counts)
    {
      vtkNew<vtkBVHVolumeMapper> off; // skipping off: the stock shader, counted
      off->SetEmptySpaceSkipping(false);
      row.seti("samples_taken",
        x.bench.count(off, x.c.image, x.c.prop, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES));
      off->ReleaseGraphicsResources(x.bench.window);
    }
    writeCsvRow(f, row);
  }
  return frames;
}

/// One vtkBVHVolumeMapper configuration of the sweep.
struct CsvConfig
{
  std::string group;
  bool ess;
  int region;
  int clustering;
  double sd;
};

/// Skipping off, on (auto region) per sample distance, and the region sizes
/// x clusterings at 0.5 voxel (TF "hide" only).
std::vector<CsvConfig> csvConfigs(const CsvCase& c, const CsvSweep& sw)
{
  std::vector<CsvConfig> cfgs;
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
  return cfgs;
}

/// The exact counts of a row (first view): samples, and with skipping the
/// useful samples and node visits.
void rowCounts(CsvContext& x, const CsvConfig& cf, vtkBVHVolumeMapper* m, CsvRow& row)
{
  Bench& b = x.bench;
  row.seti("samples_taken", b.count(m, x.c.image, x.c.prop, vtkBVHVolumeMapper::DIAGNOSTIC_SAMPLES));
  if (cf.ess && m->GetSkippingActive())
  {
    row.seti("samples_useful",
      b.count(m, x.c.image, x.c.prop, vtkBVHVolumeMapper::DIAGNOSTIC_USEFUL_SAMPLES));
    row.seti("nodes_visited", b.count(m, x.c.image, x.c.prop, vtkBVHVolumeMapper::DIAGNOSTIC_BVH_NODES));
  }
}

/// One configuration's orbit, its TF edit (skipping rows of TF "hide") and
/// its row.
void bvhRow(FILE* f, CsvContext& x, const CsvConfig& cf,
  const std::map<double, std::vector<Image>>& stockFrames)
{
  const CsvCase& c = x.c;
  x.bench.sampleDistance = cf.sd;
  vtkNew<vtkBVHVolumeMapper> m;
  m->SetEmptySpaceSkipping(cf.ess);
  m->SetRegionSize(cf.region);
  m->SetClusteringMethod(cf.clustering);
  long long gpuBytes = 0;
  CsvRow edit;
  x.bench.beforeRemove = [&]() {
    gpuBytes = m->GetGPUMemoryBytes();
    if (cf.ess && c.tf == "hide" && m->GetSkippingActive())
    {
      editFrame(x.bench, m, c, edit);
    }
  };
  const Run r = x.bench.run(m, c.image, c.prop, x.views, true);
  x.bench.beforeRemove = nullptr;
  const double build[5] = { m->GetLastRegionGridTime(), m->GetLastActivityTime(),
    m->GetLastClusteringTime(), m->GetLastBVHBuildTime(), m->GetLastUploadTime() };
  CsvRow row = x.base(cf.group);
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
  x.timing(row, r);
  auto sf = stockFrames.find(cf.sd);
  if (sf != stockFrames.end())
  {
    row.seti("maxdiff_vs_stock", maxDiffRgb(r.frames, sf->second));
  }
  mapperStats(row, m);
  row.seti("gpu_bytes", gpuBytes);
  for (const auto& kv : edit.v)
  {
    row.v[kv.first] = kv.second;
  }
  if (cf.ess && m->GetNumberOfRegions() > 0)
  {
    row.set("grid_ms", build[0]);
    row.set("build_activity_ms", build[1]);
    row.set("build_clustering_ms", build[2]);
    row.set("build_bvh_ms", build[3]);
    row.set("build_upload_ms", build[4]);
  }
  if (x.counts && (cf.group == "region-size" || cf.region == 0))
  {
    rowCounts(x, cf, m, row);
  }
  m->ReleaseGraphicsResources(x.bench.window);
  writeCsvRow(f, row);
  std::printf("csv: %s %s %d^2 %s: median %s ms, RMSE %s, max diff vs stock %s\n", c.name.c_str(),
    c.tf.c_str(), x.bench.size, row.v["config"].c_str(), row.v["median_ms"].c_str(),
    row.v["rmse"].c_str(), row.v["maxdiff_vs_stock"].c_str());
  std::fflush(stdout);
}

/// One volume and TF: the reference (the stock mapper at 1/8
/// of the finest sample distance), the stock rows, then every configuration.
void csvSweep(FILE* f, Bench& bench, const CsvCase& c, int views, const CsvSweep& sw, bool counts)
{
  int d[3];
  c.image->GetDimensions(d);
  const double finest = std::min(0.25, *std::min_element(sw.sds.begin(), sw.sds.end()));
  CsvContext x{ bench, c, sw, views, counts,
    std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]),
    finest / sw.refFactor, Run() };
  bench.sampleDistance = x.refSd;
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> refMapper;
  x.ref = bench.run(refMapper, c.image, c.prop, views, true);
  refMapper->ReleaseGraphicsResources(bench.window);
  std::printf("csv: %s %s %d^2 reference sd %g: first %.1f ms, median %.2f ms\n", c.name.c_str(),
    c.tf.c_str(), bench.size, x.refSd, x.ref.first, x.ref.median);
  std::fflush(stdout);
  const auto stockFrames = stockRows(f, x);
  for (const CsvConfig& cf : csvConfigs(c, sw))
  {
    bvhRow(f, x, cf, stockFrames);
  }
  bench.sampleDistance = 0.5;
}

} // namespace

int runCsv(const Options& o, vtkGenericOpenGLRenderWindow* window, vtkRenderer* renderer,
  const std::vector<Loaded>& volumes)
{
  FILE* csv = std::fopen(o.csvPath.c_str(), "w");
  if (!csv)
  {
    std::fprintf(stderr, "cannot write %s\n", o.csvPath.c_str());
    return 1;
  }
  bool firstField = true;
  for (const char* k : kCsvFields)
  {
    std::fprintf(csv, "%s%s", firstField ? "" : ",", k);
    firstField = false;
  }
  std::fprintf(csv, "\n");
  CsvSweep sweep = o.sweep;
  sweep.device = glString(GL_RENDERER);
  const auto t0 = Clock::now();
  for (int size : o.sizes)
  {
    window->SetSize(size, size);
    Bench bench{ window, renderer, size };
    for (const auto& l : volumes)
    {
      const VolumeSpec& spec = volumeSpecs().at(l.name.substr(0, l.name.find('@')));
      double range[2];
      l.image->GetScalarRange(range);
      csvSweep(csv, bench, { l.name, l.image, l.prop, "hide", range[0], range[1], spec.start, spec.full, spec.alpha },
        o.views, sweep, o.counts);
    }
    if (o.dense)
    {
      const auto& l = volumes.front();
      double range[2];
      l.image->GetScalarRange(range);
      csvSweep(csv, bench, { l.name, l.image, l.opaque, "opaque", range[0], range[1], 0.0, 0.0, 0.5 },
        o.views, sweep, o.counts);
    }
  }
  std::fclose(csv);
  // meta.json next to the CSV, for bvhv_bench.py --report
  std::string dir = o.csvPath.find('/') == std::string::npos ? "." : o.csvPath.substr(0, o.csvPath.rfind('/'));
  FILE* meta = std::fopen((dir + "/meta.json").c_str(), "w");
  if (meta)
  {
    const std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    auto esc = [](std::string x) {
      std::string out;
      for (char ch : x)
      {
        if (ch == '"' || ch == '\\')
        {
          out += '\\';
        }
        out += ch;
      }
      return out;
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
      o.views, sweep.refFactor, std::chrono::duration<double>(Clock::now() - t0).count(),
      vtkVersion::GetVTKVersion(), o.views, o.views);
    std::fclose(meta);
  }
  std::printf("csv: wrote %s and %s/meta.json\n", o.csvPath.c_str(), dir.c_str());
  return 0;
}

} // namespace bvhv::eglbench
