// SPDX-License-Identifier: BSD-3-Clause
#include "Clustering.h"

#include <stdexcept>

namespace bvhv
{

const char* clusteringMethodName(ClusteringMethod method)
{
  switch (method)
  {
    case ClusteringMethod::SatCubes:
      return "sat-cubes";
    case ClusteringMethod::GreedyBoxes:
      return "greedy-boxes";
  }
  return "?";
}

std::vector<RegionBox> clusterRegions(
  const ActivityMask& mask, const ClusteringConfig& config, const ParallelFor& parallel)
{
  switch (config.method)
  {
    case ClusteringMethod::SatCubes:
      return clusterSatCubes(mask, config.largestCube, parallel);
    case ClusteringMethod::GreedyBoxes:
      if (!(config.maxEmptyFraction >= 0.0 && config.maxEmptyFraction <= 0.9))
      {
        throw std::invalid_argument("clusterRegions: maxEmptyFraction must be in [0, 0.9]");
      }
      return clusterGreedyBoxes(mask, config.maxEmptyFraction, parallel);
  }
  return {};
}

} // namespace bvhv
