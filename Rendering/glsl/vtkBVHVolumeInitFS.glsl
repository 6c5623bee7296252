  // BVHVolume: a new ray (or depth-peeling segment) collects its first
  // intervals once, before the sample loop.
  g_bvhLastT = -1.0;
  g_bvhJumped = false;
  g_bvhIntervals = 0;
  g_bvhNext = 0;
  g_bvhMore = false;
#if BVH_NEXT_IN_LOOP
  g_bvhEnd = false;
  g_bvhJumpLeft = 0;
#endif
#if BVH_DIAGNOSTIC == 6
  g_bvhStartPos = g_dataPos;
  g_bvhStartT = g_currentT;
#endif
  if (in_bvhActive != 0)
  {
#if BVH_COVERAGE
    // No leaf's screen rectangle covers this pixel's cell
    // (Module/ScreenCoverage.h): the walk would find nothing, so it is left
    // out; with no interval and no more to collect the ray ends at its first
    // pass, as after an empty walk.
    if (bvhCovered())
#endif
    {
      bvhCollect(g_dataPos, g_currentT);
    }
  }
