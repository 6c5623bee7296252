// SPDX-License-Identifier: BSD-3-Clause
// The core's fuzz target: one input = one scene (FuzzScene.h) run through
// the whole per-volume and per-TF pipeline, every stage checked against
// brute force (FuzzInvariants.h). Two drivers share it:
// - libFuzzer (clang -fsanitize=fuzzer,address,undefined; FuzzCoreLibFuzzer,
//   built by scripts/sanitize.sh), through LLVMFuzzerTestOneInput, which
//   prints the failure and the scene and aborts;
// - FuzzCoreMain.cxx (any compiler; a CTest test), which calls runCase on
//   pseudo-random inputs and counts failures.
#include "FuzzInvariants.h"

#include "EmptySpaceSkipper.h"
#include "ExactSteps.h"
#include "FloatAdditions.h"
#include "Parallel.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace bvhv::fuzz
{

namespace
{

/// The grid accumulated from the sub-boxes the scene's cuts make, in an
/// order the bytes choose, each part copied out as its own view.
RegionGrid accumulateParts(const FuzzScene& s, ByteSource& src)
{
  RegionGrid grid(s.dims, s.components, s.gridConfig);
  std::array<std::vector<int>, 3> edges;
  for (int a = 0; a < 3; ++a)
  {
    edges[a].push_back(0);
    edges[a].insert(edges[a].end(), s.cuts[a].begin(), s.cuts[a].end());
    edges[a].push_back(s.dims[a]);
  }
  std::vector<std::pair<glm::ivec3, glm::ivec3>> parts; // offset, dims
  for (std::size_t z = 0; z + 1 < edges[2].size(); ++z)
    for (std::size_t y = 0; y + 1 < edges[1].size(); ++y)
      for (std::size_t x = 0; x + 1 < edges[0].size(); ++x)
      {
        const glm::ivec3 lo(edges[0][x], edges[1][y], edges[2][z]);
        const glm::ivec3 hi(edges[0][x + 1], edges[1][y + 1], edges[2][z + 1]);
        parts.emplace_back(lo, hi - lo);
      }
  for (std::size_t i = parts.size(); i > 1; --i)
  {
    std::swap(parts[i - 1], parts[src.u32() % i]);
  }
  const std::size_t elem = scalarSize(s.type) * static_cast<std::size_t>(s.components);
  const unsigned char* all = reinterpret_cast<const unsigned char*>(s.storage.data());
  for (const auto& part : parts)
  {
    const glm::ivec3 o = part.first, d = part.second;
    std::vector<std::uint64_t> buf((static_cast<std::size_t>(d.x) * d.y * d.z * elem + 7) / 8);
    unsigned char* out = reinterpret_cast<unsigned char*>(buf.data());
    for (int k = 0; k < d.z; ++k)
      for (int j = 0; j < d.y; ++j)
      {
        const std::size_t from =
          ((static_cast<std::size_t>(o.z + k) * s.dims.y + (o.y + j)) * s.dims.x + o.x) * elem;
        const std::size_t to = ((static_cast<std::size_t>(k) * d.y + j) * d.x) * elem;
        std::memcpy(out + to, all + from, static_cast<std::size_t>(d.x) * elem);
      }
    VolumeView view;
    view.data = buf.data();
    view.type = s.type;
    view.dims = d;
    view.components = s.components;
    view.offset = o;
    grid.accumulate(view, serialFor());
  }
  return grid;
}

void checkSkipper(const FuzzScene& s, const RegionGrid& grid, const ActivityMask& mask,
  const std::vector<RegionBox>& boxes, const LinearBvh& lin)
{
  EmptySpaceSkipper skipper(serialFor());
  skipper.setRegionGrid(grid);
  FUZZ_CHECK(skipper.update(s.params, s.clustering), "first update() reports no change");
  FUZZ_CHECK(skipper.activity() == mask, "EmptySpaceSkipper bits differ");
  FUZZ_CHECK(skipper.activeRegions() == mask.activeCount(), "EmptySpaceSkipper active count");
  FUZZ_CHECK(skipper.boxes().size() == boxes.size(), "EmptySpaceSkipper box count");
  for (std::size_t b = 0; b < boxes.size(); ++b)
  {
    const RegionBox& x = skipper.boxes()[b];
    FUZZ_CHECK(x.lo == boxes[b].lo && x.hi == boxes[b].hi && x.activeRegions == boxes[b].activeRegions,
      "EmptySpaceSkipper box " << b << " differs");
  }
  const LinearBvh& got = skipper.bvh();
  FUZZ_CHECK(got.nodes.size() == lin.nodes.size() &&
      (lin.nodes.empty() ||
        std::memcmp(got.nodes.data(), lin.nodes.data(), lin.nodes.size() * sizeof(GpuBvhNode)) == 0),
    "EmptySpaceSkipper nodes differ");
  FUZZ_CHECK(!skipper.update(s.params, s.clustering), "the same TF changed the BVH");
  const SkipperCounters& c = skipper.counters();
  FUZZ_CHECK(c.activityPasses == 2 && c.clusterPasses == 1 && c.bvhBuilds == 1,
    "counters " << c.activityPasses << "/" << c.clusterPasses << "/" << c.bvhBuilds);
}

/// advanceExact against the n float additions it replaces, bit for bit, on
/// jumps the bytes choose: texture-space positions and 2^-1..2^-30 steps,
/// or any bit patterns (zero, denormals, infinities, NaN). This file is
/// built with -ffp-contract=off: the reference is n plain additions.
void checkJumps(ByteSource& src)
{
  const int jumps = src.range(0, 6);
  for (int j = 0; j < jumps; ++j)
  {
    const bool raw = src.chance(20);
    glm::vec3 p, d;
    for (int a = 0; a < 3; ++a)
    {
      if (raw)
      {
        p[a] = bitsFloat(src.u32());
        d[a] = bitsFloat(src.u32());
        continue;
      }
      p[a] = float(src.unit() * 1.2 - 0.1);
      d[a] = src.chance(10) ? 0.0f
                            : std::ldexp(float(1.0 + src.unit()), -src.range(1, 30)) *
          (src.chance(50) ? 1.0f : -1.0f);
    }
    const std::uint32_t n = static_cast<std::uint32_t>(src.range(0, 3000));
    const glm::vec3 want = test::additions(p, d, n);
    const glm::vec3 got = advanceExact(p, d, n);
    for (int a = 0; a < 3; ++a)
    {
      FUZZ_CHECK(floatBits(got[a]) == floatBits(want[a]), "advanceExact axis " << a << ": p " << std::hexfloat << p[a] << " d "
                                                << d[a] << " n " << std::dec << n << ": got "
                                                << std::hexfloat << got[a] << ", additions give "
                                                << want[a]);
    }
  }
}

} // namespace

CaseStats runCase(const std::uint8_t* data, std::size_t size)
{
  ByteSource src(data, size);
  const FuzzScene s = decodeScene(src);
  const ParallelFor parallel = s.threads ? threadParallelFor(s.threads) : serialFor();
  try
  {
    const Truth truth = computeTruth(s);
    const RegionGrid grid = RegionGrid::build(s.view(), s.gridConfig, parallel);
    checkGrid(s, truth, grid);
    if (!s.cuts[0].empty() || !s.cuts[1].empty() || !s.cuts[2].empty())
    {
      const RegionGrid parts = accumulateParts(s, src);
      checkGrid(s, truth, parts);
      for (std::size_t i = 0; i < grid.ranges().size(); ++i)
      {
        FUZZ_CHECK(grid.ranges()[i] == parts.ranges()[i], "accumulated parts differ from build() at " << i);
      }
    }

    const ActivityMask mask = computeActivity(grid, s.params, parallel);
    checkActivity(s, truth, grid, mask);

    // Tight boxes (blockFactor F > 1): the clusters are of blocks of F^3
    // regions, each box's voxel bounds shrink to its active regions.
    const int factor = s.clustering.blockFactor;
    const ActivityMask blocks = reduceActivity(mask, factor);
    const std::vector<RegionBox> boxes = clusterRegions(blocks, s.clustering, parallel);
    checkClusters(s, blocks, boxes);

    std::vector<VoxelBox> voxelBoxes;
    for (const RegionBox& b : boxes)
    {
      const VoxelBox block = voxelBounds(b, grid.regionSize() * factor, grid.volumeDims());
      voxelBoxes.push_back(factor == 1
          ? block
          : tightVoxelBounds(b, factor, mask, grid.regionSize(), grid.volumeDims()));
      const VoxelBox& v = voxelBoxes.back();
      FUZZ_CHECK(glm::all(glm::lessThanEqual(v.lo, v.hi)) &&
          glm::all(glm::lessThan(v.hi, s.dims)) && glm::all(glm::greaterThanEqual(v.lo, glm::ivec3(0))),
        "voxel box of region box " << voxelBoxes.size() - 1 << " is empty or outside the volume");
      FUZZ_CHECK(glm::all(glm::greaterThanEqual(v.lo, block.lo)) && glm::all(glm::lessThanEqual(v.hi, block.hi)),
        "tight box " << voxelBoxes.size() - 1 << " leaves its block box");
    }
    if (factor > 1)
    {
      // Every active region's closed voxel box lies in the tight box of its block's cluster.
      std::vector<int> owner(blocks.size(), -1);
      for (std::size_t b = 0; b < boxes.size(); ++b)
        for (int z = boxes[b].lo.z; z < boxes[b].hi.z; ++z)
          for (int y = boxes[b].lo.y; y < boxes[b].hi.y; ++y)
            for (int x = boxes[b].lo.x; x < boxes[b].hi.x; ++x)
              owner[blocks.index(glm::ivec3(x, y, z))] = static_cast<int>(b);
      const glm::ivec3 n = mask.counts();
      for (int z = 0; z < n.z; ++z)
        for (int y = 0; y < n.y; ++y)
          for (int x = 0; x < n.x; ++x)
          {
            if (!mask.test(glm::ivec3(x, y, z)))
              continue;
            const int b = owner[blocks.index(glm::ivec3(x, y, z) / factor)];
            FUZZ_CHECK(b >= 0, "active region " << x << "," << y << "," << z << " in no block box");
            glm::ivec3 lo, hi;
            grid.regionBounds(glm::ivec3(x, y, z), lo, hi);
            const VoxelBox& t = voxelBoxes[b];
            FUZZ_CHECK(glm::all(glm::greaterThanEqual(lo, t.lo)) && glm::all(glm::lessThanEqual(hi, t.hi)),
              "active region " << x << "," << y << "," << z << " leaves tight box " << b);
          }
    }
    const Bvh bvh = buildBvh(voxelBoxes);
    const LinearBvh lin = linearize(bvh);
    checkBvh(bvh, lin, voxelBoxes);

    // The tree collapsed for the array-order walk (BVHV_COLLAPSE), at an
    // area ratio the scene picks: a valid tree with the same rays' answers.
    const double ratio = 0.1 * static_cast<double>(1 + voxelBoxes.size() % 9);
    const LinearBvh collapsed = collapseForArrayWalk(lin, ratio);
    const std::string cv = validateLinearBvh(collapsed, voxelBoxes);
    FUZZ_CHECK(cv.empty(), "validateLinearBvh of the tree collapsed at " << ratio << ": " << cv);

    const std::vector<RayCase> rays = decodeRays(src, voxelBoxes, s.dims);
    for (const RayCase& r : rays)
    {
      checkRay(lin, voxelBoxes, r);
      checkRay(collapsed, voxelBoxes, r);
      checkRayEnd(s, lin, r);
    }
    checkSkipper(s, grid, mask, boxes, lin);
    checkJumps(src);
    return { grid.regionCount(), mask.activeCount(), boxes.size(), rays.size() };
  }
  catch (const std::exception& e)
  {
    // The scene is valid by construction: whatever failed, say where.
    throw Failure(std::string(e.what()) + "\n  scene: " + s.describe());
  }
}

} // namespace bvhv::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    bvhv::fuzz::runCase(data, size);
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "FuzzCore: FAILED\n%s\n", e.what());
    std::abort();
  }
  return 0;
}
