// SPDX-License-Identifier: BSD-3-Clause
// vtkBVHVolumeRepresentation: the statistics of the last render (the image
// mapper's, or the sums over the partitions drawn), per rank and gathered.
#include "vtkBVHVolumeRepresentation.h"

#include "vtkBVHVolumeMapper.h"
#include "vtkImageData.h"
#include "vtkMultiProcessController.h"

#include <algorithm>
#include <sstream>
#include <vector>

namespace
{
using Mappers = std::vector<vtkBVHVolumeMapper*>;

// The figures gathered per rank, in this order.
enum StatisticsSlots
{
  S_EXTENT = 0, // 6 values
  S_SKIPPING = 6,
  S_REGIONS,
  S_ACTIVE,
  S_CLUSTERS,
  S_NODES,
  S_REGION_SIZE, // 3 values
  S_ACTIVITY_MS = S_REGION_SIZE + 3,
  S_CLUSTERING_MS,
  S_BVH_MS,
  S_RENDERS,
  S_COUNT
};

/// The sum of `get` over the mappers.
template <typename Get>
double Sum(const Mappers& mappers, Get get)
{
  double total = 0.0;
  for (vtkBVHVolumeMapper* m : mappers)
  {
    total += static_cast<double>(get(m));
  }
  return total;
}

/// Skipping is on when it is on in every mapper drawn.
bool AllSkipping(const Mappers& mappers)
{
  return !mappers.empty() &&
    std::all_of(mappers.begin(), mappers.end(), [](vtkBVHVolumeMapper* m) { return m->GetSkippingActive(); });
}

/// The extent the mappers' inputs cover together (empty if none).
void UnionExtent(const Mappers& mappers, int extent[6])
{
  const int none[6] = { 0, -1, 0, -1, 0, -1 };
  std::copy(none, none + 6, extent);
  bool first = true;
  for (vtkBVHVolumeMapper* m : mappers)
  {
    auto image = vtkImageData::SafeDownCast(m->GetInput());
    if (!image)
    {
      continue;
    }
    int e[6];
    image->GetExtent(e);
    for (int a = 0; a < 3; ++a)
    {
      extent[2 * a] = first ? e[2 * a] : std::min(extent[2 * a], e[2 * a]);
      extent[2 * a + 1] = first ? e[2 * a + 1] : std::max(extent[2 * a + 1], e[2 * a + 1]);
    }
    first = false;
  }
}

void FillStatistics(const Mappers& mappers, vtkIdType renders, double* values)
{
  std::fill(values, values + S_COUNT, 0.0);
  int extent[6];
  UnionExtent(mappers, extent);
  std::copy(extent, extent + 6, values + S_EXTENT);
  values[S_RENDERS] = static_cast<double>(renders);
  if (mappers.empty())
  {
    return;
  }
  values[S_SKIPPING] = AllSkipping(mappers) ? 1.0 : 0.0;
  values[S_REGIONS] = Sum(mappers, [](vtkBVHVolumeMapper* m) { return m->GetNumberOfRegions(); });
  values[S_ACTIVE] =
    Sum(mappers, [](vtkBVHVolumeMapper* m) { return m->GetNumberOfActiveRegions(); });
  values[S_CLUSTERS] = Sum(mappers, [](vtkBVHVolumeMapper* m) { return m->GetNumberOfClusters(); });
  values[S_NODES] = Sum(mappers, [](vtkBVHVolumeMapper* m) { return m->GetNumberOfBVHNodes(); });
  const int* rs = mappers.front()->GetEffectiveRegionSize();
  std::copy(rs, rs + 3, values + S_REGION_SIZE);
  values[S_ACTIVITY_MS] =
    Sum(mappers, [](vtkBVHVolumeMapper* m) { return m->GetLastActivityTime(); });
  values[S_CLUSTERING_MS] =
    Sum(mappers, [](vtkBVHVolumeMapper* m) { return m->GetLastClusteringTime(); });
  values[S_BVH_MS] = Sum(mappers, [](vtkBVHVolumeMapper* m) { return m->GetLastBVHBuildTime(); });
}

std::string FormatStatistics(int rank, int ranks, const double* v)
{
  std::ostringstream line;
  const auto i = [v](int slot) { return static_cast<long long>(v[slot]); };
  line << "[BVHVolume rank " << rank << "/" << ranks << "] renders " << i(S_RENDERS) << " extent "
       << i(S_EXTENT) << "-" << i(S_EXTENT + 1) << "," << i(S_EXTENT + 2) << "-"
       << i(S_EXTENT + 3) << "," << i(S_EXTENT + 4) << "-" << i(S_EXTENT + 5) << " skipping "
       << (v[S_SKIPPING] != 0.0 ? "on" : "off") << " region " << i(S_REGION_SIZE) << "x"
       << i(S_REGION_SIZE + 1) << "x" << i(S_REGION_SIZE + 2) << " regions " << i(S_REGIONS)
       << " active " << i(S_ACTIVE) << " clusters " << i(S_CLUSTERS) << " nodes " << i(S_NODES)
       << " rebuild_ms " << (v[S_ACTIVITY_MS] + v[S_CLUSTERING_MS] + v[S_BVH_MS])
       << " (activity " << v[S_ACTIVITY_MS] << " + clustering " << v[S_CLUSTERING_MS]
       << " + bvh " << v[S_BVH_MS] << ")";
  return line.str();
}

void RankAndSize(int& rank, int& ranks)
{
  rank = 0;
  ranks = 1;
  if (auto controller = vtkMultiProcessController::GetGlobalController())
  {
    rank = controller->GetLocalProcessId();
    ranks = controller->GetNumberOfProcesses();
  }
}
}

//------------------------------------------------------------------------------
std::string vtkBVHVolumeRepresentation::StatisticsLine()
{
  double values[S_COUNT];
  FillStatistics(this->GetRenderedMappers(), this->NumberOfRenders, values);
  int rank, ranks;
  RankAndSize(rank, ranks);
  return FormatStatistics(rank, ranks, values) + " status '" + this->GetSkippingStatus() + "'";
}

//------------------------------------------------------------------------------
void vtkBVHVolumeRepresentation::GatherStatistics()
{
  double local[S_COUNT];
  FillStatistics(this->GetRenderedMappers(), this->NumberOfRenders, local);
  int rank, ranks;
  RankAndSize(rank, ranks);
  std::vector<double> all(static_cast<size_t>(S_COUNT) * ranks, 0.0);
  auto controller = vtkMultiProcessController::GetGlobalController();
  if (controller && ranks > 1)
  {
    controller->Gather(local, all.data(), S_COUNT, 0);
  }
  else
  {
    std::copy(local, local + S_COUNT, all.begin());
  }
  this->AllRanksStatistics.clear();
  if (rank == 0)
  {
    for (int r = 0; r < ranks; ++r)
    {
      this->AllRanksStatistics += FormatStatistics(r, ranks, all.data() + r * S_COUNT) + "\n";
    }
  }
}

//------------------------------------------------------------------------------
// The statistics getters: sums over the mappers drawn last.
#define BVHV_STAT(type, name)                                                                      \
  type vtkBVHVolumeRepresentation::Get##name()                                                     \
  {                                                                                                \
    return static_cast<type>(                                                                      \
      Sum(this->GetRenderedMappers(), [](vtkBVHVolumeMapper* m) { return m->Get##name(); }));       \
  }

BVHV_STAT(vtkIdType, NumberOfRegions)
BVHV_STAT(vtkIdType, NumberOfActiveRegions)
BVHV_STAT(vtkIdType, NumberOfClusters)
BVHV_STAT(vtkIdType, NumberOfBVHNodes)
BVHV_STAT(double, LastRegionGridTime)
BVHV_STAT(double, LastActivityTime)
BVHV_STAT(double, LastClusteringTime)
BVHV_STAT(double, LastBVHBuildTime)
BVHV_STAT(double, LastUploadTime)
BVHV_STAT(vtkIdType, RegionGridBuilds)
BVHV_STAT(vtkIdType, ActivityPasses)
BVHV_STAT(vtkIdType, ClusteringPasses)
BVHV_STAT(vtkIdType, BVHBuilds)
BVHV_STAT(vtkIdType, ClustersFromCostModel)
#undef BVHV_STAT

//------------------------------------------------------------------------------
int vtkBVHVolumeRepresentation::GetSkippingActive()
{
  return AllSkipping(this->GetRenderedMappers()) ? 1 : 0;
}

//------------------------------------------------------------------------------
const char* vtkBVHVolumeRepresentation::GetSkippingStatus()
{
  if (this->VolumeMapper == this->ImageMapper)
  {
    return this->ImageMapper->GetSkippingStatus();
  }
  const Mappers mappers = this->GetRenderedMappers();
  std::ostringstream status;
  status << mappers.size() << (mappers.size() == 1 ? " partition" : " partitions") << " drawn";
  for (size_t i = 0; i < mappers.size(); ++i)
  {
    status << (i == 0 ? ": " : "; ") << mappers[i]->GetSkippingStatus();
  }
  this->SkippingStatus = status.str();
  return this->SkippingStatus.c_str();
}

//------------------------------------------------------------------------------
const char* vtkBVHVolumeRepresentation::GetThreadingDescription()
{
  return this->ImageMapper->GetThreadingDescription();
}

//------------------------------------------------------------------------------
int* vtkBVHVolumeRepresentation::GetEffectiveRegionSize()
{
  const Mappers mappers = this->GetRenderedMappers();
  if (!mappers.empty())
  {
    mappers.front()->GetEffectiveRegionSize(this->EffectiveRegionSize);
  }
  return this->EffectiveRegionSize;
}

//------------------------------------------------------------------------------
double vtkBVHVolumeRepresentation::GetLastRebuildTime()
{
  return this->GetLastActivityTime() + this->GetLastClusteringTime() +
    this->GetLastBVHBuildTime();
}
