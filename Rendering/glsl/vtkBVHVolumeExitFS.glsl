  // BVHVolume diagnostic output: BVH_DIAGNOSTIC 1 = BVH nodes visited,
  // 2 = samples taken, as a heat ramp over in_bvhDiagnosticScale.
#if BVH_DIAGNOSTIC
  {
    float bvhCount = BVH_DIAGNOSTIC == 1 ? float(g_bvhNodesVisited) : float(g_bvhSamples);
    float x = clamp(bvhCount / in_bvhDiagnosticScale, 0.0, 1.0);
    g_fragColor = vec4(clamp(3.0 * x, 0.0, 1.0), clamp(3.0 * x - 1.0, 0.0, 1.0),
      clamp(3.0 * x - 2.0, 0.0, 1.0), 1.0);
  }
#endif
