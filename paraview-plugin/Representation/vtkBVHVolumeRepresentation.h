// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkBVHVolumeRepresentation
 * @brief ParaView's image volume representation, rendered by vtkBVHVolumeMapper.
 *
 * The "BVH Volume" representation type of ParaView's UniformGridRepresentation.
 * Everything but the mapper is vtkImageVolumeRepresentation's: the data
 * delivery (each rank keeps its own piece; ordered compositing by bounds),
 * the vtkVolumeProperty (colour and opacity transfer functions, shading,
 * isosurfaces...), blend mode and cropping. The mapper is a
 * vtkBVHVolumeMapper, set up the way ParaView's default volume mapper
 * (vtkMultiBlockVolumeMapper -> vtkSmartVolumeMapper -> GPU ray caster)
 * sets up its GPU ray caster, so that both types render the same pixels:
 * jittering on, sample distance locked to the input spacing, automatic
 * sample-distance adjustment only during interactive renders.
 *
 * A vtkPartitionedDataSet of images (several per rank) renders with a
 * vtkBVHMultiBlockVolumeMapper instead: ParaView's "Volume" path
 * (vtkMultiBlockVolumeMapper, a vtkSmartVolumeMapper per partition) with a
 * vtkBVHVolumeMapper per partition, whose skipping settings are those of
 * the image mapper (its Prototype).
 *
 * The mapper settings are forwarded; the statistics of the mapper's last
 * render are exposed read-only (information properties in the proxy XML);
 * for partitions they are the sums over the partitions drawn (region size:
 * the first one's; status: one entry per partition).
 * No skipping code lives here: it is all in BVHVolume::Rendering.
 */
#ifndef vtkBVHVolumeRepresentation_h
#define vtkBVHVolumeRepresentation_h

#include "vtkBVHVolumePVRepresentationModule.h" // for export macro
#include "vtkImageVolumeRepresentation.h"
#include "vtkSmartPointer.h" // for vtkSmartPointer

#include <string> // for std::string
#include <vector> // for std::vector

class vtkBVHMultiBlockVolumeMapper;
class vtkBVHVolumeMapper;

class VTKBVHVOLUMEPVREPRESENTATION_EXPORT vtkBVHVolumeRepresentation
  : public vtkImageVolumeRepresentation
{
public:
  static vtkBVHVolumeRepresentation* New();
  vtkTypeMacro(vtkBVHVolumeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Mapper settings, forwarded to vtkBVHVolumeMapper (see its documentation).
  void SetEmptySpaceSkipping(bool value);
  bool GetEmptySpaceSkipping();
  void SetRegionSize(int value);
  int GetRegionSize();
  void SetClusteringMethod(int value);
  int GetClusteringMethod();
  void SetMaxEmptyFraction(double value);
  double GetMaxEmptyFraction();
  void SetTightBoxes(bool value);
  bool GetTightBoxes();
  void SetRegionSizeByCost(int value);
  int GetRegionSizeByCost();
  void SetCostModelNodeWeight(double value);
  double GetCostModelNodeWeight();
  void SetCostModelEditInterval(double value);
  double GetCostModelEditInterval();
  void SetCostModelInBackground(bool value);
  bool GetCostModelInBackground();
  void SetMaxActiveFraction(double value);
  double GetMaxActiveFraction();
  void SetDiagnosticMode(int value);
  int GetDiagnosticMode();
  void SetDiagnosticScale(double value);
  double GetDiagnosticScale();
  void SetInLoopRequery(int value);
  int GetInLoopRequery();
  void SetIntervalsPerQuery(int value);
  int GetIntervalsPerQuery();
  void SetThreading(int value);
  int GetThreading();
  ///@}

  ///@{
  /// vtkImageVolumeRepresentation forwards these only to vtkSmartVolumeMapper
  /// and vtkMultiBlockVolumeMapper; here they go to the GPU ray caster itself
  /// and to the partition mapper. (Same names, so the client-server wrapping
  /// of this class calls these.) The requested render mode is ignored: "BVH
  /// Volume" is the GPU ray caster, for partitions too (their smart mappers
  /// are held to GPURenderMode).
  void SetRequestedRenderMode(int mode);
  void SetGlobalIlluminationReach(float reach);
  void SetVolumetricScatteringBlending(float blending);
  ///@}

  ///@{
  /// On (default): a rank that holds a piece of the volume samples the whole
  /// volume's ray lattice, each sample on one rank (vtkBVHVolumeMapper's
  /// WholeVolumeExtent, set from the input's WHOLE_EXTENT), so the
  /// composited N-rank image is the 1-rank image. Off: ParaView's own
  /// behaviour (each piece's rays start on the piece's box).
  vtkSetMacro(WholeVolumeLattice, bool);
  vtkGetMacro(WholeVolumeLattice, bool);
  ///@}

  ///@{
  /// When on, every rank prints one line of statistics after each render of
  /// this representation (rank, piece extent, regions, clusters, times).
  vtkSetMacro(PrintStatistics, bool);
  vtkGetMacro(PrintStatistics, bool);
  ///@}

  ///@{
  /// Statistics of the mapper's last render on this process (the data-server
  /// root when pulled by a client).
  int GetSkippingActive();
  const char* GetSkippingStatus();
  /// What runs the mapper's CPU passes on this process (its Threading
  /// setting and vtkSMPTools' backend, e.g. "own std::thread loop (16
  /// threads; vtkSMPTools is Sequential)").
  const char* GetThreadingDescription();
  int* GetEffectiveRegionSize() VTK_SIZEHINT(3);
  vtkIdType GetNumberOfRegions();
  vtkIdType GetNumberOfActiveRegions();
  vtkIdType GetNumberOfClusters();
  vtkIdType GetNumberOfBVHNodes();
  double GetLastRegionGridTime();
  double GetLastActivityTime();
  double GetLastClusteringTime();
  double GetLastBVHBuildTime();
  double GetLastUploadTime();
  /// LastActivityTime + LastClusteringTime + LastBVHBuildTime (ms): the cost
  /// of the last transfer-function edit.
  double GetLastRebuildTime();
  vtkIdType GetRegionGridBuilds();
  vtkIdType GetActivityPasses();
  vtkIdType GetClusteringPasses();
  vtkIdType GetBVHBuilds();
  /// Per-TF states copied from the cost model's candidates instead of computed.
  vtkIdType GetClustersFromCostModel();
  /// Number of renders of the mapper seen by this representation.
  vtkIdType GetNumberOfRenders() { return this->NumberOfRenders; }
  ///@}

  ///@{
  /// Collective over the processes that hold the data (all ranks of pvbatch
  /// or pvserver; ParaView executes the command on every one of them):
  /// gathers every rank's statistics to rank 0, where
  /// GetAllRanksStatistics() returns one line per rank (rank, piece extent,
  /// regions, active regions, clusters, BVH nodes, rebuild ms).
  void GatherStatistics();
  const char* GetAllRanksStatistics() { return this->AllRanksStatistics.c_str(); }
  ///@}

  /// The image mapper (C++ access; not a proxy): it renders image data, and
  /// its skipping settings are every partition's.
  vtkBVHVolumeMapper* GetBVHMapper();
  /// The mapper of partitioned datasets (C++ access).
  vtkBVHMultiBlockVolumeMapper* GetPartitionMapper();
#ifndef __VTK_WRAP__
  /// The vtkBVHVolumeMapper(s) that drew the last frame: the image mapper,
  /// or the partitions' (empty before the first render of partitions).
  std::vector<vtkBVHVolumeMapper*> GetRenderedMappers();
#endif

protected:
  vtkBVHVolumeRepresentation();
  ~vtkBVHVolumeRepresentation() override;

  void UpdateMapperParameters() override;

  /// Superclass's, then, when the colour array has several components, the
  /// magnitude array "Volume" renders for it (vtkSmartVolumeMapper's
  /// vtkImageMagnitude, through point data for cell arrays) added to the
  /// cache beside it, as MagnitudeArrayName.
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// ParaView's vector modes, as vtkSmartVolumeMapper::SetupVectorMode
  /// applies them for "Volume": Magnitude renders the magnitude array;
  /// Component (X, Y, Z, ...) puts the first transfer functions on that
  /// component with weight 1, the others weight 0.
  void ApplyVectorMode();

  /// Before each mapper render: automatic sample distances only while the
  /// window renders interactively (what vtkSmartVolumeMapper does).
  void OnMapperRenderStart();
  /// After each mapper render: count it, print statistics if asked.
  void OnMapperRenderEnd();
  /// This process's statistics as one line.
  std::string StatisticsLine();
  /// The image mapper for image data, the partition mapper for partitioned
  /// datasets (the superclass renders those only with a multi-block mapper);
  /// the one left releases its graphics resources.
  void ChooseMapper(vtkDataObject* input);

  bool PrintStatistics = false;
  bool WholeVolumeLattice = true;
  int EffectiveRegionSize[3] = { 0, 0, 0 };
  std::string AllRanksStatistics;
  std::string SkippingStatus;
  vtkSmartPointer<vtkBVHVolumeMapper> ImageMapper;
  vtkSmartPointer<vtkBVHMultiBlockVolumeMapper> PartitionMapper;
  vtkIdType NumberOfRenders = 0;
  /// The colour array the magnitude was computed from, and its name in the cache.
  std::string MagnitudeSourceArray;
  std::string MagnitudeArrayName;

private:
  vtkBVHVolumeRepresentation(const vtkBVHVolumeRepresentation&) = delete;
  void operator=(const vtkBVHVolumeRepresentation&) = delete;
};

#endif
