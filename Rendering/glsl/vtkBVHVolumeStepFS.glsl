    // BVHVolume: past the current interval, leave VTK's sample loop for the
    // loop around it, which jumps to the next interval (vtkBVHVolumeNextFS).
#if !BVH_NEXT_IN_LOOP
    if (g_currentT > g_bvhLastT)
    {
      g_bvhNeedNext = true;
      break;
    }
#endif
#if BVH_DIAGNOSTIC == 2
    ++g_bvhSamples;
#endif
