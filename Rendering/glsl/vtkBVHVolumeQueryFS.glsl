// SPDX-License-Identifier: BSD-3-Clause
// BVHVolume: the BVH query the ray caster runs (GLSL 1.50, no VTK tags).
//
// The node array is Module/LinearBvh.h's layout, read from an RGBA32UI 2D
// texture of width in_bvhTexWidth (or 2^BVH_TEX_WIDTH_LOG2 when defined).
// BVH_NODE_LAYOUT 0 (this file's default; the renderer uses 1 where bounds fit
// 16 bits): two texels per node,
//   texel 2i = (lo.xyz, link), texel 2i+1 = (hi.xyz, skip);
// link == 0xFFFFFFFF marks a leaf, otherwise it is the second child (the
// first is i+1; the renderer's tree is collapsed, so a node may have more:
// they follow through the skip indices); skip is the first node after the
// node's subtree. The array-order walk (bvhFirstLeaves) reads only the leaf
// mark and the skip index, so it takes any arity. Bounds
// are closed voxel-index boxes.
// BVH_NODE_LAYOUT 1 and 2: one texel per node (packCompactNodes), 16-bit
// bounds, the leaf flag in the skip index's top bit:
//   texel i = (lo.x | lo.y << 16, lo.z | hi.x << 16, hi.y | hi.z << 16,
//              skip | leaf << 31);
// the right child is the left child's skip index. Layout 2 also fetches both
// possible successors of a node (i + 1 and its skip) before testing it, so
// their latency overlaps the test.
// BVH_NODE_LAYOUT 3: layout 0's texels with the float bits of the bounds
// bvhWiden computes, widened on the CPU (Module/LinearBvh.h
// widenedFloatNodes: the same float operations); the shader decodes nothing.
// Its empty placeholder is a point box far outside, which no ray enters.
// All four walk the same nodes in the same order and return the same leaves.
//
// Rays live in voxel index space (voxel i's centre at i). The slab test has
// Module/RayTraversal.cxx's rule for zero direction components: the ray is
// inside that slab iff its origin lies in the closed [lo, hi]; an interval
// counts only when enter < exit. A box with lo > hi on some axis is empty:
// no ray enters it (the renderer's one-node array when nothing is active;
// the slab test alone would swap its planes and enter it).
//
// Two uniforms widen every node the same way (monotone, so parents still
// hold their children): faces on the volume's boundary (at 0, or at or beyond
// in_bvhGridMax, the last voxel index) move out to +-BVH_OUTSIDE, and every
// other face moves out by in_bvhMargin. VTK's ray caster takes samples
// outside [0, dims-1] (its rays start on a proxy box and only the direction
// of travel is checked against the texture box); they read clamped edge
// voxels, which the edge regions' ranges hold. The reference traversal is the special case
// in_bvhGridMax >= 1e30 (no grid: neither the 0 nor the gridMax faces move),
// in_bvhMargin = 0. Widening only adds samples; an added sample lies in
// inactive space and contributes nothing.

uniform usampler2D in_bvhNodes;
uniform int in_bvhTexWidth;
uniform vec3 in_bvhGridMax;
uniform float in_bvhMargin;

#define BVH_LEAF 0xFFFFFFFFu
#define BVH_OUTSIDE 1.0e6
#define BVH_STACK 66

int g_bvhNodesVisited = 0;
// DIAGNOSTIC 8 and 9: the float additions the ray's jumps made one by one,
// and the binade runs they took (vtkBVHVolumeNextFS.glsl).
int g_bvhJumpAdditions = 0;
int g_bvhJumpRuns = 0;

uvec4 bvhTexel(int t)
{
#ifdef BVH_TEX_WIDTH_LOG2
  // A power-of-two width known at compile time: shifts, not integer division
  // (which software GL runs lane by lane).
  return texelFetch(in_bvhNodes,
    ivec2(t & ((1 << BVH_TEX_WIDTH_LOG2) - 1), t >> BVH_TEX_WIDTH_LOG2), 0);
#else
  return texelFetch(in_bvhNodes, ivec2(t % in_bvhTexWidth, t / in_bvhTexWidth), 0);
#endif
}

#ifndef BVH_NODE_LAYOUT
#define BVH_NODE_LAYOUT 0
#endif
// BVH_RECTILINEAR 1 (layout 0 only): the bounds are floats (their bits in the
// texels), already mapped to a vtkRectilinearGrid's coordinates and widened
// on the CPU (vtkBVHVolumeRectilinear.h); the rays are in those coordinates.
#ifndef BVH_RECTILINEAR
#define BVH_RECTILINEAR 0
#endif
#if BVH_RECTILINEAR && BVH_NODE_LAYOUT != 0
#error "BVH_RECTILINEAR needs BVH_NODE_LAYOUT 0"
#endif
// Two texels per node (layouts 0 and 3); bounds stored as widened floats
// (rectilinear layout 0, layout 3).
#define BVH_TWO_TEXELS (BVH_NODE_LAYOUT == 0 || BVH_NODE_LAYOUT == 3)
#define BVH_FLOAT_BOUNDS (BVH_RECTILINEAR || BVH_NODE_LAYOUT == 3)
// BVH_SLAB_FMA 1 (probe BVHV_SLAB_FMA=1, lean walk only): the slab planes as
// lo * invD - o * invD, o * invD once per ray (fused multiply-adds; not bit
// for bit the reference's (lo - o) * invD, the margin covers the ulps).
#ifndef BVH_SLAB_FMA
#define BVH_SLAB_FMA 0
#endif
#define BVH_COMPACT_LEAF 0x80000000u

// Widens a node's closed voxel bounds (see the top of the file).
void bvhWiden(uvec3 ilo, uvec3 ihi, out vec3 lo, out vec3 hi)
{
  lo = vec3(ilo) - in_bvhMargin;
  hi = vec3(ihi) + in_bvhMargin;
  // Faces at 0 widen only on axes that have a grid (in_bvhGridMax < 1e30),
  // so that in_bvhGridMax = 1e30, in_bvhMargin = 0 is the reference exactly.
  bvec3 atGridMin =
    bvec3(uvec3(equal(ilo, uvec3(0u))) & uvec3(lessThan(in_bvhGridMax, vec3(1.0e30))));
  lo = mix(lo, vec3(-BVH_OUTSIDE), atGridMin);
  hi = mix(hi, vec3(BVH_OUTSIDE), greaterThanEqual(vec3(ihi), in_bvhGridMax));
}

// A one-texel node: widened bounds, leaf flag, skip index.
void bvhDecodeCompact(uvec4 c, out vec3 lo, out vec3 hi, out bool leaf, out uint skip)
{
  uvec3 ilo = uvec3(c.x & 0xFFFFu, c.x >> 16, c.y & 0xFFFFu);
  uvec3 ihi = uvec3(c.y >> 16, c.z & 0xFFFFu, c.z >> 16);
  bvhWiden(ilo, ihi, lo, hi);
  leaf = (c.w & BVH_COMPACT_LEAF) != 0u;
  skip = c.w & ~BVH_COMPACT_LEAF;
}

void bvhNodeSkip(uint index, out vec3 lo, out vec3 hi, out uint link, out uint skip)
{
#if BVH_TWO_TEXELS
  int t = int(index) * 2;
  uvec4 a = bvhTexel(t);
  uvec4 b = bvhTexel(t + 1);
  link = a.w;
  skip = b.w;
#if BVH_FLOAT_BOUNDS
  lo = uintBitsToFloat(a.xyz);
  hi = uintBitsToFloat(b.xyz);
#else
  bvhWiden(a.xyz, b.xyz, lo, hi);
#endif
#else
  bool leaf;
  bvhDecodeCompact(bvhTexel(int(index)), lo, hi, leaf, skip);
  // The right child, for the stack walk only: the left child's skip index.
  link = leaf ? BVH_LEAF : (bvhTexel(int(index) + 1).w & ~BVH_COMPACT_LEAF);
#endif
}

// The node count: the root's skip index.
uint bvhNodeCount()
{
#if BVH_TWO_TEXELS
  return bvhTexel(1).w;
#else
  return bvhTexel(0).w & ~BVH_COMPACT_LEAF;
#endif
}

void bvhNode(uint index, out vec3 lo, out vec3 hi, out uint link)
{
  uint skip;
  bvhNodeSkip(index, lo, hi, link, skip);
}

// Slab test clipped to [tmin, tmax]; iv = (enter, exit).
bool bvhIntersect(vec3 o, vec3 d, vec3 invD, bvec3 flatAxis, vec3 lo, vec3 hi, float tmin,
  float tmax, out vec2 iv)
{
  bvec3 outside = bvec3(uvec3(lessThan(o, lo)) | uvec3(greaterThan(o, hi)));
  if (any(bvec3(uvec3(flatAxis) & uvec3(outside))) || any(greaterThan(lo, hi)))
  {
    iv = vec2(0.0);
    return false;
  }
  vec3 t0 = (lo - o) * invD;
  vec3 t1 = (hi - o) * invD;
  vec3 tn = mix(min(t0, t1), vec3(tmin), flatAxis);
  vec3 tf = mix(max(t0, t1), vec3(tmax), flatAxis);
  float enter = max(tmin, max(tn.x, max(tn.y, tn.z)));
  float exit = min(tmax, min(tf.x, min(tf.y, tf.z)));
  iv = vec2(enter, exit);
  return enter < exit;
}

// The leaf entered first among those whose clipped interval over [t, tmax]
// is non-empty (Module/RayTraversal.cxx nextInterval, step for step). A
// binary tree only (link is the right child): the tests' query, not the
// renderer's, whose tree may be collapsed (collapseForArrayWalk).
bool bvhNextInterval(vec3 o, vec3 d, float t, float tmax, out vec2 outIv)
{
  outIv = vec2(0.0);
  bvec3 flatAxis = equal(d, vec3(0.0));
  vec3 invD = 1.0 / mix(d, vec3(1.0), flatAxis);
  vec3 lo;
  vec3 hi;
  uint link;
  vec2 hit;
  bvhNode(0u, lo, hi, link);
  if (!bvhIntersect(o, d, invD, flatAxis, lo, hi, t, tmax, hit))
  {
    return false;
  }
  float best = 3.0e38;
  bool found = false;
  uint stackNode[BVH_STACK];
  float stackT[BVH_STACK];
  int top = 0;
  stackNode[0] = 0u;
  stackT[0] = hit.x;
  top = 1;
  while (top > 0)
  {
    --top;
    uint index = stackNode[top];
    if (stackT[top] >= best)
    {
      continue;
    }
    ++g_bvhNodesVisited;
    bvhNode(index, lo, hi, link);
    if (link == BVH_LEAF)
    {
      bvhIntersect(o, d, invD, flatAxis, lo, hi, t, tmax, hit);
      best = hit.x;
      outIv = hit;
      found = true;
      continue;
    }
    uint c0 = index + 1u;
    uint c1 = link;
    vec2 i0;
    vec2 i1;
    uint unused;
    bvhNode(c0, lo, hi, unused);
    bool h0 = bvhIntersect(o, d, invD, flatAxis, lo, hi, t, tmax, i0) && i0.x < best;
    bvhNode(c1, lo, hi, unused);
    bool h1 = bvhIntersect(o, d, invD, flatAxis, lo, hi, t, tmax, i1) && i1.x < best;
    // Push the farther child first so the nearer one is popped next.
    bool nearIsRight = h0 && h1 && i1.x < i0.x;
    if (nearIsRight)
    {
      stackNode[top] = c0; stackT[top] = i0.x; ++top;
      stackNode[top] = c1; stackT[top] = i1.x; ++top;
    }
    else
    {
      if (h1) { stackNode[top] = c1; stackT[top] = i1.x; ++top; }
      if (h0) { stackNode[top] = c0; stackT[top] = i0.x; ++top; }
    }
  }
  return found;
}

// The first BVH_K leaves the ray enters over [t, tmax], sorted by enter,
// ties in array order (Module/RayTraversal.cxx firstLeaves, step for step). g_bvhLeafCount ==
// BVH_K means there may be more leaves, all entered at or after the last one.
#ifndef BVH_K
#define BVH_K 16
#endif
vec2 g_bvhLeaves[BVH_K];
int g_bvhLeafCount = 0;

void bvhInsertLeaf(vec2 iv)
{
  if (g_bvhLeafCount == BVH_K && iv.x >= g_bvhLeaves[BVH_K - 1].x)
  {
    return;
  }
  int i = min(g_bvhLeafCount, BVH_K - 1);
  while (i > 0 && g_bvhLeaves[i - 1].x > iv.x)
  {
    g_bvhLeaves[i] = g_bvhLeaves[i - 1];
    --i;
  }
  g_bvhLeaves[i] = iv;
  g_bvhLeafCount = min(g_bvhLeafCount + 1, BVH_K);
}

float bvhKthEnter()
{
  return g_bvhLeafCount == BVH_K ? g_bvhLeaves[BVH_K - 1].x : 3.0e38;
}

// BVH_WALK_LEAN 1 (default; the probe BVHV_WALK_LEAN=0 turns it off): the
// walk below for a ray with no zero direction component (almost every ray)
// over one-texel nodes (layouts 1 and 2) and layout 3, without the
// flat-axis terms of the slab test (they select the plain slab there: mix(x, y, false) is x,
// so the floats are the same) and with the K-th entry kept in a register
// (bvhKthEnter reads the list, which lives in memory because it is indexed
// at run time). The same leaves, the same intervals, bit for bit; on an
// NVIDIA H200 7% faster frames over four sparse volumes
// (gpu-opt-notes-2026-12-21.md), all of it from the slab test: BVH_WALK_LEAN
// 2 (probe: the K-th entry read from the list at every node) is as fast.
// No per-node lo > hi check since 2026-12-22; BVH_WALK_LEAN 3 (probe)
// puts it back (see below).
#ifndef BVH_WALK_LEAN
#define BVH_WALK_LEAN 1
#endif
#if BVH_WALK_LEAN && BVH_NODE_LAYOUT != 0
void bvhFirstLeavesLean(vec3 o, vec3 invD, float t, float tmax, uint end)
{
  float kth = 3.0e38;
  uint i = 0u;
#if BVH_SLAB_FMA
  vec3 oInvD = o * invD;
#endif
#if BVH_NODE_LAYOUT == 2
  uvec4 cur = bvhTexel(0);
#endif
  while (i != end)
  {
    ++g_bvhNodesVisited;
    vec3 lo;
    vec3 hi;
    bool leaf;
    uint skip;
#if BVH_NODE_LAYOUT == 2
    // Both successors, fetched before the test (as in the walk below).
    bvhDecodeCompact(cur, lo, hi, leaf, skip);
    uvec4 down = bvhTexel(int(min(i + 1u, end - 1u)));
    uvec4 over = bvhTexel(int(min(skip, end - 1u)));
#elif BVH_NODE_LAYOUT == 3
    uvec4 a = bvhTexel(int(i) * 2);
    uvec4 b = bvhTexel(int(i) * 2 + 1);
    lo = uintBitsToFloat(a.xyz);
    hi = uintBitsToFloat(b.xyz);
    leaf = a.w == BVH_LEAF;
    skip = b.w;
#else
    bvhDecodeCompact(bvhTexel(int(i)), lo, hi, leaf, skip);
#endif
#if BVH_SLAB_FMA
    vec3 t0 = lo * invD - oInvD;
    vec3 t1 = hi * invD - oInvD;
#else
    vec3 t0 = (lo - o) * invD;
    vec3 t1 = (hi - o) * invD;
#endif
    vec3 tn = min(t0, t1);
    vec3 tf = max(t0, t1);
    float enter = max(t, max(tn.x, max(tn.y, tn.z)));
    float exit = min(tmax, min(tf.x, min(tf.y, tf.z)));
#if BVH_WALK_LEAN == 2
    kth = bvhKthEnter(); // probe BVHV_WALK_LEAN=2: the list's K-th entry, read per node
#endif
#if BVH_WALK_LEAN == 3 && BVH_NODE_LAYOUT != 3
    // Probe BVHV_WALK_LEAN=3: the per-node lo > hi check of the lean walk
    // until 2026-12-22 (2-4% slower on an H100, gpu-opt-notes-2026-12-22.md).
    bool entered = enter < exit && !any(greaterThan(lo, hi)) && enter < kth;
#else
    // No lo > hi check: the renderer's empty placeholder (the only node
    // with lo > hi) has node count 0, so this loop never meets it, and
    // layout 3's placeholder is a point box no ray enters.
    bool entered = enter < exit && enter < kth;
#endif
    if (entered && leaf)
    {
      bvhInsertLeaf(vec2(enter, exit));
      kth = bvhKthEnter();
    }
    bool descend = entered && !leaf;
    i = descend ? i + 1u : skip;
#if BVH_NODE_LAYOUT == 2
    cur = descend ? down : over;
#endif
  }
}
#endif

void bvhFirstLeaves(vec3 o, vec3 d, float t, float tmax)
{
  g_bvhLeafCount = 0;
  bvec3 flatAxis = equal(d, vec3(0.0));
  vec3 invD = 1.0 / mix(d, vec3(1.0), flatAxis);
  vec3 lo;
  vec3 hi;
  uint link;
  vec2 hit;
  // Stackless walk in array order: enter an interior node's subtree (i + 1)
  // or jump over it (its skip index).
  uint end = bvhNodeCount();
  uint i = 0u;
#if BVH_WALK_LEAN && BVH_NODE_LAYOUT != 0
  if (!any(flatAxis))
  {
    bvhFirstLeavesLean(o, invD, t, tmax, end);
    return;
  }
#endif
#if BVH_NODE_LAYOUT == 2
  uvec4 cur = bvhTexel(0);
  while (i != end)
  {
    ++g_bvhNodesVisited;
    bool leaf;
    uint skip;
    bvhDecodeCompact(cur, lo, hi, leaf, skip);
    // Both successors, fetched before the test (indices clamped to the
    // array; a fetch past the last node is never used).
    uvec4 down = bvhTexel(int(min(i + 1u, end - 1u)));
    uvec4 over = bvhTexel(int(min(skip, end - 1u)));
    bool entered = bvhIntersect(o, d, invD, flatAxis, lo, hi, t, tmax, hit) &&
      hit.x < bvhKthEnter();
    if (entered && leaf)
    {
      bvhInsertLeaf(hit);
    }
    bool descend = entered && !leaf;
    i = descend ? i + 1u : skip;
    cur = descend ? down : over;
  }
#else
  while (i != end)
  {
    ++g_bvhNodesVisited;
    uint skip;
    bool leaf;
#if BVH_TWO_TEXELS
    bvhNodeSkip(i, lo, hi, link, skip);
    leaf = link == BVH_LEAF;
#else
    bvhDecodeCompact(bvhTexel(int(i)), lo, hi, leaf, skip);
#endif
    bool entered = bvhIntersect(o, d, invD, flatAxis, lo, hi, t, tmax, hit) &&
      hit.x < bvhKthEnter();
    if (entered && leaf)
    {
      bvhInsertLeaf(hit);
    }
    i = (entered && !leaf) ? i + 1u : skip;
  }
#endif
}

// Merges, in place, sorted leaf intervals whose gap is below `gap` (a gap
// shorter than one step holds at most one sample; taking it costs less than
// a jump). Returns the number of merged intervals.
int bvhMergeLeaves(float gap)
{
  if (g_bvhLeafCount == 0)
  {
    return 0;
  }
  int n = 0;
  for (int i = 1; i < g_bvhLeafCount; ++i)
  {
    if (g_bvhLeaves[i].x <= g_bvhLeaves[n].y + gap)
    {
      g_bvhLeaves[n].y = max(g_bvhLeaves[n].y, g_bvhLeaves[i].y);
    }
    else
    {
      ++n;
      g_bvhLeaves[n] = g_bvhLeaves[i];
    }
  }
  return n + 1;
}

#if (BVH_JUMP_MODE >= 3 && BVH_JUMP_MODE <= 5) && BVH_EXACT_POSITIONS
// n additions p += d in O(binades crossed), bit for bit (GL_ARB_shader_bit_encoding):
// Module/ExactSteps.cxx binadeRun and advanceExact, the same rules, here
// branch-free over the three components (see the comment there). While p stays inside one binade every addition adds the
// same integer to p's mantissa, so a run of them is one integer addition on
// p's bits; at a binade edge, a tie, zero or a denormal, one ordinary float
// addition is taken, as the stock loop takes it.
#ifndef BVH_RUN_MIN_STEPS
#define BVH_RUN_MIN_STEPS 32 // shorter jumps: the additions cost less than a run
#endif

// Component-wise select for integer vectors (GLSL 1.50's mix takes floats only).
uvec3 bvhSelU(uvec3 a, uvec3 b, bvec3 c)
{
  return uvec3(c.x ? b.x : a.x, c.y ? b.y : a.y, c.z ? b.z : a.z);
}
ivec3 bvhSelI(ivec3 a, ivec3 b, bvec3 c)
{
  return ivec3(c.x ? b.x : a.x, c.y ? b.y : a.y, c.z ? b.z : a.z);
}

// The three components' runs at once, without branches (a lane that takes
// another path would wait for it): the next steps[i] additions each add
// mstep[i] to p[i]'s bits; steps[i] == 0: take one ordinary addition.
void bvhBinadeRuns(vec3 p, vec3 d, out uvec3 steps, out ivec3 mstep)
{
  uvec3 b = floatBitsToUint(p);
  uvec3 ex = (b >> 23) & 0xFFu;
  // The change of |p| per addition in ulps of p: a power-of-two scale.
  vec3 e = mix(d, -d, notEqual(b >> 31, uvec3(0u)));
  vec3 delta = e * uintBitsToFloat((277u - clamp(ex, 24u, 254u)) << 23);
  vec3 r = roundEven(clamp(delta, -4194304.0, 4194304.0));
  ivec3 s = ivec3(r);
  uvec3 m = (b & 0x7FFFFFu) | 0x800000u;
  // Room to the binade's edge, in mantissa units, that the exact sums may
  // use (half an ulp inside), and the quotient of it by |s|, rounded down
  // with a margin (a GPU's float division need not be correctly rounded)
  // and checked with an integer product.
  uvec3 room = bvhSelU(bvhSelU(uvec3(0u), m - 0x800001u, greaterThan(m, uvec3(0x800000u))),
    0xFFFFFFu - m, greaterThan(s, ivec3(0)));
  uvec3 den = uvec3(max(abs(s), ivec3(1)));
  uvec3 q = uvec3(max(vec3(room) / vec3(den) * 0.999999, vec3(0.0)));
  q = bvhSelU(uvec3(0u), q, lessThanEqual(q * den, room));
  // r == 0 and still p moves: going down from a binade's bottom edge onto
  // the finer grid below; one ordinary addition.
  steps = bvhSelU(q, uvec3(0u), equal(s, ivec3(0)));
  // Zero, denormal, tiny, inf or NaN p; a ratio beyond 2^22; a tie: one
  // ordinary addition.
  bvec3 ordinary = bvec3(uvec3(lessThan(ex, uvec3(24u))) | uvec3(equal(ex, uvec3(255u))) |
    uvec3(not(lessThan(abs(delta), vec3(4194304.0)))) | uvec3(equal(abs(delta - r), vec3(0.5))));
  steps = bvhSelU(steps, uvec3(0u), ordinary);
  // An addition that leaves p as it is (on this GL) leaves it so for ever:
  // d = 0 (but -0 + +0 = +0), |d| below half an ulp, p infinite, a denormal
  // d where denormals are flushed.
  bvec3 stays = equal(floatBitsToUint(p + d), b);
  steps = bvhSelU(steps, uvec3(0xFFFFFFFFu), stays);
  mstep = bvhSelI(s, ivec3(0), bvec3(uvec3(ordinary) | uvec3(stays)));
}

// One run of at most n additions (one integer addition per component);
// returns the additions left, n when the run is empty (a binade edge, a
// tie, zero or a denormal: one ordinary addition comes next). The probe
// BVH_JUMP_MODE 4 takes one run per jump, bvhAdvanceExact as many as it needs.
int bvhAdvanceOneRun(inout vec3 p, vec3 d, int n)
{
  uvec3 steps;
  ivec3 ms;
  bvhBinadeRuns(p, d, steps, ms);
  uint k = min(uint(n), min(steps.x, min(steps.y, steps.z)));
  // |k * ms| < 2^24: the mantissa field absorbs it.
  p = uintBitsToFloat(floatBitsToUint(p) + uvec3(ivec3(int(k)) * ms));
  return n - int(k);
}

// One run, or one ordinary addition where the run is empty (n > 0): the
// additions left, fewer than n. bvhAdvanceExact repeats it to the end;
// the probe BVH_JUMP_MODE 5 takes one per pass of VTK's loop.
int bvhAdvanceRunOrAdd(inout vec3 p, vec3 d, int n)
{
  int left = bvhAdvanceOneRun(p, d, n);
#if BVH_DIAGNOSTIC == 9
  ++g_bvhJumpRuns;
#endif
  if (left == n)
  {
    p += d;
    --left;
#if BVH_DIAGNOSTIC == 8
    ++g_bvhJumpAdditions;
#endif
  }
  return left;
}

void bvhAdvanceExact(inout vec3 p, vec3 d, int n)
{
  while (n > 0)
  {
    n = bvhAdvanceRunOrAdd(p, d, n);
  }
}
#endif
