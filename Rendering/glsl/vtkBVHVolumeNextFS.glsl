    // BVHVolume: the ray is past its current interval (or starts): take the
    // next one and jump a whole number of steps to it, so every sample taken
    // is one the stock ray caster takes; no interval left ends the ray
    // (BVH_END_RAY leaves the loop around VTK's sample loop, see
    // vtkBVHVolumeShaderPass.cxx, or with the probe BVH_NEXT_IN_LOOP the
    // sample loop itself). BVH_INLOOP_REQUERY 1 collects more
    // intervals when the list runs out; 0 takes every remaining sample.
#if BVH_DIAGNOSTIC == 5
    // Cost probe: the ray walked the BVH (vtkBVHVolumeInitFS); the result is
    // kept alive through the sink and every sample is taken.
    g_bvhFold += g_bvhIntervals + (g_bvhLeaves[0].x == in_bvhNever ? 1 : 0);
    g_bvhLastT = 3.0e38;
#else
    if (in_bvhActive == 0)
    {
      g_bvhLastT = 3.0e38;
    }
    else
    {
#if BVH_INLOOP_REQUERY
      if (g_bvhNext >= g_bvhIntervals && g_bvhMore)
      {
#if BVH_JUMP_MODE == 5 && BVH_EXACT_POSITIONS
        // The walk starts from the position of step g_currentT: a jump that
        // still owes additions (an interval with no sample in it brought the
        // loop back here) makes them now.
        bvhAdvanceExact(g_dataPos, g_dirStep, g_bvhJumpLeft);
        g_bvhJumpLeft = 0;
#endif
        bvhCollect(g_dataPos, g_currentT);
      }
#endif
      if (g_bvhNext < g_bvhIntervals)
      {
        vec2 bvhIv = g_bvhLeaves[g_bvhNext];
        ++g_bvhNext;
#if BVH_DIAGNOSTIC == 7
        ++g_bvhIntervalsEntered;
#endif
        float bvhJump = max(ceil(bvhIv.x) - in_bvhPadSteps - g_currentT, 0.0);
#if BVH_DIAGNOSTIC == 4
        // Verification: take every sample, remember where skipping would resume.
        g_bvhResumeT = g_currentT + bvhJump;
        bvhJump = 0.0;
#endif
        if (bvhJump > 0.0)
        {
#if BVH_EXACT_POSITIONS
          // Step by step, as the stock loop advances: the same float
          // additions give bit-identical sample positions (bvhJump * g_dirStep
          // rounds differently, and a MIP maximum, an isosurface crossing or
          // a steep opacity ramp near a sample can move by that rounding).
          int bvhSteps = int(bvhJump);
#if BVH_JUMP_MODE == 3
          // Long jumps in runs of whole binades (vtkBVHVolumeQueryFS
          // bvhAdvanceExact); short ones by the additions themselves.
          if (bvhSteps >= BVH_RUN_MIN_STEPS)
          {
            bvhAdvanceExact(g_dataPos, g_dirStep, bvhSteps);
            bvhSteps = 0;
          }
#elif BVH_JUMP_MODE == 4
          // The probe: one binade run at most, the rest by the additions below.
          if (bvhSteps >= BVH_RUN_MIN_STEPS)
          {
            bvhSteps = bvhAdvanceOneRun(g_dataPos, g_dirStep, bvhSteps);
#if BVH_DIAGNOSTIC == 9
            ++g_bvhJumpRuns;
#endif
          }
#elif BVH_JUMP_MODE == 5
          // The probe (with BVH_NEXT_IN_LOOP only): one run now, whatever the
          // jump's length (one addition when the run is empty); what is left
          // takes one run or addition per pass of VTK's loop, in passes that
          // take no sample (vtkBVHVolumeShaderPass.cxx), so no lane makes
          // its group wait for a long run of additions.
          {
            // An interval with no sample in it (ceil(start) > floor(end))
            // brings the loop here again before the last jump is done: the
            // new jump adds to what that one still owes.
            g_bvhJumpLeft = bvhAdvanceRunOrAdd(g_dataPos, g_dirStep, bvhSteps + g_bvhJumpLeft);
            bvhSteps = 0;
          }
#endif
#if BVH_DIAGNOSTIC == 8
          g_bvhJumpAdditions += bvhSteps; // the additions below
#endif
#if BVH_JUMP_MODE == 2
          // `precise`: the additions happen as written, one by one.
          precise vec3 bvhPos = g_dataPos;
          for (; bvhSteps >= 4; bvhSteps -= 4)
          {
            bvhPos += g_dirStep;
            bvhPos += g_dirStep;
            bvhPos += g_dirStep;
            bvhPos += g_dirStep;
          }
          for (; bvhSteps > 0; --bvhSteps)
          {
            bvhPos += g_dirStep;
          }
          g_dataPos = bvhPos;
#else
#if BVH_JUMP_MODE == 1
          for (; bvhSteps >= 4; bvhSteps -= 4)
          {
            g_dataPos += g_dirStep;
            g_bvhFold += g_dataPos.x == in_bvhNever ? 1 : 0;
            g_dataPos += g_dirStep;
            g_bvhFold += g_dataPos.x == in_bvhNever ? 1 : 0;
            g_dataPos += g_dirStep;
            g_bvhFold += g_dataPos.x == in_bvhNever ? 1 : 0;
            g_dataPos += g_dirStep;
            g_bvhFold += g_dataPos.x == in_bvhNever ? 1 : 0;
          }
#endif
          for (int bvhStep = 0; bvhStep < bvhSteps; ++bvhStep)
          {
            g_dataPos += g_dirStep;
            // Every intermediate position is used, so an optimising compiler
            // cannot fold the additions into one multiply-add (NVIDIA does).
            g_bvhFold += g_dataPos.x == in_bvhNever ? 1 : 0;
          }
#endif
#else
          g_dataPos += bvhJump * g_dirStep;
#endif
          g_currentT += bvhJump;
#if BVH_ISOSURFACE
          g_bvhJumped = true;
#endif
          // The stock loop stops after the sample at T when T >= g_terminatePointMax,
          // and when the position leaves the texture box in the ray's direction
          // (with a part of the jump still owed, BVH_JUMP_MODE 5, a position
          // past the box means the jump's end is past it too; the shader pass
          // tests again where the jump is done).
          if (g_currentT - 1.0 >= g_terminatePointMax || bvhPastBox(g_dataPos))
          {
            BVH_END_RAY;
          }
        }
        g_bvhLastT = floor(bvhIv.y) + in_bvhPadSteps;
      }
      else if (g_bvhMore)
      {
        g_bvhLastT = 3.0e38;
      }
      else
      {
#if BVH_DIAGNOSTIC == 4
        g_bvhResumeT = 3.0e38; // skipping would end the ray here
        g_bvhLastT = 3.0e38;
#else
        BVH_END_RAY;
#endif
      }
    }
#endif
