// SPDX-License-Identifier: BSD-3-Clause
// vtkBVHVolumeMapper: PrintSelf and the threading description (what
// GetThreadingDescription and PrintSelf report).
#include "vtkBVHVolumeMapper.h"

#include "vtkBVHVolumeThreads.h"

//------------------------------------------------------------------------------
const char* vtkBVHVolumeMapper::GetThreadingDescription()
{
  this->ThreadingDescription = bvhv::rendering::threadingDescription(this->Threading);
  return this->ThreadingDescription.c_str();
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "RegionSize: " << this->RegionSize << (this->RegionSize ? "" : " (automatic)")
     << "\n";
  os << indent << "RegionSizeByCost: " << this->RegionSizeByCost << "\n";
  os << indent << "CostModelNodeWeight: " << this->CostModelNodeWeight << "\n";
  os << indent << "CostModelEditInterval: " << this->CostModelEditInterval << " s\n";
  os << indent << "CostModelInBackground: " << (this->CostModelInBackground ? "On" : "Off") << "\n";
  os << indent << "LastRegionChoiceTime: " << this->LastRegionChoiceTime << " ms\n";
  os << indent << "EstimatedSamples: " << this->EstimatedSamples << "\n";
  os << indent << "EstimatedNodeVisits: " << this->EstimatedNodeVisits << "\n";
  os << indent << "EstimatedSamplesWithoutSkipping: " << this->EstimatedSamplesWithoutSkipping
     << "\n";
  os << indent << "ClusteringMethod: "
     << (this->ClusteringMethod == SAT_CUBES ? "SAT_CUBES" : "GREEDY_BOXES") << "\n";
  os << indent << "MaxEmptyFraction: " << this->MaxEmptyFraction << "\n";
  os << indent << "TightBoxes: " << this->TightBoxes << " (active " << this->TightBoxesActive
     << ")\n";
  os << indent << "MaxActiveFraction: " << this->MaxActiveFraction << "\n";
  os << indent << "Threading: " << (this->Threading == THREADING_AUTO ? "AUTO" : "VTK_SMP")
     << " (" << this->GetThreadingDescription() << ")\n";
  os << indent << "DiagnosticMode: " << this->DiagnosticMode << "\n";
  os << indent << "InLoopRequery: " << this->InLoopRequery << "\n";
  os << indent << "IntervalsPerQuery: " << this->IntervalsPerQuery << "\n";
  os << indent << "IntervalMergeGap: " << this->IntervalMergeGap << "\n";
  os << indent << "ExactSamplePositions: " << this->ExactSamplePositions << "\n";
  os << indent << "WholeVolumeExtent: " << this->WholeVolumeExtent[0] << " "
     << this->WholeVolumeExtent[1] << " " << this->WholeVolumeExtent[2] << " "
     << this->WholeVolumeExtent[3] << " " << this->WholeVolumeExtent[4] << " "
     << this->WholeVolumeExtent[5] << (this->WholeVolumeLatticeActive ? " (applied)" : "") << "\n";
  os << indent << "DiagnosticScale: " << this->DiagnosticScale << "\n";
  os << indent << "DiagnosticCounts: " << this->DiagnosticCounts << "\n";
  os << indent << "SkippingActive: " << this->SkippingActive << "\n";
  os << indent << "SkippingStatus: " << this->SkippingStatus << "\n";
  os << indent << "EffectiveRegionSize: " << this->EffectiveRegionSize[0] << " "
     << this->EffectiveRegionSize[1] << " " << this->EffectiveRegionSize[2] << "\n";
  os << indent << "NumberOfRegions: " << this->NumberOfRegions << "\n";
  os << indent << "NumberOfActiveRegions: " << this->NumberOfActiveRegions << "\n";
  os << indent << "NumberOfClusters: " << this->NumberOfClusters << "\n";
  os << indent << "NumberOfBVHNodes: " << this->NumberOfBVHNodes << "\n";
  os << indent << "LastRegionGridTime: " << this->LastRegionGridTime << " ms\n";
  os << indent << "LastActivityTime: " << this->LastActivityTime << " ms\n";
  os << indent << "LastClusteringTime: " << this->LastClusteringTime << " ms\n";
  os << indent << "LastBVHBuildTime: " << this->LastBVHBuildTime << " ms\n";
  os << indent << "LastUploadTime: " << this->LastUploadTime << " ms\n";
  os << indent << "RegionGridBuilds: " << this->RegionGridBuilds << "\n";
  os << indent << "ActivityPasses: " << this->ActivityPasses << "\n";
  os << indent << "ClusteringPasses: " << this->ClusteringPasses << "\n";
  os << indent << "BVHBuilds: " << this->BVHBuilds << "\n";
  os << indent << "ClustersFromCostModel: " << this->ClustersFromCostModel << "\n";
  os << indent << "BVHUploads: " << this->BVHUploads << "\n";
  os << indent << "HostMemoryBytes: " << this->HostMemoryBytes << "\n";
  os << indent << "GPUMemoryBytes: " << this->GPUMemoryBytes << "\n";
}
