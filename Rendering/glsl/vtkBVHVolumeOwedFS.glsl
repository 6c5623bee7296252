    // BVHVolume, the probe BVH_JUMP_MODE 5 (with BVH_NEXT_IN_LOOP; top of
    // VTK's sample loop): a jump that still owes additions makes one binade
    // run of them (one addition when the run is empty) in this pass, and the
    // pass ends there (`continue`: no sample, and none of VTK's advance and
    // termination code, which the jump has done); the pass that completes it
    // tests the box exit the jump deferred (vtkBVHVolumeNextFS), then samples.
#if BVH_JUMP_MODE == 5 && BVH_EXACT_POSITIONS
    if (g_bvhJumpLeft > 0)
    {
      g_bvhJumpLeft = bvhAdvanceRunOrAdd(g_dataPos, g_dirStep, g_bvhJumpLeft);
      if (g_bvhJumpLeft > 0)
      {
        continue;
      }
      if (bvhPastBox(g_dataPos))
      {
        g_bvhEnd = true;
        break;
      }
    }
#endif
