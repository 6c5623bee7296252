// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeCostModel.h"

#include "vtkBVHVolumeActivity.h"
#include "vtkBVHVolumeMapper.h"
#include "vtkBVHVolumeNodeTextures.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <thread>

namespace bvhv
{
namespace rendering
{

namespace
{
// VTK's opacity tables have at least this many entries (vtkOpenGLVolumeLookupTable).
constexpr int kShownEntries = 1024;

/// Display points (x, y, depth) to the image's continuous index space: what
/// vtkRenderer::DisplayToWorld gives, then the volume's inverse matrix and the
/// image's index transform. DisplayToWorld inverts the camera's composite
/// projection matrix at every call (about 35% of a cost-model pass over 4096
/// rays); here the inverse is taken once per pass and applied as
/// vtkRenderer::ViewToWorld applies it.
class DisplayToIndex
{
public:
  DisplayToIndex(vtkRenderer* ren, vtkMatrix4x4* toLocal, vtkImageData* input)
    : Ren(ren)
    , ToLocal(toLocal)
    , Input(input)
  {
    vtkCamera* camera = ren->GetActiveCamera();
    vtkMatrix4x4* projection =
      camera->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), 0, 1);
    vtkMatrix4x4::Invert(*projection->Element, this->ViewToWorld);
  }

  glm::dvec3 operator()(double x, double y, double depth) const
  {
    this->Ren->SetDisplayPoint(x, y, depth);
    this->Ren->DisplayToView();
    double v[3];
    this->Ren->GetViewPoint(v);
    double w[4] = { v[0], v[1], v[2], 1.0 };
    vtkMatrix4x4::MultiplyPoint(this->ViewToWorld, w, w);
    const double world[4] = { w[0] / w[3], w[1] / w[3], w[2] / w[3], 1.0 };
    double local[4];
    this->ToLocal->MultiplyPoint(world, local);
    const double p[3] = { local[0] / local[3], local[1] / local[3], local[2] / local[3] };
    double ijk[3];
    this->Input->TransformPhysicalPointToContinuousIndex(p, ijk);
    return glm::dvec3(ijk[0], ijk[1], ijk[2]);
  }

private:
  vtkRenderer* Ren;
  vtkMatrix4x4* ToLocal;
  vtkImageData* Input;
  double ViewToWorld[16];
};

/// The physical (local) point of a continuous index.
glm::dvec3 indexToLocal(vtkImageData* input, glm::dvec3 ijk)
{
  const double in[3] = { ijk.x, ijk.y, ijk.z };
  double p[3];
  input->TransformContinuousIndexToPhysicalPoint(in, p);
  return glm::dvec3(p[0], p[1], p[2]);
}
} // namespace

std::vector<CostRay> costRays(vtkRenderer* ren, vtkVolume* vol, vtkImageData* input,
  glm::ivec3 dims, double sampleDistance, int n)
{
  std::vector<CostRay> rays;
  if (!ren || !vol || !input || n < 1 || !(sampleDistance > 0.0))
  {
    return rays;
  }
  vtkNew<vtkMatrix4x4> toLocal;
  vtkMatrix4x4::Invert(vol->GetMatrix(), toLocal);
  const int* size = ren->GetSize();
  const int* origin = ren->GetOrigin();
  const glm::vec3 hi = glm::vec3(dims - 1);
  rays.reserve(std::size_t(n) * n);
  const DisplayToIndex displayToIndex(ren, toLocal, input);
  for (int py = 0; py < n; ++py)
  {
    for (int px = 0; px < n; ++px)
    {
      const double x = origin[0] + (px + 0.5) * size[0] / n;
      const double y = origin[1] + (py + 0.5) * size[1] / n;
      const glm::dvec3 a = displayToIndex(x, y, 0.0);
      const glm::dvec3 b = displayToIndex(x, y, 1.0);
      // One sample step in index space: sampleDistance along the ray in local units.
      const glm::dvec3 la = indexToLocal(input, a), lb = indexToLocal(input, b);
      const double length = glm::length(lb - la);
      if (!(length > 0.0) || !std::isfinite(length))
      {
        continue;
      }
      const glm::dvec3 step = (b - a) * (sampleDistance / length);
      Ray ray{ glm::vec3(a), glm::vec3(step) };
      Interval box;
      if (!intersectBox(ray, glm::vec3(0.0f), hi, 0.0f, 3.0e38f, box))
      {
        continue;
      }
      CostRay r;
      r.ray.origin = glm::vec3(a + double(box.enter) * step);
      r.ray.direction = glm::vec3(step);
      r.last = std::floor(box.exit - box.enter);
      r.end = r.last;
      rays.push_back(r);
    }
  }
  return rays;
}

OpacityTable shownOpacity(
  vtkVolumeProperty* property, const ActivityParams& params, int transfer, double sampleDistance)
{
  const OpacityTable& range = params.transfers[static_cast<std::size_t>(transfer)].opacity;
  OpacityTable t;
  t.rangeMin = range.rangeMin;
  t.rangeMax = range.rangeMax;
  t.values.assign(kShownEntries, 0.0f);
  vtkPiecewiseFunction* f = property->GetScalarOpacity(transfer);
  if (!f || f->GetSize() < 1 || !(t.rangeMax > t.rangeMin))
  {
    return t;
  }
  std::vector<double> values(kShownEntries);
  f->GetTable(t.rangeMin, t.rangeMax, kShownEntries, values.data());
  const double unit = property->GetScalarOpacityUnitDistance(transfer);
  const double exponent = unit > 0.0 ? sampleDistance / unit : 1.0;
  for (int i = 0; i < kShownEntries; ++i)
  {
    const double a = std::clamp(values[i], 0.0, 1.0);
    t.values[i] = static_cast<float>(1.0 - std::pow(1.0 - a, exponent));
  }
  return t;
}

SkipLoopConfig skipLoopConfig(
  vtkBVHVolumeMapper* m, const ActivityParams& params, bool softwareGL)
{
  SkipLoopConfig loop;
  loop.k = m->GetIntervalsPerQuery();
  const double gap = m->GetIntervalMergeGap() < 0.0 ? 1.0 : m->GetIntervalMergeGap();
  const bool iso = params.blend == BlendMode::Isosurface;
  loop.padSteps = iso ? static_cast<float>(std::max<std::size_t>(1, params.isoValues.size())) : 0.f;
  loop.mergeGap = static_cast<float>(gap) + 2.0f * loop.padSteps;
  loop.inLoopRequery = m->GetInLoopRequery() < 0 ? !softwareGL : m->GetInLoopRequery() > 0;
  return loop;
}

namespace
{
/// The cost model's settings: the mapper's clustering and the shader's loop.
RegionChoiceConfig choiceConfig(vtkBVHVolumeMapper* m, vtkVolumeProperty* prop,
  const VolumeView& view, const ActivityParams& params, bool softwareGL)
{
  RegionChoiceConfig config;
  // Negative: the weight fitted for this class of GL (the header's comment).
  config.nodeWeight = m->GetCostModelNodeWeight() >= 0.0 ? m->GetCostModelNodeWeight()
    : (softwareGL ? kNodeWeightSoftwareGL : kNodeWeightHardwareGL);
  config.tightBoxes = m->GetTightBoxes();
  config.apron = needsGradients(prop, view.components) ? 2 : 1;
  config.clustering.method = m->GetClusteringMethod() == vtkBVHVolumeMapper::SAT_CUBES
    ? ClusteringMethod::SatCubes
    : ClusteringMethod::GreedyBoxes;
  config.clustering.maxEmptyFraction = m->GetMaxEmptyFraction();
  config.clustering.collapseAreaRatio = treeCollapseRatio();
  config.loop = skipLoopConfig(m, params, softwareGL);
  return config;
}

/// Test hook: BVHV_COST_MODEL_WORKER_DELAY_MS (milliseconds, default 0)
/// makes each background choice sleep first, so that a test's next frames
/// find it running (Lifecycle.BackgroundRegionChoices...). Read per choice.
int workerDelayMs()
{
  const char* v = std::getenv("BVHV_COST_MODEL_WORKER_DELAY_MS");
  return v ? std::max(0, std::min(10000, std::atoi(v))) : 0;
}

/// The choice's inputs other than the opacity and the step, as a key.
std::string settingsKey(const VolumeView& view, const RegionChoiceConfig& config)
{
  std::ostringstream k;
  k.precision(17);
  k << "|d" << view.dims.x << "," << view.dims.y << "," << view.dims.z << "|a" << config.apron
    << "|c" << int(config.clustering.method) << "|e" << config.clustering.maxEmptyFraction << "|l"
    << config.clustering.collapseAreaRatio << "|t"
    << config.tightBoxes << "|w" << config.nodeWeight << "|k" << config.loop.k << "|g"
    << config.loop.mergeGap << "|r" << config.loop.inLoopRequery;
  return k.str();
}

/// The sample distance as a key. Like the opacity it changes neither the
/// candidates' grids nor their activity (only the rays' samples and the
/// shown opacity), so a new step is chosen for as a TF edit is: in the
/// background, and not on every frame of a drag (VTK's auto-adjusted step
/// changes with the reduction factor while the camera moves).
std::string stepKey(double sampleDistance)
{
  std::ostringstream k;
  k.precision(17);
  k << "|s" << sampleDistance;
  return k.str();
}

} // namespace

void RegionSizeCost::clear()
{
  this->wait();
  this->Pending = std::future<Result>();
  this->Reading = nullptr;
  this->Chooser.reset();
  this->Key.clear();
  this->StepKey.clear();
  this->RestKey.clear();
  this->PendingKey.clear();
  this->Data = nullptr;
  this->Chosen = 0;
}

void RegionSizeCost::wait() const
{
  if (this->Pending.valid())
  {
    this->Pending.wait();
  }
}

void RegionSizeCost::Take()
{
  if (!this->Pending.valid())
  {
    return;
  }
  this->Pending.wait();
  this->Reading = nullptr; // the worker is done with the voxels
  Result r = this->Pending.get(); // rethrows what the worker threw
  this->Bytes = r.bytes;
  this->Apply(r.choice, r.key, r.step, r.rest, r.perRay, r.ms, r.done);
}

void RegionSizeCost::Apply(const RegionChoice& choice, const std::string& full,
  const std::string& step, const std::string& rest, double perRay, double ms,
  std::chrono::steady_clock::time_point done)
{
  this->Chosen = choice.size;
  this->Key = full;
  this->StepKey = step;
  this->RestKey = rest;
  this->Last = Stats();
  for (const auto& c : choice.candidates)
  {
    if (c.size == choice.size)
    {
      this->Last.samples = c.counts.samples * perRay;
      this->Last.nodes = c.counts.nodes * perRay;
    }
  }
  this->Last.everySample = choice.everySample * perRay;
  this->Last.ms = ms;
  this->ChoiceClock = done;
}

bool RegionSizeCost::KeepDuringDrag(
  const std::string& full, const std::string& rest, vtkDataArray* scalars, double editInterval)
{
  // Only the opacity changed since the last choice, and since the frame
  // before (a TF being dragged), less than editInterval seconds after that
  // choice: keep its size (the image is the same for any size); the first
  // frame whose opacity is the frame before's chooses.
  const bool sameData = this->Data == scalars && this->DataTime == scalars->GetMTime();
  const double since =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - this->ChoiceClock).count();
  if (this->Chosen > 0 && sameData && rest == this->RestKey && editInterval > 0.0 &&
    full != this->PendingKey && since < editInterval)
  {
    this->PendingKey = full;
    ++this->Deferred;
    return true;
  }
  this->PendingKey.clear();
  return false;
}

const RegionGrid* RegionSizeCost::grid(vtkDataArray* scalars, int gridSize, int apron) const
{
  this->wait();
  return scalars && this->Data == scalars && this->DataTime == scalars->GetMTime()
    ? this->Chooser.grid(gridSize, apron)
    : nullptr;
}

const EmptySpaceSkipper* RegionSizeCost::chosenState(
  vtkDataArray* scalars, const std::string& key, int gridSize, int apron) const
{
  // A background choice, running or done and not taken, has changed (or is
  // changing) the candidates for an opacity this->Key does not name yet.
  const bool current = !this->Pending.valid() && this->Chosen > 0 && scalars &&
    this->Data == scalars && this->DataTime == scalars->GetMTime() &&
    this->Key == key + this->StepKey + this->RestKey;
  return current ? this->Chooser.skipper(gridSize, apron) : nullptr;
}

int RegionSizeCost::choose(vtkBVHVolumeMapper* mapper, vtkRenderer* ren, vtkVolume* vol,
  vtkImageData* input, const VolumeView& view, vtkDataArray* scalars, const ActivityParams& frame,
  const std::string& key, double sampleDistance, bool softwareGL, double editInterval,
  bool background)
{
  vtkVolumeProperty* prop = vol->GetProperty();
  const RegionChoiceConfig config = choiceConfig(mapper, prop, view, frame, softwareGL);
  // What the choice depends on besides the opacity (`key`) and the step: a
  // change in it chooses at once, even during a drag.
  const std::string rest = settingsKey(view, config);
  const std::string step = stepKey(sampleDistance);
  const std::string full = key + step + rest;
  const bool sameData = this->Data == scalars && this->DataTime == scalars->GetMTime();
  if (this->Pending.valid())
  {
    // A background choice: taken once done; until then only the opacity
    // may have changed (anything else waits for it and chooses at once).
    const bool done =
      this->Pending.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
    if (!done && sameData && rest == this->PendingRest)
    {
      if (full != this->Key)
      {
        ++this->Deferred;
      }
      return this->Chosen;
    }
    this->Take();
  }
  if (full == this->Key)
  {
    this->PendingKey.clear();
    return this->Chosen;
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (this->KeepDuringDrag(full, rest, scalars, editInterval))
  {
    return this->Chosen;
  }
  // Only the opacity is new since the last choice: its candidates (grids,
  // fixed by the data and the settings) are all held, so a worker reads
  // them, the rays, the tables and the voxels and writes nothing but the
  // candidates' activity, boxes and BVHs, which only the chooser reads.
  const bool inBackground = background && this->Chosen > 0 && sameData && rest == this->RestKey;
  if (!sameData)
  {
    this->Chooser.reset(); // per volume: the candidates' grids
    this->Data = scalars;
    this->DataTime = scalars->GetMTime();
  }
  std::vector<CostRay> rays = costRays(ren, vol, input, view.dims, sampleDistance, kRays);
  if (rays.empty())
  {
    return 0; // the volume is not in view: choose when it is
  }
  for (const CostRay& r : rays)
  {
    if (!(r.last <= kMaxCostSteps))
    {
      if (!this->WarnedLong)
      {
        vtkWarningWithObjectMacro(mapper, << "RegionSizeByCost: rays of more than "
                                          << kMaxCostSteps << " samples (the sample distance is "
                                          << "small for the volume); the automatic region size is used.");
        this->WarnedLong = true;
      }
      this->Key = full;
      this->Chosen = 0;
      return 0;
    }
  }
  ActivityParams params = frame;
  fillOpacityTables(prop, params);
  // Composite rays stop where the opacity saturates; the other modes take
  // every sample to the end of the volume.
  const bool terminates = params.blend == BlendMode::Composite && view.components == 1;
  OpacityTable shown = terminates ? shownOpacity(prop, params, 0, sampleDistance) : OpacityTable();
  const int* viewport = ren->GetSize();
  const double perRay = double(viewport[0]) * viewport[1] / (double(kRays) * kRays);
  // With a table, the chooser sets the ends, marching inside the finest
  // candidate's boxes only (the same ends as a full march, a fraction of it).
  auto run = [this, view, config, terminates](ActivityParams& p, std::vector<CostRay>& r,
               const OpacityTable& table) {
    if (!terminates)
    {
      computeRayEnds(view, nullptr, r, this->Parallel); // every ray to its last step
    }
    return this->Chooser.choose(view, p, r, config, terminates ? &table : nullptr);
  };
  if (inBackground)
  {
    this->Reading = scalars; // the worker reads its voxels (the rays' ends)
    this->PendingRest = rest;
    this->Bytes = this->Chooser.memoryBytes();
    ++this->Choices;
    ++this->BackgroundChoices;
    const double setup = std::chrono::duration<double, std::milli>(
      std::chrono::steady_clock::now() - t0).count();
    const int delayMs = workerDelayMs();
    this->Pending = std::async(std::launch::async,
      [this, run, params = std::move(params), rays = std::move(rays), shown = std::move(shown),
        full, step, rest, perRay, setup, delayMs]() mutable {
        const auto w0 = std::chrono::steady_clock::now();
        if (delayMs > 0)
        {
          std::this_thread::sleep_for(std::chrono::milliseconds(delayMs));
        }
        Result r;
        r.choice = run(params, rays, shown);
        r.key = full;
        r.step = step;
        r.rest = rest;
        r.perRay = perRay;
        r.bytes = this->Chooser.memoryBytes();
        r.done = std::chrono::steady_clock::now();
        r.ms = setup + std::chrono::duration<double, std::milli>(r.done - w0).count();
        return r;
      });
    return this->Chosen; // this frame: the last size
  }
  ++this->Choices;
  const RegionChoice choice = run(params, rays, shown);
  const auto done = std::chrono::steady_clock::now();
  this->Apply(choice, full, step, rest, perRay,
    std::chrono::duration<double, std::milli>(done - t0).count(), done);
  return this->Chosen;
}

} // namespace rendering
} // namespace bvhv
