// SPDX-License-Identifier: BSD-3-Clause
// Lifecycle (issue 6, part of the TestStiffCases program: StiffCaseHelpers.h
// says what its files share): the lifecycle cases (Lifecycle.*) edit,
// release, share and toggle. Host and GPU memory stay flat over a thousand
// transfer function edits; after a release, a remove and re-add, an ESS
// toggle, and in two windows sharing one mapper, every frame equals the stock
// vtkOpenGLGPUVolumeRayCastMapper's. vtkBVHMultiBlockVolumeMapper equals
// vtkMultiBlockVolumeMapper, and a block mapper it made outlives it.
#include "StiffCaseHelpers.h"

#include "vtkBVHMultiBlockVolumeMapper.h"
#include "vtkBVHVolumeMapper.h"
#include "vtkBVHVolumeObjectFactory.h"

#include <vtkExtractVOI.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkMultiBlockVolumeMapper.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkSmartVolumeMapper.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

using namespace bvhv::test;
using namespace bvhv::stiff;

namespace
{
// ---------------------------------------------------------------- lifecycle

long residentKiB()
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
  {
    if (line.rfind("VmRSS:", 0) == 0)
    {
      return std::atol(line.c_str() + 6);
    }
  }
  return -1;
}

/// A volume showing `s` through `mapper` (ESS forced on), kept in the
/// renderers given, which look through the case's camera.
vtkSmartPointer<vtkVolume> showVolume(
  vtkBVHVolumeMapper* mapper, const Case& s, std::initializer_list<vtkRenderer*> renderers)
{
  mapper->SetMaxActiveFraction(1.0);
  mapper->SetInputData(s.image);
  auto volume = vtkSmartPointer<vtkVolume>::New();
  volume->SetMapper(mapper);
  volume->SetProperty(s.property);
  for (vtkRenderer* r : renderers)
  {
    r->AddVolume(volume);
    r->SetActiveCamera(s.camera);
  }
  return volume;
}

/// An opacity band over 0..255: zero but a tent of `peak` at `c`, `half` wide on each side.
void bandOpacity(vtkPiecewiseFunction* o, double c, double half, double peak)
{
  o->RemoveAllPoints();
  o->AddPoint(0, 0);
  o->AddPoint(c - half, 0);
  o->AddPoint(c, peak);
  o->AddPoint(c + half, 0);
  o->AddPoint(255, 0);
}

TEST(Lifecycle, ThousandTransferFunctionEdits)
{
  // 1000 opacity edits that move a band across the range (the bits change on
  // most of them: activity, clustering, BVH and upload run each time).
  // Host memory (RSS) and the mapper's GPU bytes must stay flat.
  Case s = syntheticSetup(48);
  const double dir[3] = { 0.6, 0.5, 0.6 };
  lookAt(s.camera, s.image, dir);
  vtkRenderWindow* window = sharedWindow(48);
  vtkRenderer* renderer = sharedRenderer(window);
  renderer->RemoveAllViewProps();
  vtkNew<vtkBVHVolumeMapper> mapper;
  const vtkSmartPointer<vtkVolume> volume = showVolume(mapper, s, { renderer });
  vtkPiecewiseFunction* o = s.property->GetScalarOpacity();
  long rss100 = 0, gpu100 = 0, maxGpu = 0;
  const int edits = 1000;
  for (int i = 0; i < edits; ++i)
  {
    bandOpacity(o, 20.0 + 160.0 * (0.5 + 0.5 * std::sin(0.37 * i)), 10.0, 0.6);
    window->Render();
    maxGpu = std::max<long>(maxGpu, mapper->GetGPUMemoryBytes());
    if (i == 99)
    {
      rss100 = residentKiB();
      gpu100 = mapper->GetGPUMemoryBytes();
    }
  }
  const long rssEnd = residentKiB();
  std::printf("[lifecycle] %d TF edits: activity passes %lld, clusterings %lld, BVH builds %lld, "
              "uploads %lld\n[lifecycle] host RSS after edit 100: %ld KiB, after %d: %ld KiB "
              "(%+ld KiB); mapper host bytes %lld; BVH texture bytes after edit 100: %ld, at the "
              "end: %lld, max %ld\n",
    edits, (long long)mapper->GetActivityPasses(), (long long)mapper->GetClusteringPasses(),
    (long long)mapper->GetBVHBuilds(), (long long)mapper->GetBVHUploads(), rss100, edits, rssEnd,
    rssEnd - rss100, (long long)mapper->GetHostMemoryBytes(), gpu100,
    (long long)mapper->GetGPUMemoryBytes(), maxGpu);
  EXPECT_GT(mapper->GetClusteringPasses(), edits / 2) << "the edits should change the bits";
  // 900 rebuilds leaking even 10 KiB each would add 9 MiB. Under
  // AddressSanitizer freed blocks sit in its quarantine (RSS grows by design)
  // and LeakSanitizer checks for leaks at exit instead.
#if defined(__SANITIZE_ADDRESS__)
  std::printf("[lifecycle] AddressSanitizer build: RSS not checked (quarantine), LSan checks leaks\n");
#else
  EXPECT_LT(rssEnd - rss100, 4 * 1024) << "host memory grows with TF edits";
#endif
  EXPECT_LE(maxGpu, 16 * 4096 * 4) << "the node texture should stay a few rows";
  renderer->RemoveAllViewProps();
}

TEST(Lifecycle, ReleaseRemoveReAddToggle)
{
  Case s = syntheticSetup(48);
  const double dir[3] = { -0.6, 0.5, 0.4 };
  lookAt(s.camera, s.image, dir);
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkRenderer* renderer = sharedRenderer(window);
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  const std::vector<unsigned char> reference = renderWith(stock, s, window).pixels;

  renderer->RemoveAllViewProps();
  vtkNew<vtkBVHVolumeMapper> mapper;
  const vtkSmartPointer<vtkVolume> volume = showVolume(mapper, s, { renderer });
  auto frame = [&](const char* what, bool expectSkipping) {
    window->Render();
    const ImageDiff d = compareImages(grabRGBA(window), reference);
    std::printf("[lifecycle] %-38s vs stock max %d | %s | uploads %lld\n", what, d.maxAbs,
      mapper->GetSkippingStatus(), (long long)mapper->GetBVHUploads());
    EXPECT_EQ(d.maxAbs, 0) << what;
    EXPECT_GT(d.covered, 0) << what;
    EXPECT_EQ(mapper->GetSkippingActive(), expectSkipping) << what << ": " << mapper->GetSkippingStatus();
  };
  frame("first frame", true);
  const vtkIdType uploads = mapper->GetBVHUploads();
  mapper->ReleaseGraphicsResources(window);
  frame("after ReleaseGraphicsResources", true);
  EXPECT_EQ(mapper->GetBVHUploads(), uploads + 1) << "the node texture is uploaded again";
  // (vtkRenderWindow::ReleaseGraphicsResources followed by another render
  // breaks VTK 9.2's own GL state with the stock mapper alone: not tested.)
  volume->ReleaseGraphicsResources(window);
  frame("after the volume released its resources", true);
  renderer->RemoveVolume(volume);
  window->Render();
  renderer->AddVolume(volume);
  frame("volume removed and re-added", true);
  mapper->SetEmptySpaceSkipping(false);
  frame("ESS toggled off", false);
  mapper->SetEmptySpaceSkipping(true);
  frame("ESS toggled on again", true);
  mapper->SetClusteringMethod(vtkBVHVolumeMapper::SAT_CUBES);
  mapper->SetRegionSize(16);
  frame("SAT cubes, region size 16", true);
  renderer->RemoveAllViewProps();
}

TEST(Lifecycle, TwoWindowsShareOneMapper)
{
  // One mapper (one volume) shown in two render windows, i.e. two GL
  // contexts: the node texture follows the context.
  Case s = syntheticSetup(48);
  const double dir[3] = { 0.4, -0.5, -0.7 };
  lookAt(s.camera, s.image, dir);
  vtkRenderWindow* first = sharedWindow(kWindow);
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  const std::vector<unsigned char> reference = renderWith(stock, s, first).pixels;
  vtkRenderer* r1 = sharedRenderer(first);
  r1->RemoveAllViewProps();

  vtkNew<vtkRenderWindow> second;
  second->SetOffScreenRendering(1);
  second->SetMultiSamples(0);
  second->SetSize(kWindow, kWindow);
  vtkNew<vtkRenderer> r2;
  second->AddRenderer(r2);

  vtkNew<vtkBVHVolumeMapper> mapper;
  const vtkSmartPointer<vtkVolume> volume = showVolume(mapper, s, { r1, r2 });
  for (int round = 0; round < 2; ++round)
  {
    for (vtkRenderWindow* w : { first, static_cast<vtkRenderWindow*>(second) })
    {
      w->Render();
      const ImageDiff d = compareImages(grabRGBA(w), reference);
      std::printf("[lifecycle] round %d, window %s: vs stock max %d | %s | uploads %lld\n", round,
        w == first ? "1" : "2", d.maxAbs, mapper->GetSkippingStatus(),
        (long long)mapper->GetBVHUploads());
      EXPECT_EQ(d.maxAbs, 0);
      EXPECT_GT(d.covered, 0);
      EXPECT_TRUE(mapper->GetSkippingActive()) << mapper->GetSkippingStatus();
    }
  }
  // VTK's GPU mapper keeps one context's resources: switching windows makes
  // it call ReleaseGraphicsResources(previous window) (and re-upload the
  // volume), so the node texture is uploaded once per switch, never more.
  EXPECT_LE(mapper->GetBVHUploads(), 4);
  r2->RemoveAllViewProps();
  second->Finalize();
  std::printf("[lifecycle] uploads over 4 frames in 2 windows: %lld\n",
    (long long)mapper->GetBVHUploads());
  r1->RemoveAllViewProps();
}

/// After frame `i`: a data change, a Threading change, a node-weight change,
/// a wait for the background choice, or nothing (each waits for a running
/// worker but the last two).
void disrupt(vtkBVHVolumeMapper* mapper, vtkImageData* image, int i)
{
  switch (i % 6)
  {
    case 1:
      image->GetPointData()->GetScalars()->Modified(); // the data changed
      break;
    case 2:
      mapper->SetThreading(
        i % 12 == 2 ? vtkBVHVolumeMapper::THREADING_VTK_SMP : vtkBVHVolumeMapper::THREADING_AUTO);
      break;
    case 3:
      mapper->SetCostModelNodeWeight(i % 12 == 3 ? 1.0 : -1.0);
      break;
    case 4:
      mapper->WaitForRegionChoice();
      break;
    default:
      break;
  }
}

TEST(Lifecycle, BackgroundRegionChoicesMeetEditsDataChangesAndDeletion)
{
  // CostModelInBackground: TF edits start the cost model's choice on a
  // worker thread while the frame renders. Mixed into the edits: a data
  // change, a Threading change and a node-weight change (each waits for
  // the worker), WaitForRegionChoice, and the mapper's deletion right after
  // an edit started a choice. Every frame equals the stock mapper's, edited
  // in step (AddressSanitizer's and UBSan's run of this test watches the
  // worker's reads). Round 0 as it comes (on this volume a choice takes
  // less than a frame); in round 1 each worker first sleeps 300 ms (the
  // test hook BVHV_COST_MODEL_WORKER_DELAY_MS), so the next frames find it
  // running, the disruptions wait for it, and the deletion meets it.
  Case s = syntheticSetup(48);
  const double dir[3] = { 0.6, -0.4, 0.7 };
  lookAt(s.camera, s.image, dir);
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkRenderer* renderer = sharedRenderer(window);
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  vtkPiecewiseFunction* o = s.property->GetScalarOpacity();
  // The stock frames first, so that ours follow each other at once (a
  // choice still running at the next frame).
  const int edits = 24;
  std::vector<std::vector<unsigned char>> reference;
  for (int i = 0; i < edits; ++i)
  {
    bandOpacity(o, 30.0 + 140.0 * (0.5 + 0.5 * std::sin(0.9 * i)), 15.0, 0.5);
    reference.push_back(renderWith(stock, s, window).pixels);
  }
  vtkIdType background = 0, kept = 0;
  int worst = 0;
  for (int round = 0; round < 2; ++round)
  {
    if (round == 1)
    {
      setenv("BVHV_COST_MODEL_WORKER_DELAY_MS", "300", 1);
    }
    auto mapper = vtkSmartPointer<vtkBVHVolumeMapper>::New();
    mapper->RegionSizeByCostOn();
    mapper->SetCostModelEditInterval(0.0); // every edit chooses
    EXPECT_TRUE(mapper->GetCostModelInBackground());
    const vtkSmartPointer<vtkVolume> volume = showVolume(mapper, s, { renderer });
    for (int i = 0; i < edits; ++i)
    {
      bandOpacity(o, 30.0 + 140.0 * (0.5 + 0.5 * std::sin(0.9 * i)), 15.0, 0.5);
      window->Render();
      const ImageDiff d = compareImages(grabRGBA(window), reference[i]);
      worst = std::max(worst, d.maxAbs);
      EXPECT_EQ(d.maxAbs, 0) << "round " << round << ", edit " << i;
      EXPECT_GT(d.covered, 0);
      EXPECT_TRUE(mapper->GetSkippingActive()) << mapper->GetSkippingStatus();
      if (round == 1 && i == edits - 1)
      {
        break; // deleted below with its choice most likely running
      }
      disrupt(mapper, s.image, i);
    }
    background += mapper->GetRegionChoicesInBackground();
    kept += mapper->GetRegionChoicesDeferred();
    std::printf("[lifecycle] round %d: %lld region choices, %lld of them in the background, "
                "%lld frames kept the last size; last size %d\n",
      round, (long long)mapper->GetRegionChoices(),
      (long long)mapper->GetRegionChoicesInBackground(),
      (long long)mapper->GetRegionChoicesDeferred(), mapper->GetEffectiveRegionSize()[0]);
    if (round == 1)
    {
      EXPECT_GE(mapper->GetRegionChoicesDeferred(), 4) << "frames should find a choice running";
    }
    renderer->RemoveAllViewProps(); // round 1: the mapper goes at the end of this block
  }
  unsetenv("BVHV_COST_MODEL_WORKER_DELAY_MS");
  std::printf("[lifecycle] background choices: vs stock max %d over 47 frames\n", worst);
  EXPECT_GT(background, 10) << "the edits should choose in the background";
  std::printf("[lifecycle] frames that found a choice running: %lld\n", (long long)kept);
}

TEST(Lifecycle, CostModelStatesAreCopiedNotRecomputed)
{
  // RegionSizeByCost updates every candidate size's bits, boxes and BVH for
  // the TF it chooses for; the renderer copies the state of its own size
  // from there instead of computing it again (ClustersFromCostModel) when
  // the choice was made for this frame's TF. Three phases, every frame
  // against the stock mapper's, edited in step:
  //   0. choices on the frame (no background, no drag rule): each edit
  //      copies, no pass runs;
  //   1. the drag rule (a long edit interval): edits in a row keep the
  //      last choice, made for another TF, so they compute; the frame
  //      after the drag chooses, and copies when the size changed;
  //   2. background choices: the edit's frame computes at the last size;
  //      the frame that takes the worker's choice copies when the size
  //      changed, else has nothing to do.
  Case s = syntheticSetup(48);
  const double dir[3] = { 0.5, 0.6, -0.6 };
  lookAt(s.camera, s.image, dir);
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkRenderer* renderer = sharedRenderer(window);
  renderer->RemoveAllViewProps();
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> stock;
  vtkPiecewiseFunction* o = s.property->GetScalarOpacity();
  // Narrow and wide bands, so that the chosen size moves, from the blobs'
  // cores down to their rims: a state kept from an earlier band would miss
  // regions of the later ones.
  auto edit = [o](int i) {
    bandOpacity(o, 190.0 - 25.0 * (i % 7), i % 2 ? 40.0 : 6.0, 0.4);
  };
  const int edits = 8;
  std::vector<std::vector<unsigned char>> reference;
  for (int i = 0; i < edits; ++i)
  {
    edit(i);
    reference.push_back(renderWith(stock, s, window).pixels);
  }
  vtkNew<vtkBVHVolumeMapper> mapper;
  mapper->RegionSizeByCostOn();
  const vtkSmartPointer<vtkVolume> volume = showVolume(mapper, s, { renderer });
  int worst = 0;
  auto frame = [&](int phase, int i) {
    window->Render();
    const ImageDiff d = compareImages(grabRGBA(window), reference[i]);
    worst = std::max(worst, d.maxAbs);
    EXPECT_EQ(d.maxAbs, 0) << "phase " << phase << ", edit " << i;
    EXPECT_GT(d.covered, 0);
    EXPECT_TRUE(mapper->GetSkippingActive()) << mapper->GetSkippingStatus();
  };
  std::vector<int> sizes;
  for (int phase = 0; phase < 3; ++phase)
  {
    mapper->SetCostModelInBackground(phase == 2);
    mapper->SetCostModelEditInterval(phase == 1 ? 60.0 : 0.0);
    vtkIdType copies = 0, computed = 0;
    for (int i = 0; i < edits; ++i)
    {
      edit(i);
      const vtkIdType c0 = mapper->GetClustersFromCostModel();
      const vtkIdType a0 = mapper->GetActivityPasses();
      const int size0 = mapper->GetEffectiveRegionSize()[0];
      frame(phase, i);
      const vtkIdType c1 = mapper->GetClustersFromCostModel();
      const vtkIdType a1 = mapper->GetActivityPasses();
      copies += c1 - c0;
      computed += a1 - a0;
      if (phase == 0)
      {
        EXPECT_EQ(c1 - c0, 1) << "phase " << phase << ", edit " << i << ": not copied";
        EXPECT_EQ(a1 - a0, 0) << "phase " << phase << ", edit " << i;
        sizes.push_back(mapper->GetEffectiveRegionSize()[0]);
      }
      else if (phase == 1)
      {
        EXPECT_EQ(c1 - c0, 0) << "edit " << i << ": the kept choice was made for another TF";
        EXPECT_EQ(a1 - a0, 1) << "edit " << i;
        EXPECT_EQ(mapper->GetEffectiveRegionSize()[0], size0) << "edit " << i;
      }
      else
      {
        EXPECT_EQ(c1 - c0, 0) << "edit " << i << ": the worker is choosing for this TF";
        EXPECT_EQ(a1 - a0, 1) << "edit " << i;
        EXPECT_EQ(mapper->GetEffectiveRegionSize()[0], size0) << "edit " << i;
        mapper->WaitForRegionChoice();
        frame(phase, i); // takes the worker's choice
        const bool moved = mapper->GetEffectiveRegionSize()[0] != size0;
        EXPECT_EQ(mapper->GetClustersFromCostModel() - c1, moved ? 1 : 0) << "edit " << i;
        EXPECT_EQ(mapper->GetActivityPasses(), a1) << "edit " << i;
        copies += mapper->GetClustersFromCostModel() - c1;
      }
    }
    if (phase == 1)
    {
      // The drag ends: the first frame without an edit chooses for its TF;
      // a new size copies, the same size has nothing to do.
      const vtkIdType c0 = mapper->GetClustersFromCostModel();
      const vtkIdType a0 = mapper->GetActivityPasses();
      const int size0 = mapper->GetEffectiveRegionSize()[0];
      frame(phase, edits - 1);
      const bool moved = mapper->GetEffectiveRegionSize()[0] != size0;
      EXPECT_EQ(mapper->GetClustersFromCostModel() - c0, moved ? 1 : 0);
      EXPECT_EQ(mapper->GetActivityPasses(), a0);
      copies += mapper->GetClustersFromCostModel() - c0;
    }
    std::printf("[lifecycle] phase %d: %lld states copied from the cost model, %lld computed\n",
      phase, (long long)copies, (long long)computed);
  }
  std::string seen;
  for (int size : sizes)
  {
    seen += " " + std::to_string(size);
  }
  std::printf("[lifecycle] cost model states: vs stock max %d over %d frames; sizes chosen:%s\n",
    worst, 4 * edits + 1, seen.c_str());
  EXPECT_NE(*std::min_element(sizes.begin(), sizes.end()),
    *std::max_element(sizes.begin(), sizes.end()))
    << "the edits should move the chosen size (phase 2 copies only then)";
  renderer->RemoveAllViewProps();
}

TEST(Lifecycle, MultiBlockMapperAndItsBlockMappers)
{
  // The blob volume as two blocks (halves in x): vtkBVHMultiBlockVolumeMapper
  // = vtkMultiBlockVolumeMapper, each block skipping; then a block mapper it
  // made, kept after it is deleted, renders the whole volume alone.
  Case s = syntheticSetup(48);
  const double dir[3] = { 0.5, 0.6, -0.6 };
  lookAt(s.camera, s.image, dir);
  vtkNew<vtkMultiBlockDataSet> blocks;
  const int* dims = s.image->GetDimensions();
  for (int b = 0; b < 2; ++b)
  {
    vtkNew<vtkExtractVOI> voi;
    voi->SetInputData(s.image);
    const int mid = dims[0] / 2;
    voi->SetVOI(b == 0 ? 0 : mid, b == 0 ? mid : dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1);
    voi->Update();
    blocks->SetBlock(b, voi->GetOutput());
  }
  vtkRenderWindow* window = sharedWindow(kWindow);
  vtkRenderer* renderer = sharedRenderer(window);
  auto draw = [&](vtkVolumeMapper* mapper) {
    renderer->RemoveAllViewProps();
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(s.property);
    renderer->AddVolume(volume);
    renderer->SetActiveCamera(s.camera);
    renderer->ResetCameraClippingRange();
    window->Render();
    std::vector<unsigned char> pixels = grabRGBA(window);
    renderer->RemoveAllViewProps();
    return pixels;
  };
  vtkNew<vtkMultiBlockVolumeMapper> stock;
  stock->SetInputDataObject(blocks);
  stock->SetRequestedRenderMode(vtkSmartVolumeMapper::GPURenderMode);
  const std::vector<unsigned char> reference = draw(stock);

  vtkSmartPointer<vtkBVHVolumeMapper> kept;
  {
    vtkNew<vtkBVHMultiBlockVolumeMapper> ours;
    ours->SetInputDataObject(blocks);
    ours->SetRequestedRenderMode(vtkSmartVolumeMapper::GPURenderMode);
    ours->GetPrototype()->SetMaxActiveFraction(1.0);
    const ImageDiff d = compareImages(draw(ours), reference);
    std::printf("[lifecycle] multi-block, 2 blocks: vs vtkMultiBlockVolumeMapper max %d, "
                "%d block mappers, %d rendered\n",
      d.maxAbs, ours->GetNumberOfBlockMappers(), ours->GetNumberOfRenderedMappers());
    EXPECT_EQ(d.maxAbs, 0);
    EXPECT_GT(d.covered, 0);
    EXPECT_FALSE(vtkBVHVolumeObjectFactory::IsOverrideInstalled());
    ASSERT_EQ(ours->GetNumberOfRenderedMappers(), 2);
    for (int i = 0; i < 2; ++i)
    {
      vtkBVHVolumeMapper* m = ours->GetRenderedMapper(i);
      EXPECT_TRUE(m->GetSkippingActive()) << m->GetSkippingStatus();
      EXPECT_EQ(m->GetMaxActiveFraction(), 1.0) << "the prototype's setting";
    }
    kept = ours->GetRenderedMapper(0);
  }
  kept->SetInputData(s.image);
  kept->SetAutoAdjustSampleDistances(0);
  const std::vector<unsigned char> alone = draw(kept);
  EXPECT_GT(compareImages(alone, reference).covered, 0);
  EXPECT_TRUE(kept->GetSkippingActive()) << kept->GetSkippingStatus();
}

} // namespace
