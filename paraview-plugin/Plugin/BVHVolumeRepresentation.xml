<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- The "BVH Volume" representation: ParaView's UniformGridVolumeRepresentation
         (every property of it is inherited: colour map, scalar opacity, blend mode,
         shading, isosurfaces, cropping, 2D transfer functions...) with the mapper
         swapped for vtkBVHVolumeMapper. -->
    <!-- BVHVolumeRepresentationProxy = class vtkSMBVHVolumeRepresentationProxy:
         a RepresentationProxy whose information properties (the statistics) are
         pulled from the server that renders, not from the client. -->
    <BVHVolumeRepresentationProxy name="BVHVolumeRepresentation"
                         class="vtkBVHVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UniformGridVolumeRepresentation">
      <Documentation
        short_help="Volume rendering with lossless BVH empty-space skipping.">
        Identical to the Volume representation of image data (same transfer
        functions, blend modes, shading, cropping and the same pixels), but
        rendered by vtkBVHVolumeMapper: the regions of the volume that the
        current transfer function makes fully transparent are clustered into
        boxes, put into a bounding volume hierarchy, and rays jump over
        them in whole sampling steps.
      </Documentation>

      <!-- Mapper settings. -->
      <IntVectorProperty name="EmptySpaceSkipping"
                         label="Empty-Space Skipping"
                         command="SetEmptySpaceSkipping"
                         number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Skip regions that the transfer function makes transparent (on by
          default). Off renders exactly the stock GPU ray caster's shader.
          Either way the image is the same.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RegionSize"
                         label="Region Size"
                         command="SetRegionSize"
                         number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" max="128" />
        <Documentation>
          Voxels per region edge (1..1024). 0 (default) picks the smallest of
          8, 16, 32, 64, 128 that keeps the grid at or below 2^18 regions.
          Smaller regions skip more empty space but cost more to cluster.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ClusteringMethod"
                         label="Clustering Method"
                         command="SetClusteringMethod"
                         number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="SAT Cubes" />
          <Entry value="1" text="Greedy Boxes" />
        </EnumerationDomain>
        <Documentation>
          How active regions become boxes for the BVH. SAT Cubes: the paper's
          fully active cubes found with a 3D summed-area table. Greedy Boxes
          (default): boxes of any aspect ratio, fewer and built faster.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaxEmptyFraction"
                            label="Max Empty Fraction"
                            command="SetMaxEmptyFraction"
                            number_of_elements="1"
                            default_values="0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="0.9" />
        <Documentation>
          Greedy Boxes only: the largest fraction of inactive regions a box
          may hold (default 0, boxes fully active). Any value keeps the image;
          larger values give fewer boxes and more empty samples.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="TightBoxes"
                         label="Tight Boxes"
                         command="SetTightBoxes"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Activity per region of half the region edge; boxes are still made
          of whole regions and then shrink to their active halves: about the
          same boxes, fewer samples, the same image. Costs about twice the
          per-volume region pass and 7x its memory. Applies when the region
          edge is even, at least 4, and the half-edge grid has at most 2^21
          regions (the region statistics then count half-edge regions).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RegionSizeByCost"
                         label="Region Size By Cost"
                         command="SetRegionSizeByCost"
                         number_of_elements="1"
                         default_values="-1"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="-1" text="Automatic" />
          <Entry value="0" text="Off" />
          <Entry value="1" text="On" />
        </EnumerationDomain>
        <Documentation>
          With Region Size 0: on every opacity or data change, try region
          edges 4, 8, 16 and 32, count on the CPU the samples and BVH node
          visits of 64 x 64 rays of the current view for each, and render
          the cheapest (samples + Cost Model Node Weight x nodes). Same
          image for any choice; costs host memory (a grid per candidate)
          and a few ms per opacity edit on a GPU workstation (tens of ms on
          two cores). Camera moves alone do not re-choose. Automatic: on
          for hardware OpenGL, off on llvmpipe/softpipe/SWR.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CostModelNodeWeight"
                            label="Cost Model Node Weight"
                            command="SetCostModelNodeWeight"
                            number_of_elements="1"
                            default_values="-1"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="-1" max="1000" />
        <Documentation>
          Cost of one BVH node visit in samples for Region Size By Cost;
          -1 (default): 3.48 on hardware OpenGL (fitted on an NVIDIA H100),
          1.24 on software OpenGL (fitted on llvmpipe).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CostModelEditInterval"
                            label="Cost Model Edit Interval"
                            command="SetCostModelEditInterval"
                            number_of_elements="1"
                            default_values="0.5"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="3600" />
        <Documentation>
          Seconds: while the opacity transfer function changes from one
          render to the next (a point being dragged), Region Size By Cost
          keeps its last size for up to this long after its last choice,
          and the first render after the drag chooses again (the image is
          the same for any size). 0: choose on every edit.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="CostModelInBackground"
                         label="Cost Model In Background"
                         command="SetCostModelInBackground"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          When a transfer-function edit is the only change since Region
          Size By Cost's last choice, the choice runs on a worker thread:
          the edit renders at once with the last size, and the first render
          after the worker is done takes the new size (the image is the
          same for any size). Off: the choice runs on the edit's render.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaxActiveFraction"
                            label="Max Active Fraction"
                            command="SetMaxActiveFraction"
                            number_of_elements="1"
                            default_values="0.9"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Skipping turns itself off for a transfer function that leaves more
          than this fraction of the regions active (default 0.9): there is
          too little to skip to pay for the traversal. It also turns itself
          off where the cost model (Region Size 0 on a GPU) estimates that
          its walk costs more than the samples it saves, as for coarse
          interactive steps over a dense volume. 1 keeps skipping on
          wherever it applies.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="DiagnosticMode"
                         label="Diagnostic Image"
                         command="SetDiagnosticMode"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="BVH Nodes Visited" />
          <Entry value="2" text="Samples Taken" />
          <Entry value="3" text="Useful Samples" />
          <Entry value="4" text="Missed Samples (Verification)" />
          <Entry value="7" text="Intervals Entered" />
        </EnumerationDomain>
        <Documentation>
          Instead of the rendering, show per pixel the BVH nodes visited, the
          samples taken, or the samples that read a positive opacity
          (composite only), black (0) to white (Diagnostic Scale). With
          skipping off it shows the stock ray caster's samples. Missed
          Samples verifies the view on this GPU: every sample is taken and
          the image counts the positive-opacity samples that skipping would
          have dropped (composite only): all black means the skipping is
          lossless here (a Diagnostic Scale of 1 shows any one of them
          white). Intervals Entered: the box intervals each ray entered
          (each one a jump).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DiagnosticScale"
                            label="Diagnostic Scale"
                            command="SetDiagnosticScale"
                            number_of_elements="1"
                            default_values="64"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="4096" />
        <Documentation>
          The count that maps to white in the diagnostic image.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="InLoopRequery"
                         label="In-Loop Requery"
                         command="SetInLoopRequery"
                         number_of_elements="1"
                         default_values="-1"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="-1" text="Automatic" />
          <Entry value="0" text="Off" />
          <Entry value="1" text="On" />
        </EnumerationDomain>
        <Documentation>
          A ray collects its first 16 BVH intervals before its sample loop.
          When they run out, On collects more inside the loop, Off takes every
          remaining sample (cheaper on software OpenGL), Automatic picks Off on
          llvmpipe/softpipe/SWR and On elsewhere. All give the same image.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IntervalsPerQuery"
                         label="Intervals Per Query"
                         command="SetIntervalsPerQuery"
                         number_of_elements="1"
                         default_values="16"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="32" />
        <Documentation>
          Box intervals a ray collects per BVH walk (1..32, default 16). Any
          value gives the same image.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Threading"
                         label="CPU Threading"
                         command="SetThreading"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto" />
          <Entry value="1" text="VTK SMP" />
        </EnumerationDomain>
        <Documentation>
          What runs the CPU passes (region grid, activity, clustering, BVH,
          the cost model's counts). Auto (default): vtkSMPTools when its
          backend is parallel, else the mapper's own threads over all the
          hardware threads (ParaView's VTK ships the Sequential backend).
          VTK SMP: always vtkSMPTools, so with the Sequential backend each
          process uses one core (several pvserver ranks on one host). The
          same image either way; Threading Description says what runs.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="ThreadingDescription"
                            label="Threading Description"
                            command="GetThreadingDescription"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          What runs the mapper's CPU passes on the rendering process.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="WholeVolumeLattice"
                         label="Whole-Volume Sample Lattice"
                         command="SetWholeVolumeLattice"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Distributed rendering: every rank samples its piece on the ray
          lattice of the whole volume, each sample on exactly one rank, so the
          N-rank image is the 1-rank image (within 8-bit compositing). Off:
          each piece's rays start on the piece's own box, as ParaView's
          Volume representation does. No effect on 1 rank.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PrintStatistics"
                         label="Print Statistics"
                         command="SetPrintStatistics"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Every rank prints one line per render to its standard output: its
          piece's extent, regions, active regions, clusters, BVH nodes and the
          times of the last rebuild. For distributed runs (mpirun pvbatch,
          pvserver), where the statistics properties report rank 0 only.
        </Documentation>
      </IntVectorProperty>

      <Property name="GatherStatistics"
                command="GatherStatistics"
                panel_visibility="never">
        <Documentation>
          Collective: every rank that holds a piece of the volume sends its
          statistics to rank 0, which keeps them in AllRanksStatistics.
          From Python: display.SMProxy.InvokeCommand("GatherStatistics").
        </Documentation>
      </Property>
      <StringVectorProperty name="AllRanksStatistics"
                            label="All Ranks Statistics"
                            command="GetAllRanksStatistics"
                            information_only="1"
                            panel_visibility="never">
        <Documentation>
          One line per rank (piece extent, regions, active regions, clusters,
          BVH nodes, rebuild milliseconds), as of the last GatherStatistics.
        </Documentation>
      </StringVectorProperty>

      <!-- Statistics of the last render (read-only). -->
      <IntVectorProperty name="SkippingActive"
                         label="Skipping Active"
                         command="GetSkippingActive"
                         information_only="1"
                         panel_visibility="default">
        <Documentation>
          1 when the last render skipped empty space, 0 when it rendered
          every sample (skipping off, unsupported input, or too little to
          skip); Skipping Status says why.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="SkippingStatus"
                            label="Skipping Status"
                            command="GetSkippingStatus"
                            information_only="1"
                            panel_visibility="default">
        <Documentation>
          Why the last render did or did not skip empty space.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="EffectiveRegionSize"
                         label="Effective Region Size"
                         command="GetEffectiveRegionSize"
                         number_of_elements="3"
                         default_values="0 0 0"
                         information_only="1"
                         panel_visibility="default">
        <Documentation>
          Region edge in voxels (x, y, z) used by the last render, after the
          automatic choice.
        </Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="NumberOfRegions"
                            label="Number Of Regions"
                            command="GetNumberOfRegions"
                            information_only="1"
                            panel_visibility="default">
        <Documentation>
          Regions in the grid over this process's piece of the volume.
        </Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="NumberOfActiveRegions"
                            label="Number Of Active Regions"
                            command="GetNumberOfActiveRegions"
                            information_only="1"
                            panel_visibility="default">
        <Documentation>
          Regions that can contribute to the image under the current
          transfer function and blend mode (the rest is skipped).
        </Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="NumberOfClusters"
                            label="Number Of Clusters"
                            command="GetNumberOfClusters"
                            information_only="1"
                            panel_visibility="default">
        <Documentation>
          Boxes the active regions were clustered into (the BVH leaves).
        </Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="NumberOfBVHNodes"
                            label="Number Of BVH Nodes"
                            command="GetNumberOfBVHNodes"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          Nodes of the BVH uploaded to the GPU.
        </Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="LastRebuildTime"
                            label="Last Rebuild Time (ms)"
                            command="GetLastRebuildTime"
                            information_only="1"
                            panel_visibility="default">
        <Documentation>
          Milliseconds of the last transfer-function update: region activity
          + clustering + BVH build (the last pass of each).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LastActivityTime"
                            label="Last Activity Time (ms)"
                            command="GetLastActivityTime"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          Milliseconds of the last region activity pass (one bit per region
          from the opacity table).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LastClusteringTime"
                            label="Last Clustering Time (ms)"
                            command="GetLastClusteringTime"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          Milliseconds of the last clustering pass (runs only when the
          activity bits changed).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LastBVHBuildTime"
                            label="Last BVH Build Time (ms)"
                            command="GetLastBVHBuildTime"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          Milliseconds of the last BVH build over the clusters.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LastRegionGridTime"
                            label="Last Region Grid Time (ms)"
                            command="GetLastRegionGridTime"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          Milliseconds of the last per-volume pass (min/max of every region;
          runs when the data changes, not on transfer-function edits).
        </Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="RegionGridBuilds"
                            label="Region Grid Builds"
                            command="GetRegionGridBuilds"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          How many times the per-region min/max grid was built (once per
          volume; again when the data or the region size changes).
        </Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="ActivityPasses"
                            label="Activity Passes"
                            command="GetActivityPasses"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          How many times the region activity was computed.
        </Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="ClusteringPasses"
                            label="Clustering Passes"
                            command="GetClusteringPasses"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          How many times the active regions were re-clustered.
        </Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="BVHBuilds"
                            label="BVH Builds"
                            command="GetBVHBuilds"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          How many times the BVH was built.
        </Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="ClustersFromCostModel"
                            label="Clusters From Cost Model"
                            command="GetClustersFromCostModel"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          How many times the activity bits, boxes and BVH were copied from the
          region-size cost model's candidate (chosen for the same transfer
          function) instead of computed; not counted in the passes above.
        </Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="NumberOfRenders"
                            label="Number Of Renders"
                            command="GetNumberOfRenders"
                            information_only="1"
                            panel_visibility="advanced">
        <Documentation>
          Renders of the mapper on this process.
        </Documentation>
      </IdTypeVectorProperty>
      <!-- End of BVHVolumeRepresentation -->
    </BVHVolumeRepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <Documentation>
        Adds the "BVH Volume" representation type to image data.
      </Documentation>
      <RepresentationType subproxy="BVHVolumeRepresentation" text="BVH Volume" />
      <SubProxy>
        <Proxy name="BVHVolumeRepresentation"
               proxygroup="representations"
               proxyname="BVHVolumeRepresentation" />
        <!-- Transfer functions, blend mode, shading, cropping... follow the
             Volume representation's, so both types always show the same. -->
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <!-- ParaView 5.11 shows its "Volume Rendering" group only while the
               representation is "Volume" (or "NVIDIA IndeX"): a decorator on the
               stock group that a plugin cannot extend. So the settings most
               needed in the panel are exposed again from this subproxy, under
               BVH* names, for "BVH Volume". The stock names (BlendMode, Shade...)
               stay the Volume representation's and are shared into this one. -->
          <PropertyGroup label="BVH Volume Rendering">
            <Property name="BlendMode" exposed_name="BVHBlendMode" />
            <Property name="IsosurfaceValues" exposed_name="BVHIsosurfaceValues" />
            <Property name="Shade" exposed_name="BVHShade" />
            <Property name="ScalarOpacityUnitDistance" exposed_name="BVHScalarOpacityUnitDistance"
                      panel_visibility="advanced" />
            <Property name="GlobalIlluminationReach" exposed_name="BVHGlobalIlluminationReach"
                      panel_visibility="advanced" />
            <Property name="VolumetricScatteringBlending"
                      exposed_name="BVHVolumetricScatteringBlending" panel_visibility="advanced" />
            <Property name="VolumeAnisotropy" exposed_name="BVHVolumeAnisotropy"
                      panel_visibility="advanced" />
            <Property name="UseCropping" exposed_name="BVHUseCropping" panel_visibility="advanced" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="BVH Volume" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="BVH Empty-Space Skipping">
            <Property name="EmptySpaceSkipping" />
            <Property name="RegionSize" />
            <Property name="ClusteringMethod" />
            <Property name="MaxEmptyFraction" />
            <Property name="TightBoxes" />
            <Property name="RegionSizeByCost" />
            <Property name="CostModelNodeWeight" />
            <Property name="CostModelEditInterval" />
            <Property name="CostModelInBackground" />
            <Property name="MaxActiveFraction" />
            <Property name="DiagnosticMode" />
            <Property name="DiagnosticScale" />
            <Property name="InLoopRequery" />
            <Property name="IntervalsPerQuery" />
            <Property name="Threading" />
            <Property name="ThreadingDescription" />
            <Property name="WholeVolumeLattice" />
            <Property name="PrintStatistics" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="BVH Volume" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="BVH Statistics (last render)">
            <Property name="SkippingActive" />
            <Property name="SkippingStatus" />
            <Property name="EffectiveRegionSize" />
            <Property name="NumberOfRegions" />
            <Property name="NumberOfActiveRegions" />
            <Property name="NumberOfClusters" />
            <Property name="NumberOfBVHNodes" />
            <Property name="LastRebuildTime" />
            <Property name="LastActivityTime" />
            <Property name="LastClusteringTime" />
            <Property name="LastBVHBuildTime" />
            <Property name="LastRegionGridTime" />
            <Property name="RegionGridBuilds" />
            <Property name="ActivityPasses" />
            <Property name="ClusteringPasses" />
            <Property name="BVHBuilds" />
            <Property name="ClustersFromCostModel" />
            <Property name="NumberOfRenders" />
            <Property name="GatherStatistics" />
            <Property name="AllRanksStatistics" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="BVH Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
