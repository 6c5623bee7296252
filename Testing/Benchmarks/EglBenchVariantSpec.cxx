// SPDX-License-Identifier: BSD-3-Clause
// What a --variants entry means: parseVariant's names (EglBenchVariants.cxx
// runs them).
// A variant is settings joined by '+': base (defaults), off (ESS off), rN
// (RegionSize N), kN (IntervalsPerQuery N), gN (IntervalMergeGap N steps), eN
// (MaxEmptyFraction N/100), sat (SAT cubes), tight (TightBoxes on: the default), plain
// (TightBoxes off: whole-region boxes), fast (ExactSamplePositions off),
// noreq (InLoopRequery 0), req (InLoopRequery 1: the GPU's default on
// llvmpipe too), walk (DIAGNOSTIC_WALK_ONLY: walks, then every
// sample), empty (an all-transparent TF; its speedup is against the stock
// mapper on the same TF: the fixed cost of a frame), jN (BVHV_JUMP_MODE=N:
// how exact jumps are coded, see vtkBVHVolumeShaderPass.cxx; j4, since
// 2026-12-23: one binade run at most per jump, the rest by additions, the
// hardware default since 2026-12-24; j5 with il: one run per pass of VTK's
// loop, the passes that owe a part of the jump taking no sample), nN
// (BVHV_NODE_LAYOUT=N: 1 = one-texel nodes, 2 = one-texel nodes and the
// successor prefetch, 3 = two texels of bounds widened on the CPU, see
// vtkBVHVolumeQueryFS.glsl), vo (BVHV_VIEW_ORDER=1:
// the node array re-laid near child first for each view), cov
// (BVHV_COVERAGE=1: the ray start reads the leaves' screen coverage and
// skips its walk where no leaf can lie, Module/ScreenCoverage.h; nocov sets
// it to 0, the default), lean
// (BVHV_WALK_LEAN=1: the default since 2026-12-22, the one-texel walk
// without the flat-axis terms, the K-th entry in a register; see
// vtkBVHVolumeQueryFS.glsl), nolean (BVHV_WALK_LEAN=0: the walk before),
// lean2 (BVHV_WALK_LEAN=2: lean, but the K-th entry read per node), lohi
// (BVHV_WALK_LEAN=3: lean with the per-node lo > hi check, the default
// until 2026-12-22; the variant was lean3 then, the walk without it), fma
// (BVHV_SLAB_FMA=1: the lean walk's slab planes as fused multiply-adds), x1
// and x2 (BVHV_FS_EXIT=1 and 2, with empty: every fragment ends at the start
// of VTK's ray setup, or after the first BVH query; where the fixed cost
// of a frame goes), il (BVHV_NEXT_IN_LOOP=1: the jump to the next
// interval inside VTK's sample loop, not in a loop around it), cm
// (RegionSizeByCost 1: the cost model picks the region size per TF; the
// default on hardware GL since 2026-12-22), nocm (RegionSizeByCost 0: the
// automatic size), wN (RegionSizeByCost 1, CostModelNodeWeight N/100), qN
// (BVHV_QUERY_END=N: 0 = BVH queries run to g_terminatePointMax, the rule
// before 2026-12-19; 1 = to the ray's exit),
// drag (after the orbit, a TF drag in the same pipeline: 8 edits in a row,
// the opacity points up by 3% and back, one frame each, then one frame
// with no change; the frames' median, the cost model's choices and the
// frames that kept its size), eiN (CostModelEditInterval N/10 s; ei0:
// choose on every edit), edit (after the orbit, one TF edit in the same pipeline: every opacity
// point moved up by 3% of the scalar range, one frame, its rebuild's parts printed; the cost
// model's choice among them; with the choice in the background, the default since 2026-12-23,
// also the frame that takes its size), fg (CostModelInBackground off: the choice on the edit's
// frame, as before 2026-12-23), smp (Threading THREADING_VTK_SMP: the CPU
// passes on vtkSMPTools whatever its backend; against base, what the own
// threads buy where it is Sequential), tcN (BVHV_COLLAPSE=N/100: the BVH
// collapsed for the array-order walk at area ratio N/100, LinearBvh.h
// collapseForArrayWalk; tc60 is the default since 2026-12-24, tc100 the
// binary tree before it).
#include "EglBenchCommon.h"

#include <cstdlib>
#include <sstream>

namespace bvhv::eglbench
{

bool parseVariant(const std::string& text, VariantSpec& v)
{
  v = VariantSpec();
  v.name = text;
  std::stringstream in(text);
  std::string t;
  while (std::getline(in, t, '+'))
  {
    const char* num = t.c_str() + 1;
    if (t == "base") {}
    else if (t == "off") { v.ess = false; }
    else if (t == "sat") { v.sat = true; }
    else if (t == "tight") { v.tight = true; }
    else if (t == "plain") { v.tight = false; }
    else if (t == "fast") { v.exact = false; }
    else if (t == "noreq") { v.requery = 0; }
    else if (t == "req") { v.requery = 1; }
    else if (t == "vo") { v.viewOrder = true; }
    else if (t == "nocov") { v.coverage = 0; }
    else if (t == "cov") { v.coverage = 1; }
    else if (t == "lean") { v.lean = 1; }
    else if (t == "nolean") { v.lean = 0; }
    else if (t == "lean2") { v.lean = 2; }
    else if (t == "lohi") { v.lean = 3; }
    else if (t == "fma") { v.fma = 1; }
    else if (t == "x1") { v.fsExit = 1; }
    else if (t == "x2") { v.fsExit = 2; }
    else if (t == "il") { v.nextInLoop = 1; }
    else if (t == "edit") { v.edit = true; }
    else if (t == "drag") { v.drag = true; }
    else if (t == "fg") { v.foreground = true; }
    else if (t.size() > 2 && t.compare(0, 2, "tc") == 0) { v.collapse = std::atof(t.c_str() + 2) / 100.0; }
    else if (t.size() > 2 && t.compare(0, 2, "ei") == 0) { v.editInterval = std::atof(t.c_str() + 2) / 10.0; }
    else if (t == "walk") { v.walk = true; }
    else if (t == "empty") { v.empty = true; }
    else if (t == "cm") { v.costModel = 1; }
    else if (t == "nocm") { v.costModel = 0; }
    else if (t == "smp") { v.vtkSmp = true; }
    else if (t.size() > 1 && t[0] == 'w') { v.costModel = 1; v.nodeWeight = std::atof(num) / 100.0; }
    else if (t.size() > 1 && t[0] == 'j') { v.jump = std::atoi(num); }
    else if (t.size() > 1 && t[0] == 'n') { v.layout = std::atoi(num); }
    else if (t.size() > 1 && t[0] == 'q') { v.queryEnd = std::atoi(num); }
    else if (t.size() > 1 && t[0] == 'r') { v.region = std::atoi(num); }
    else if (t.size() > 1 && t[0] == 'k') { v.k = std::atoi(num); }
    else if (t.size() > 1 && t[0] == 'g') { v.gap = std::atof(num); }
    else if (t.size() > 1 && t[0] == 'e') { v.emptyFraction = std::atof(num) / 100.0; }
    else { return false; }
  }
  return true;
}

} // namespace bvhv::eglbench
