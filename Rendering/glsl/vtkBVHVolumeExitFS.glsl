  // BVHVolume diagnostic output instead of the rendering: BVH_DIAGNOSTIC
  // 1 = BVH nodes visited, 2 = samples taken, 3 = samples taken that read a
  // positive opacity (composite blending), 4 = verification: every sample is
  // taken and the count is of samples with positive opacity that skipping
  // would have dropped (0 everywhere = lossless; composite blending), 5 = cost
  // probe: the normal image, every sample taken after the ray's BVH walk,
  // 6 = BVH nodes one query over only the marched part of the ray visits,
  // 7 = intervals entered, 8 = the float additions jumps made one by one,
  // 9 = the binade runs jumps took.
  // BVH_DIAGNOSTIC_COUNT 0 draws a
  // heat ramp over in_bvhDiagnosticScale; 1 writes the exact count as a
  // 24-bit integer in RGB (R lowest byte), for benchmarks.
// The sink is read, so the jump loop's use of each position stays.
  g_fragColor.a += float(g_bvhFold) * 1.0e-30;
#if BVH_DIAGNOSTIC == 6
  // The nodes one query over only the part of the ray that was marched (up
  // to early termination or the last interval) visits: what a walk that
  // knew where the ray ends would cost.
  g_bvhNodesVisited = 0;
  if (in_bvhActive != 0)
  {
    bvhFirstLeaves(bvhRayOrigin(g_bvhStartPos), bvhRayDir(g_dirStep), 0.0,
      g_currentT - g_bvhStartT + 1.0);
  }
#endif
#if BVH_DIAGNOSTIC && BVH_DIAGNOSTIC != 5
  {
    int bvhCount = (BVH_DIAGNOSTIC == 1 || BVH_DIAGNOSTIC == 6) ? g_bvhNodesVisited
      : (BVH_DIAGNOSTIC == 2 ? g_bvhSamples
      : (BVH_DIAGNOSTIC == 3 ? g_bvhUseful
      : (BVH_DIAGNOSTIC == 7 ? g_bvhIntervalsEntered
      : (BVH_DIAGNOSTIC == 8 ? g_bvhJumpAdditions
      : (BVH_DIAGNOSTIC == 9 ? g_bvhJumpRuns : g_bvhMissed)))));
#if BVH_DIAGNOSTIC_COUNT
    g_fragColor = vec4(float(bvhCount % 256), float((bvhCount / 256) % 256),
      float((bvhCount / 65536) % 256), 255.0) / 255.0;
#else
    float x = clamp(float(bvhCount) / in_bvhDiagnosticScale, 0.0, 1.0);
    g_fragColor = vec4(clamp(3.0 * x, 0.0, 1.0), clamp(3.0 * x - 1.0, 0.0, 1.0),
      clamp(3.0 * x - 2.0, 0.0, 1.0), 1.0);
#endif
  }
#endif
#if BVH_RECT_CHECK
  // The probe BVHV_RECT_CHECK=1 (vtkBVHVolumeRectilinearFS.glsl): rays where
  // the lookups agree everywhere are blank; others carry the first
  // disagreement (R: axis and flags; G, B: stock's and our index + 1, low
  // byte; A: 128 + the high bits, stock's in 0-7, ours times 8).
  g_fragColor = g_bvhRectDiff.w == 0 ? vec4(0.0)
    : vec4(float(g_bvhRectDiff.x), float(g_bvhRectDiff.y % 256), float(g_bvhRectDiff.z % 256),
        float(128 + (g_bvhRectDiff.y / 256) % 8 + 8 * ((g_bvhRectDiff.z / 256) % 8))) / 255.0;
#endif
