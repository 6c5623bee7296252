// SPDX-License-Identifier: BSD-3-Clause
// BVHVolume: ray state for empty-space skipping (after vtkBVHVolumeQueryFS).
// Texture coordinates of in_volume[0] map to voxel index space by
// voxel = tex * in_bvhTexToVoxel - 0.5 (texel centres); on a
// vtkRectilinearGrid (BVH_RECTILINEAR) to the dataset coordinates the stock
// sample lookup compares with the grid's coordinates.
uniform vec3 in_bvhTexToVoxel;

// The space the BVH's bounds are in: a position and a step.
vec3 bvhRayOrigin(vec3 pos)
{
#if BVH_RECTILINEAR
  vec4 p = in_volumeMatrix[0] * in_textureDatasetMatrix[0] * vec4(pos, 1.0);
  return p.xyz / p.w;
#else
  return pos * in_bvhTexToVoxel - 0.5;
#endif
}

vec3 bvhRayDir(vec3 dir)
{
#if BVH_RECTILINEAR
  return (in_volumeMatrix[0] * in_textureDatasetMatrix[0] * vec4(dir, 0.0)).xyz;
#else
  return dir * in_bvhTexToVoxel;
#endif
}
// 0 takes every sample (e.g. a partitioned texture this frame).
uniform int in_bvhActive;

#if BVH_COVERAGE
// The leaves' screen coverage (Module/ScreenCoverage.h): cells over the
// viewport, bottom row first, 0 where no leaf's screen rectangle reaches.
// The viewport is the one VTK's own depth lookup maps gl_FragCoord into.
uniform sampler2D in_bvhCoverage;
uniform ivec2 in_bvhCoverageCells;
bool bvhCovered()
{
  vec2 uv = (gl_FragCoord.xy - in_windowLowerLeftCorner) * in_inverseWindowSize;
  ivec2 cell = clamp(ivec2(floor(uv * vec2(in_bvhCoverageCells))), ivec2(0), in_bvhCoverageCells - 1);
  return texelFetch(in_bvhCoverage, cell, 0).r > 0.0;
}
#endif
// Steps kept on each side of an interval (0, or the isovalue count for the
// isosurface blend mode, whose crossing test looks one sample back).
uniform float in_bvhPadSteps;
// Intervals closer than this (in steps) are merged.
uniform float in_bvhMergeGap;
uniform float in_bvhDiagnosticScale;
// Last step index (g_currentT) of the interval the ray is in.
float g_bvhLastT = -1.0;
// The ray's upcoming intervals, in absolute steps (g_currentT units).
int g_bvhNext = 0;
int g_bvhIntervals = 0;
bool g_bvhMore = false;
// True for the first sample after a jump.
bool g_bvhJumped = false;
// Set when VTK's sample loop is left for the next interval.
bool g_bvhNeedNext = false;
#if BVH_NEXT_IN_LOOP
// The probe BVH_NEXT_IN_LOOP: set where the skipping ends the ray, inside
// the loop that takes the next intervals within VTK's sample loop.
bool g_bvhEnd = false;
#define BVH_END_RAY { g_bvhEnd = true; break; }
// The probe BVH_JUMP_MODE 5: the additions the jump to the current interval
// still owes; while positive, each pass of VTK's sample loop makes one
// binade run of them (one addition when the run is empty) and takes no
// sample (vtkBVHVolumeShaderPass.cxx).
int g_bvhJumpLeft = 0;
#else
#define BVH_END_RAY break
#endif
int g_bvhSamples = 0;
int g_bvhUseful = 0;
// Verification (BVH_DIAGNOSTIC 4): the step where skipping would resume, and
// the samples with positive opacity that skipping would have dropped.
float g_bvhResumeT = 0.0;
// See the jump loop: a value no position takes (-3.4e38), and a sink.
uniform float in_bvhNever;
int g_bvhFold = 0;
int g_bvhMissed = 0;

// Steps from `pos` to where the ray leaves VTK's texture box along its
// direction of travel: VTK's sample loop stops there (its own exit test on
// in_texMin/in_texMax), so no sample lies further.
float bvhStepsToExit(vec3 pos)
{
  bvec3 moving = notEqual(g_dirStep, vec3(0.0));
  vec3 face = mix(in_texMin[0], in_texMax[0], greaterThan(g_dirStep, vec3(0.0)));
  vec3 t = mix(vec3(3.0e38), (face - pos) / mix(vec3(1.0), g_dirStep, moving), moving);
  return max(0.0, min(t.x, min(t.y, t.z)));
}

// The stock loop stops when the position leaves the texture box in the
// ray's direction of travel.
bool bvhPastBox(vec3 pos)
{
  return any(greaterThan(max(g_dirStep, vec3(0.0)) * (pos - in_texMax[0]), vec3(0.0))) ||
    any(greaterThan(min(g_dirStep, vec3(0.0)) * (pos - in_texMin[0]), vec3(0.0)));
}

// Collects the intervals ahead of the sample at step `t0` (position `pos`),
// up to one step past the ray's last sample: g_terminatePointMax runs to the
// depth buffer (the far plane when nothing opaque is drawn), and the nodes on
// the volume's faces are widened to +-BVH_OUTSIDE, so a walk to it would
// visit, and list, boxes beyond the volume that no sample reads.
void bvhCollect(vec3 pos, float t0)
{
  vec3 origin = bvhRayOrigin(pos);
  vec3 dir = bvhRayDir(g_dirStep);
#if BVH_QUERY_END
  float tmax = min(g_terminatePointMax - t0, bvhStepsToExit(pos));
#else
  float tmax = g_terminatePointMax - t0; // the probe's old rule: BVHV_QUERY_END=0
#endif
  bvhFirstLeaves(origin, dir, 0.0, tmax + 1.0);
  g_bvhMore = g_bvhLeafCount == BVH_K;
  g_bvhIntervals = bvhMergeLeaves(in_bvhMergeGap);
  for (int i = 0; i < g_bvhIntervals; ++i)
  {
    g_bvhLeaves[i] += vec2(t0);
  }
  g_bvhNext = 0;
}
// DIAGNOSTIC 6: where the ray's skipping started (position, step index).
vec3 g_bvhStartPos = vec3(0.0);
float g_bvhStartT = 0.0;
// DIAGNOSTIC 7: intervals the ray entered (each one a jump and a re-entry
// into the sample loop).
int g_bvhIntervalsEntered = 0;
